//! The JSON documents of `cas`, as `Serialize` types. Field names are an interface (other
//! programs parse them): they may be added to, never renamed or given another meaning.

use lie::{Twist, SE3};
use serde::Serialize;
use tolerance::{FaceZone, Reliability};

/// The reliability of a result as `cas localize` reports it: the library's [`Reliability`]
/// (confidence, dof, determined, determined_only, residual, f_test and covariance with their
/// bounds, σ̂ and the 6×6 matrix) and whether the requirements were met.
#[derive(Debug, Serialize)]
pub struct ReliabilityJson<'a> {
    /// The bounds.
    #[serde(flatten)]
    pub reliability: &'a Reliability,
    /// False when a bound exceeds `--require-translation` or `--require-rotation-deg`.
    pub requirements_met: bool,
}

/// `cas localize --json`.
#[derive(Debug, Serialize)]
pub struct LocalizeJson<'a> {
    /// The pose (4×4 rows): model points x appear at y = R x + p.
    pub transform: SE3<f64>,
    /// The algorithm's name.
    pub algorithm: &'a str,
    /// converged, max_iterations, diverged, degenerate, no_descent.
    pub status: &'static str,
    /// The termination reason: the status, or the criterion that stopped a converged run.
    pub reason: &'static str,
    /// Iterations.
    pub iterations: usize,
    /// The final objective Σ w d².
    pub objective: f64,
    /// The RMS of the residuals (every point, outliers included).
    pub rms: f64,
    /// With weighting (--robust, --trim, --max-distance): the RMS of the points kept, the
    /// outliers left out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inlier_rms: Option<f64>,
    /// The twists the points do not determine (model frame), [v, ω].
    pub free_twists: &'a [Twist<f64>],
    /// Signed distances per point, input order.
    pub residuals: &'a [f64],
    /// Symmetric algorithms: dim G0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub g0_dim: Option<usize>,
    /// Symmetric algorithms: the last iterate (the transform is the coset representative).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_iterate: Option<SE3<f64>>,
    /// With --confidence: the bounds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reliability: Option<ReliabilityJson<'a>>,
    /// With --confidence: the least-squares zones of the finished faces.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faces: Option<&'a [FaceZone]>,
    /// With --robust, --trim or --max-distance: the indices of the outliers (also in `robust`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outliers: Option<&'a [usize]>,
    /// With --robust, --trim or --max-distance: the robust estimation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust: Option<RobustJson<'a>>,
}

/// The robust estimation of `cas localize --robust … --json`.
#[derive(Debug, Serialize)]
pub struct RobustJson<'a> {
    /// huber, cauchy, tukey, geman-mcclure, or null (trim/gate only).
    pub kernel: Option<&'static str>,
    /// The final scale s (model units).
    pub scale: f64,
    /// The scale of every level (a given scale is reached by annealing from the residuals'
    /// spread).
    pub scale_path: &'a [f64],
    /// Levels (re-weightings) run.
    pub rounds: usize,
    /// The points kept (weight > 0).
    pub kept: usize,
    /// The outliers' indices (final weight below a tenth of their own).
    pub outliers: &'a [usize],
    /// Every point's final weight relative to its own.
    pub weights: &'a [f64],
    /// What the reliability bounds were formed on.
    pub bounds_from: &'static str,
}

/// The text verdict of a face's zone against its tolerance.
pub fn tolerance_verdict(within: Option<bool>) -> &'static str {
    match within {
        Some(true) => "  within tolerance",
        Some(false) => "  OUT OF TOLERANCE",
        None => "",
    }
}

/// One iterative stage of `cas hybrid` and `cas inspect` in JSON: its name, its status and the
/// reason in one word each (as `cas localize` prints them), iterations, and the subproblems
/// solved only at reduced accuracy.
#[derive(Serialize)]
pub struct StageJson {
    stage: &'static str,
    status: &'static str,
    reason: &'static str,
    iterations: usize,
    almost_solved: usize,
}

impl From<&envelope::hybrid::StageRun> for StageJson {
    fn from(s: &envelope::hybrid::StageRun) -> Self {
        Self {
            stage: s.stage,
            status: s.status.as_str(),
            reason: s.status.reason(),
            iterations: s.iterations,
            almost_solved: s.almost_solved,
        }
    }
}
