//! The result of a localization run.

use lie::{Twist, SE3};
use std::time::Duration;

/// Why a converged run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConvergedBy {
    /// 1 − E_k/E_{k−1} < δ1.
    RelativeDecrease,
    /// E_k < δ2.
    ObjectiveFloor,
    /// The update step fell below the step tolerance (or no descent was possible).
    StepSize,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Converged.
    Converged {
        /// Which criterion stopped it.
        by: ConvergedBy,
    },
    /// The iteration limit was reached.
    MaxIterations,
    /// The objective grew without bound or became non-finite.
    Diverged,
    /// The points cannot determine some motions (see `free_twists`); the pose is determined only
    /// modulo them and keeps the initial pose's component along them.
    Degenerate,
}

impl Status {
    /// The name used in JSON output: converged, max_iterations, diverged, degenerate.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Converged { .. } => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Diverged => "diverged",
            Status::Degenerate => "degenerate",
        }
    }
}

/// What one iteration did (for observers: traces, plots, progress).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration {
    /// k (1-based).
    pub k: usize,
    /// g^k.
    pub pose: SE3<f64>,
    /// E_k = Σ w d_i².
    pub objective: f64,
    /// ‖(v, L ω)‖ of the step.
    pub step: f64,
    /// The line-search factor t accepted (1 without the safeguard).
    pub step_factor: f64,
}

/// Receives every iteration.
pub trait Observer {
    /// Called after each iteration.
    fn observe(&mut self, it: &Iteration);
}

impl<F: FnMut(&Iteration)> Observer for F {
    fn observe(&mut self, it: &Iteration) {
        self(it)
    }
}

/// Time spent in the two halves of the alternating loop.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    /// Foot points.
    pub foot_points: Duration,
    /// Transform updates.
    pub updates: Duration,
    /// Whole run.
    pub total: Duration,
}

/// The result of [`crate::localize`].
#[derive(Debug, Clone, PartialEq)]
pub struct LocalizeResult {
    /// g = (R, p): model points x appear at y = R x + p.
    pub pose: SE3<f64>,
    /// How the run ended.
    pub status: Status,
    /// The strategy's name.
    pub algorithm: &'static str,
    /// Iterations performed.
    pub iterations: usize,
    /// E_0, E_1, …, E_k.
    pub objective_history: Vec<f64>,
    /// Signed distances of g⁻¹ y_i to their faces, in input order (positive outside).
    pub residuals: Vec<f64>,
    /// Undetermined twists (model frame, unit ‖·‖_L), empty for a regular problem.
    pub free_twists: Vec<Twist<f64>>,
    /// Foot-point parameters at the end (warm starts for a next run).
    pub parameters: Vec<(f64, f64)>,
    /// Timings.
    pub timings: Timings,
}

impl LocalizeResult {
    /// The final objective E = Σ w d².
    pub fn objective(&self) -> f64 {
        self.objective_history.last().copied().unwrap_or(f64::NAN)
    }

    /// The root mean square of the residuals.
    pub fn rms(&self) -> f64 {
        if self.residuals.is_empty() {
            return 0.0;
        }
        (self.residuals.iter().map(|r| r * r).sum::<f64>() / self.residuals.len() as f64).sqrt()
    }
}
