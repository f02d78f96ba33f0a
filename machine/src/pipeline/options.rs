//! The options of the setup pipeline and its errors.

use crate::plan::Sampling;
use crate::probe::MachineError;

/// Errors of the setup pipeline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// A machine error.
    #[error(transparent)]
    Machine(#[from] MachineError),
    /// A localization error.
    #[error(transparent)]
    Localize(#[from] localize::Error),
    /// A reliability error.
    #[error(transparent)]
    Tolerance(#[from] tolerance::Error),
    /// The preliminary probing found too few points.
    #[error("preliminary probing touched only {touched} of {planned} points: give a closer guess of the pose or a larger clearance")]
    Preliminary {
        /// Points planned.
        planned: usize,
        /// Points touched.
        touched: usize,
    },
    /// An invalid option.
    #[error("setup option {0}: {1}")]
    BadOption(&'static str, &'static str),
    /// The localization of the touches diverged: its pose is not used.
    #[error("the localization of {points} touches diverged after {iterations} iterations: check the probe data and the guess of the pose")]
    Diverged {
        /// Touches localized.
        points: usize,
        /// Iterations run.
        iterations: usize,
    },
}

/// Options of the pipeline.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SetupOptions {
    /// Confidence of the reliability bounds (default 0.99).
    pub confidence: f64,
    /// Required accuracy: both methods' bounds must meet it. `None`: no adaptive probing.
    pub requirement: Option<Requirement>,
    /// The full plan: the points of each face (default a 3 × 3 grid).
    pub grid: Sampling,
    /// Skip the full plan: after the preliminary pose, add points adaptively only (default false).
    pub adaptive_only: bool,
    /// Adaptive probing candidates on each face (default a 6 × 6 grid).
    pub candidates: Sampling,
    /// The largest total number of probe points (default 400).
    pub budget: usize,
    /// Approach clearance of the full plan (default 5).
    pub clearance: f64,
    /// Approach clearance of the preliminary probing, which must exceed the error of the guess
    /// (default 15).
    pub preliminary_clearance: f64,
    /// Parameter margin kept free along the faces' edges (default 0.1).
    pub margin: f64,
    /// Stylus-radius compensation (default true; off shows what it is worth): the stylus
    /// centers are fitted to the faces offset by the radius, inside the one localization.
    pub compensate: bool,
}

/// The accuracy a setup must reach: bounds on the translation error (model units) and on the
/// rotation error (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Requirement {
    /// The largest translation bound (model units).
    pub translation: f64,
    /// The largest rotation bound (radians).
    pub rotation: f64,
}

impl Requirement {
    /// Bounds of `translation` (model units) and `rotation` (radians).
    pub fn new(translation: f64, rotation: f64) -> Self {
        Self {
            translation,
            rotation,
        }
    }
}

impl Default for SetupOptions {
    fn default() -> Self {
        Self {
            confidence: 0.99,
            requirement: None,
            grid: Sampling::Grid(3, 3),
            adaptive_only: false,
            candidates: Sampling::Grid(6, 6),
            budget: 400,
            clearance: 5.0,
            preliminary_clearance: 15.0,
            margin: 0.1,
            compensate: true,
        }
    }
}
