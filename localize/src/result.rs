//! The result of a localization run.

use lie::{Twist, SE3};
use std::ops::ControlFlow;
use std::time::Duration;

/// Why a converged run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ConvergedBy {
    /// 1 − E_k/E_{k−1} < δ1.
    RelativeDecrease,
    /// E_k < δ2.
    ObjectiveFloor,
    /// The accepted step fell below the step tolerance.
    StepSize,
    /// A trust-region step was rejected while its model predicted no decrease beyond rounding:
    /// the pose is stationary for the strategy's model (first-order optimality of the
    /// subproblem).
    Stationary,
}

impl ConvergedBy {
    /// The name used in JSON output: relative_decrease, objective_floor, step_size, stationary.
    pub fn as_str(&self) -> &'static str {
        match self {
            ConvergedBy::RelativeDecrease => "relative_decrease",
            ConvergedBy::ObjectiveFloor => "objective_floor",
            ConvergedBy::StepSize => "step_size",
            ConvergedBy::Stationary => "stationary",
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", tag = "status", content = "by")
)]
#[non_exhaustive]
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
    /// The acceptance rule found no descent: backtracking along the proposed step never lowered
    /// the merit, or a trust region collapsed below its smallest radius. The pose is the last
    /// accepted one; it is not certified as converged.
    NoDescent,
    /// The run's time limit ([`crate::LocalizeOptions::time_limit`]) was reached: the pose is
    /// the last accepted one.
    TimeLimit,
    /// An observer stopped the run: the pose is the last accepted one.
    Stopped,
}

impl Status {
    /// The name used in JSON output: converged, max_iterations, diverged, degenerate,
    /// no_descent, time_limit, stopped.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Converged { .. } => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Diverged => "diverged",
            Status::Degenerate => "degenerate",
            Status::NoDescent => "no_descent",
            Status::TimeLimit => "time_limit",
            Status::Stopped => "stopped",
        }
    }

    /// The termination reason in one word: the status, or for a converged run the criterion
    /// (relative_decrease, objective_floor, step_size, stationary).
    pub fn reason(&self) -> &'static str {
        match self {
            Status::Converged { by } => by.as_str(),
            other => other.as_str(),
        }
    }

    /// True for [`Status::Converged`].
    pub fn is_converged(&self) -> bool {
        matches!(self, Status::Converged { .. })
    }
}

/// What one iteration did (for observers: traces, plots, progress).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Iteration {
    /// k (1-based).
    pub k: usize,
    /// g^k (the current pose: unchanged when the proposal was rejected).
    pub pose: SE3<f64>,
    /// The merit E_k at g^k (for least-squares strategies E_k = Σ w d_i²).
    pub objective: f64,
    /// ‖(v, L ω)‖ of the accepted step (0 when rejected).
    pub step: f64,
    /// The backtracking factor t accepted (1 without backtracking).
    pub step_factor: f64,
    /// Whether the proposal was accepted (always under [`crate::Acceptance::None`]).
    pub accepted: bool,
    /// The foot-point passes of the run so far (one per trial pose; the correspondence stage
    /// of unlabelled points reuses them for the next proposal).
    pub foot_point_passes: usize,
    /// The weighting stage's level (1-based; 1 without weighting) and its scale.
    pub level: usize,
    /// The weighting stage's scale at this level (none without weighting).
    pub scale: Option<f64>,
    /// The points whose nearest face changed at this iteration (unlabelled points).
    pub reassigned: usize,
    /// The strategy's own state ([`crate::UpdateStrategy::state`]: a trust radius, a
    /// damping), by name.
    pub strategy_state: Vec<(&'static str, f64)>,
    /// Time since the start of the run.
    pub elapsed: Duration,
}

/// Receives every iteration, and may stop the run ([`ControlFlow::Break`]: the run ends with
/// [`Status::Stopped`]).
pub trait Observer {
    /// Called after each iteration.
    fn observe(&mut self, it: &Iteration) -> ControlFlow<()>;
}

