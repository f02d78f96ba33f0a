//! Robust localization: the executor's weighting stage ([`crate::weighting`]: M-estimators by
//! iteratively reweighted least squares, a trim for partial overlap, a distance gate, a given
//! scale reached by annealing) around any update strategy, in one run.
//!
//! The result carries the final weighted problem of the kept points
//! ([`RobustResult::problem`]): reliability bounds formed on it use the inliers and their
//! robust weights (the F-test and covariance models then treat the weights as known, which the
//! result states).

use crate::error::{Error, Result};
use crate::weighting::{Kernel, Weighting};
use crate::{localize, LocalizeOptions, LocalizeResult, Problem, UpdateStrategy};
use lie::SE3;

/// Options of [`robust_localize`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RobustOptions {
    /// The kernel; `None`: least squares on the points the trim and the gate keep.
    pub kernel: Option<Kernel>,
    /// The tuning constant c (default: the kernel's).
    pub constant: Option<f64>,
    /// A given scale s (model units); default: the MAD of each round's residuals.
    pub scale: Option<f64>,
    /// Keep this fraction of the points with the smallest |r| (0 < f ≤ 1).
    pub trim: Option<f64>,
    /// Give weight 0 to the points with |r| above this distance.
    pub gate: Option<f64>,
    /// The largest number of levels (re-weightings) (default 50).
    pub max_rounds: usize,
    /// The options of each localization.
    pub local: LocalizeOptions,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            kernel: Some(Kernel::Tukey),
            constant: None,
            scale: None,
            trim: None,
            gate: None,
            max_rounds: 50,
            local: LocalizeOptions::default(),
        }
    }
}

impl RobustOptions {
    /// The default options with `kernel`.
    pub fn new(kernel: Option<Kernel>) -> Self {
        Self {
            kernel,
            ..Self::default()
        }
    }
    /// With a tuning constant.
    pub fn with_constant(mut self, c: f64) -> Self {
        self.constant = Some(c);
        self
    }
    /// With a given scale.
    pub fn with_scale(mut self, s: f64) -> Self {
        self.scale = Some(s);
        self
    }
    /// Keeping a fraction of the points.
    pub fn with_trim(mut self, fraction: f64) -> Self {
        self.trim = Some(fraction);
        self
    }
    /// With a distance gate.
    pub fn with_gate(mut self, gate: f64) -> Self {
        self.gate = Some(gate);
        self
    }
    /// With the options of each localization.
    pub fn with_local(mut self, local: LocalizeOptions) -> Self {
        self.local = local;
        self
    }

    /// The weighting stage of these options.
    pub fn weighting(&self) -> Weighting {
        Weighting {
            kernel: self.kernel,
            constant: self.constant,
            scale: self.scale,
            trim: self.trim,
            gate: self.gate,
            max_levels: self.max_rounds,
            ..Weighting::default()
        }
    }

    /// Rejects a non-positive constant, scale or gate, a trim fraction outside (0, 1], and
    /// options without a kernel, a trim or a gate ([`Weighting::validate`]).
    pub fn validate(&self) -> Result<()> {
        self.local.validate()?;
        self.weighting().validate()
    }

    /// The executor's options: the local ones with this weighting stage.
    pub fn executor(&self) -> LocalizeOptions {
        self.local.clone().with_weighting(self.weighting())
    }
}

/// The result of [`robust_localize`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct RobustResult {
    /// The run: every point, with the weighting stage's weights.
    pub fit: LocalizeResult,
    /// The final pose.
    pub pose: SE3<f64>,
    /// Every point's signed distance at the final pose (the original order).
    pub residuals: Vec<f64>,
    /// Every point's final weight relative to its own (0 for the excluded).
    pub weights: Vec<f64>,
    /// The indices of the outliers (final relative weight < 0.1).
    pub outliers: Vec<usize>,
    /// The last scale s.
    pub scale: f64,
    /// Levels (re-weightings) run.
    pub rounds: usize,
    /// The weighted problem of the kept points: the one to form reliability bounds on.
    pub problem: Problem,
}

pub use crate::weighting::median;

impl RobustResult {
    /// The robust result of a run of the executor with a weighting stage on `problem`.
    pub fn of(problem: &Problem, fit: LocalizeResult) -> Result<Self> {
        let kept = problem
            .labelled_as(&fit.faces, Some(&fit.weights))
            .map_err(|e| Error::TooFewKept {
                kept: fit.weights.iter().filter(|&&w| w > 1e-12).count(),
                of: fit.weights.len(),
                cause: Box::new(e),
            })?;
        Ok(Self {
            pose: fit.pose,
            residuals: fit.residuals.clone(),
            weights: fit.weights.clone(),
            outliers: fit.outliers.clone(),
            scale: fit.scale().unwrap_or(0.0),
            rounds: fit.scale_path.len(),
            problem: kept,
            fit,
        })
    }
}

/// Robust localization of `problem` from `initial` with `strategy` (any of the executor's):
/// one run of the executor with the weighting stage of `options`.
pub fn robust_localize(
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &RobustOptions,
) -> Result<RobustResult> {
    options.validate()?;
    let fit = localize(problem, strategy, initial, &options.executor(), None)?;
    RobustResult::of(problem, fit)
}
