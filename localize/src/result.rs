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

    /// How the residuals of the points kept (all but [`Self::outliers`]) spread, with the
    /// robust spread never below `floor` (e.g. 10⁻⁶ of the part's size, so that an exact fit
    /// is not judged by its rounding): [`ResidualSpread::of`].
    pub fn residual_spread(&self, floor: f64) -> ResidualSpread {
        ResidualSpread::of(&self.residuals, &self.outliers, floor)
    }

    /// The root mean square of the residuals.
    pub fn rms(&self) -> f64 {
        if self.residuals.is_empty() {
            return 0.0;
        }
        (self.residuals.iter().map(|r| r * r).sum::<f64>() / self.residuals.len() as f64).sqrt()
    }
}

/// How a result's residuals spread ([`LocalizeResult::residual_spread`]): their rms beside the
/// robust spread of the typical point (s = 1.4826·median |d|, the standard deviation of
/// Gaussian residuals) and the number of points beyond [`ResidualSpread::FAR`]·s. A
/// least-squares fit pulled by outliers has an rms many times s (a scan with 10 % of its points
/// 1-20 mm off: rms 6.7, s 0.64), Gaussian noise gives rms ≈ s and uniform form error
/// rms ≈ 0.78 s (over ±a: rms a/√3, s 0.74 a): [`ResidualSpread::suggests_outliers`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ResidualSpread {
    /// The points counted (those kept, with a finite residual).
    pub points: usize,
    /// Their root mean square residual.
    pub rms: f64,
    /// The robust spread s = max(1.4826·median |d|, floor).
    pub scale: f64,
    /// The points with |d| > [`Self::FAR`]·s.
    pub far: usize,
}

impl ResidualSpread {
    /// A residual beyond this many robust spreads is far (Gaussian noise: probability 5.7e-7).
    pub const FAR: f64 = 5.0;

    /// The spread of `residuals` but those indexed by `outliers` (any order), non-finite
    /// residuals left out, the robust spread never below `floor` (a negative or non-finite
    /// floor counts as 0).
    pub fn of(residuals: &[f64], outliers: &[usize], floor: f64) -> Self {
        let mut out = outliers.to_vec();
        out.sort_unstable();
        let kept: Vec<f64> = residuals
            .iter()
            .enumerate()
            .filter(|(i, r)| out.binary_search(i).is_err() && r.is_finite())
            .map(|(_, r)| r.abs())
            .collect();
        let n = kept.len();
        let rms = if n == 0 {
            0.0
        } else {
            (kept.iter().map(|r| r * r).sum::<f64>() / n as f64).sqrt()
        };
        let floor = if floor.is_finite() {
            floor.max(0.0)
        } else {
            0.0
        };
        let scale = (1.4826 * crate::weighting::median(&kept)).max(floor);
        let far = kept.iter().filter(|r| **r > Self::FAR * scale).count();
        ResidualSpread {
            points: n,
            rms,
            scale,
            far,
        }
    }

    /// The rms is more than three robust spreads and more than one point in a thousand (at
    /// least one) lies beyond [`Self::FAR`]·s: the residuals are not noise about a good fit
    /// but the pull of outliers on it (the least-squares pose is biased; a robust fit, a trim
    /// or a distance gate is the remedy). False for Gaussian noise (rms ≈ s, far ≈ 0), for
    /// uniform form error (rms ≈ 0.78 s) and for an exact fit (rms below the floor).
    pub fn suggests_outliers(&self) -> bool {
        self.scale > 0.0
            && self.rms > 3.0 * self.scale
            && self.far >= 1
            && self.far as f64 >= 1e-3 * self.points as f64
    }
}

#[cfg(test)]
mod tests {
    use super::ResidualSpread;

    /// Deterministic standard normal deviates (an LCG and Box–Muller).
    fn gaussian(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (a, b) = (uniform(), uniform());
                (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
            })
            .collect()
    }

    #[test]
    fn gaussian_noise_is_not_outliers_and_its_spread_is_sigma() {
        let r: Vec<f64> = gaussian(20_000, 7).iter().map(|x| 0.002 * x).collect();
        let s = ResidualSpread::of(&r, &[], 1e-9);
        assert!((s.scale / 0.002 - 1.0).abs() < 0.03, "{s:?}");
        assert!((s.rms / 0.002 - 1.0).abs() < 0.03, "{s:?}");
        assert!(!s.suggests_outliers(), "{s:?}");
    }

    #[test]
    fn uniform_form_error_is_not_outliers() {
        // Residuals evenly over [-a, a]: rms a/√3, s = 1.4826 a/2.
        let r: Vec<f64> = (0..1001)
            .map(|i| -0.01 + 0.02 * i as f64 / 1000.0)
            .collect();
        let s = ResidualSpread::of(&r, &[], 0.0);
        assert!((s.rms - 0.01 / 3f64.sqrt()).abs() < 1e-5, "{s:?}");
        assert!((s.scale - 1.4826 * 0.005).abs() < 1e-6, "{s:?}");
        assert_eq!(s.far, 0);
        assert!(!s.suggests_outliers());
    }

    #[test]
    fn a_tenth_of_gross_outliers_is_seen_and_leaving_them_out_clears_it() {
        let mut r: Vec<f64> = gaussian(10_000, 3).iter().map(|x| 0.002 * x).collect();
        let outliers: Vec<usize> = (0..r.len()).step_by(10).collect();
        for &i in &outliers {
            r[i] = 1.0 + (i % 19) as f64;
        }
        let s = ResidualSpread::of(&r, &[], 1e-9);
        assert!(s.suggests_outliers(), "{s:?}");
        assert_eq!(s.far, 1000);
        let kept = ResidualSpread::of(&r, &outliers, 1e-9);
        assert!(!kept.suggests_outliers(), "{kept:?}");
        assert_eq!(kept.points, 9000);
    }

    #[test]
    fn an_exact_fit_is_judged_by_its_floor_not_its_rounding() {
        let mut r = vec![1e-16; 100];
        r[3] = 1e-13;
        assert!(ResidualSpread::of(&r, &[], 1e-9).far == 0);
        assert!(!ResidualSpread::of(&r, &[], 1e-9).suggests_outliers());
        // Nothing finite, nothing counted.
        let s = ResidualSpread::of(&[f64::NAN, f64::INFINITY], &[], f64::NAN);
        assert_eq!((s.points, s.far), (0, 0));
        assert!(!s.suggests_outliers());
    }
}