/// Any closure of an iteration is an observer that never stops a run.
impl<F: FnMut(&Iteration)> Observer for F {
    fn observe(&mut self, it: &Iteration) -> ControlFlow<()> {
        self(it);
        ControlFlow::Continue(())
    }
}

/// An observer that stops the run when its closure says so (returns true): the run then ends
/// with [`Status::Stopped`] at its last accepted pose.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct StopWhen<F>(pub F);

impl<F: FnMut(&Iteration) -> bool> StopWhen<F> {
    /// An observer that stops the run at the first iteration `stop` returns true for.
    pub fn new(stop: F) -> Self {
        Self(stop)
    }
}

impl<F: FnMut(&Iteration) -> bool> Observer for StopWhen<F> {
    fn observe(&mut self, it: &Iteration) -> ControlFlow<()> {
        if (self.0)(it) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Time spent in the two halves of the alternating loop.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct LocalizeResult {
    /// g = (R, p): model points x appear at y = R x + p.
    pub pose: SE3<f64>,
    /// How the run ended.
    pub status: Status,
    /// The strategy's name.
    pub algorithm: String,
    /// Iterations performed.
    pub iterations: usize,
    /// The merit of the initial pose and of every accepted iterate: E_0, E_1, …, E_k.
    pub objective_history: Vec<f64>,
    /// Signed distances of g⁻¹ y_i to their faces, in input order (positive outside).
    pub residuals: Vec<f64>,
    /// Undetermined twists (model frame, unit ‖·‖_L), empty for a regular problem.
    pub free_twists: Vec<Twist<f64>>,
    /// Foot-point parameters at the end (warm starts for a next run).
    pub parameters: Vec<(f64, f64)>,
    /// Proposals the acceptance rule rejected (trust region), over the run.
    pub rejected: usize,
    /// The foot points at the final pose, as the strategies saw them (normals the gradients of
    /// the signed distances, offsets applied: [`crate::Problem::foot_points`]); not serialized.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub foot_points: Vec<homing::FootPoint>,
    /// Timings.
    pub timings: Timings,
    /// The face index of every point at the end (unlabelled points: their nearest face).
    pub faces: Vec<usize>,
    /// Every point's relative weight at the end (1 without weighting; the kernel's, the
    /// trim's and the gate's factor otherwise).
    pub weights: Vec<f64>,
    /// The points whose final relative weight is below a tenth (empty without weighting).
    pub outliers: Vec<usize>,
    /// The weighting stage's scale at every level, first to last (empty without weighting):
    /// the annealing path of a given scale.
    pub scale_path: Vec<f64>,
    /// Foot-point passes over all the points (one per trial pose).
    pub foot_point_passes: usize,
}

impl LocalizeResult {
    /// The weighting stage's final scale (none without weighting).
    pub fn scale(&self) -> Option<f64> {
        self.scale_path.last().copied()
    }

    /// The final merit (for least-squares strategies E = Σ w d²); NaN only for a result built
    /// by hand with an empty history.
    pub fn objective(&self) -> f64 {
        self.objective_history.last().copied().unwrap_or(f64::NAN)
    }

    /// The root mean square of the residuals of the points kept: all but [`Self::outliers`]
    /// (the plain [`Self::rms`] without weighting).
    pub fn inlier_rms(&self) -> f64 {
        let mut out = self.outliers.clone();
        out.sort_unstable();
        let kept: Vec<f64> = self
            .residuals
            .iter()
            .enumerate()
            .filter(|(i, _)| out.binary_search(i).is_err())
            .map(|(_, r)| r * r)
            .collect();
        if kept.is_empty() {
            return 0.0;
        }
        (kept.iter().sum::<f64>() / kept.len() as f64).sqrt()
    }

    /// The root mean square of the residuals.
    pub fn rms(&self) -> f64 {
        if self.residuals.is_empty() {
            return 0.0;
        }
        (self.residuals.iter().map(|r| r * r).sum::<f64>() / self.residuals.len() as f64).sqrt()
    }
}
