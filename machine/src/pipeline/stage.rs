//! What a setup reports: each stage as it ends, and the result.

use super::fit::FitReport;
use lie::SE3;
use localize::Measurement;
use nalgebra::Vector3;
use std::time::Instant;
use tolerance::Reliability;

/// What one stage did.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Stage {
    /// "preliminary", "full plan", "adaptive".
    pub name: &'static str,
    /// Points probed in this stage (touches).
    pub probed: usize,
    /// Probe moves that missed (or started in contact).
    pub missed: usize,
    /// Touches rejected as gross outliers (another face touched than planned).
    pub rejected: usize,
    /// Total points after the stage.
    pub points: usize,
    /// Localization iterations over the compensation rounds.
    pub iterations: usize,
    /// Localization runs (the stylus compensation is inside each run: one per localization,
    /// more when gross outliers were dropped and the points localized again).
    pub compensation_rounds: usize,
    /// The objective per iteration, over all rounds.
    pub objective_history: Vec<f64>,
    /// The pose after the stage.
    pub pose: SE3<f64>,
    /// Wall time.
    pub seconds: f64,
}

/// Observers get each stage as it ends (progress on the command line).
pub trait StageObserver {
    /// A stage ended.
    fn stage(&mut self, stage: &Stage);
}

/// The result of a setup.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct SetupResult {
    /// The final pose (model → machine).
    pub pose: SE3<f64>,
    /// The stages in order.
    pub stages: Vec<Stage>,
    /// The probed stylus centers (machine frame) with their planned faces.
    pub centers: Vec<(Vector3<f64>, usize)>,
    /// The compensated surface points of the final localization.
    pub measurements: Vec<Measurement>,
    /// Signed distances of the compensated points at the final pose.
    pub residuals: Vec<f64>,
    /// Reliability of the final pose.
    pub reliability: Reliability,
    /// Whether the bounds meet the requirement (None without one).
    pub requirement_met: Option<bool>,
}

impl Stage {
    pub(crate) fn of(
        name: &'static str,
        probed: usize,
        missed: usize,
        points: usize,
        f: FitReport,
        t: Instant,
    ) -> Self {
        Stage {
            name,
            probed,
            missed,
            rejected: f.rejected,
            points,
            iterations: f.iterations,
            compensation_rounds: f.rounds,
            objective_history: f.history,
            pose: f.pose,
            seconds: t.elapsed().as_secs_f64(),
        }
    }
}
