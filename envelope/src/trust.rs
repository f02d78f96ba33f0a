//! The trust-region core of every sequential LP of the workspace: the radius and its update,
//! the termination tests and their statuses, and the loop for problems whose parameters are not
//! a pose.
//!
//! A step δ of a model (an LP or QP over a box ‖δ‖∞ ≤ Δ) is taken when it lowers the true merit
//! beyond rounding; then Δ doubles if the step reached the box. A rejected step halves the
//! radius below the step's own size, Δ ← ½ min(‖δ‖, Δ). The run ends
//! - converged (`stationary`) when a rejected step certifies first-order stationarity: its
//!   model's predicted decrease is no larger than the tolerance τ = max(δ₁(1 + |E|), the
//!   solve's own resolution, rounding) *extrapolated to the first radius Δ₀*. The model is
//!   convex, so its predicted decrease pred(Δ) is concave in Δ with pred(0) = 0: a step inside
//!   the box is the model's global optimum (pred(∞) = pred(Δ) ≤ τ), and a step on the box
//!   bounds pred(Δ₀) ≤ pred(Δ)·Δ₀/Δ. A small prediction in a small box proves nothing (it
//!   is small because the box is), which is why the radius enters;
//! - converged (`relative_decrease`) when an accepted step lowered the merit by at most
//!   δ₁(1 + |E|) (when δ₁ > 0);
//! - converged (`step_size`) when an accepted step was no longer than the smallest radius;
//! - `no_descent` when the radius collapsed below its smallest value while the model still
//!   predicted a decrease the merit did not show (the model is wrong at every scale tried);
//! - `max_iterations` otherwise.
//!
//! [`TrustRadius`] is the state shared by the pose engine ([`crate::engine::Slp`], a strategy
//! of the one executor of `localize`) and [`minimize`], the loop of the element fits
//! (Chebyshev, inscribed, circumscribed) and the L1 datum fit in `tolerance`.
//!
//! ```
//! use envelope::trust::{minimize, Step, TrustModel, TrustOptions};
//! // min |x − 3| by LP steps: the model of |x − 3| at x is exact (piecewise linear).
//! struct Abs;
//! impl TrustModel for Abs {
//!     type Point = f64;
//!     type Error = ();
//!     fn merit(&self, x: &f64) -> f64 {
//!         (x - 3.0).abs()
//!     }
//!     fn step(&mut self, x: &f64, merit: f64, radius: f64) -> Result<Step, ()> {
//!         let d = (3.0 - x).clamp(-radius, radius);
//!         Ok(Step::new(vec![d], merit - (x + d - 3.0).abs(), 0.0))
//!     }
//!     fn retract(&self, x: &f64, delta: &[f64]) -> f64 {
//!         x + delta[0]
//!     }
//! }
//! let r = minimize(&mut Abs, 0.0, &TrustOptions::new(0.5, 1e-12, 100)).unwrap();
//! assert_eq!(r.point, 3.0);
//! assert!(r.status.is_converged());
//! ```

use localize::{ConvergedBy, Status};

/// The relative rounding below which a lower merit is no decrease.
const ROUNDING: f64 = 1e-15;

/// A trust radius Δ with its first value, its floor and the size of the last accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrustRadius {
    radius: f64,
    initial: f64,
    min: f64,
    last_step: Option<f64>,
}

impl TrustRadius {
    /// A radius `initial` that may shrink to `min`.
    pub fn new(initial: f64, min: f64) -> Self {
        Self {
            radius: initial,
            initial,
            min,
            last_step: None,
        }
    }
    /// Whether a model step of box size ‖δ‖∞ = `step` at the current radius, predicting
    /// `predicted`, certifies stationarity to `tolerance`: inside the box (the model's own
    /// optimum) when `predicted` ≤ `tolerance`; on it when `predicted`·Δ₀/Δ ≤ `tolerance`
    /// (the convex model's decrease at the first radius is at most that).
    pub fn certifies(&self, step: f64, predicted: f64, tolerance: f64) -> bool {
        let on_box = step >= 0.99 * self.radius;
        let reach = if on_box && self.radius < self.initial {
            self.initial / self.radius
        } else {
            1.0
        };
        predicted * reach <= tolerance
    }
    /// The current radius Δ.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The step of size `step` was taken; `on_box` when it reached the box (then Δ doubles).
    pub fn accepted(&mut self, step: f64, on_box: bool) {
        if on_box {
            self.radius *= 2.0;
        }
        self.last_step = Some(step);
    }
    /// The step of size `step` was rejected: Δ ← ½ min(step, Δ).
    pub fn rejected(&mut self, step: f64) {
        self.radius = 0.5 * step.min(self.radius);
        self.last_step = None;
    }
    /// The end of a run decided by the radius alone: converged by step size when the last
    /// accepted step was no longer than the floor, no descent when the radius fell to it.
    pub fn terminate(&self) -> Option<Status> {
        if self.last_step.is_some_and(|s| s <= self.min) {
            Some(Status::Converged {
                by: ConvergedBy::StepSize,
            })
        } else if self.radius <= self.min {
            Some(Status::NoDescent)
        } else {
            None
        }
    }
}

/// The tolerance of the stationarity certificate at a merit `merit`: the relative test's
/// δ₁(1 + |E|), the solve's `resolution`, or rounding, whichever is largest.
pub fn stationarity_tolerance(merit: f64, relative_decrease: f64, resolution: f64) -> f64 {
    let scale = 1.0 + merit.abs();
    (ROUNDING * scale)
        .max(relative_decrease * scale)
        .max(resolution)
}

/// One model step: the parameter change, the decrease of the merit the model predicts, and the
/// resolution of that prediction (the solver's accuracy on the model's optimum).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Step {
    /// δ in the model's local parameters.
    pub delta: Vec<f64>,
    /// The predicted decrease, model(0) − model(δ).
    pub predicted: f64,
    /// How far the predicted decrease may be off through the solve alone.
    pub resolution: f64,
}

impl Step {
    /// A step δ with its predicted decrease and that prediction's resolution.
    pub fn new(delta: Vec<f64>, predicted: f64, resolution: f64) -> Self {
        Self {
            delta,
            predicted,
            resolution,
        }
    }
    /// ‖δ‖∞, the size the box bounds.
    pub fn size(&self) -> f64 {
        self.delta.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// A problem for [`minimize`]: a merit on some parameters, a model step within a box, and the
/// retraction that applies a step.
pub trait TrustModel {
    /// The parameters (an element, a plane, …).
    type Point: Clone;
    /// The model's own error (a solver failure).
    type Error;
    /// The true merit at `x` (a non-finite merit is never accepted).
    fn merit(&self, x: &Self::Point) -> f64;
    /// The model's step at `x` (of merit `merit`) within the box ‖δ‖∞ ≤ `radius`.
    fn step(
        &mut self,
        x: &Self::Point,
        merit: f64,
        radius: f64,
    ) -> core::result::Result<Step, Self::Error>;
    /// The parameters after the step δ.
    fn retract(&self, x: &Self::Point, delta: &[f64]) -> Self::Point;
    /// Whether `x` may be accepted at all (finite parameters). Default: yes.
    fn admissible(&self, _x: &Self::Point) -> bool {
        true
    }
    /// Told of each accepted point; an error ends the run (an unbounded element). Default:
    /// nothing.
    fn accepted(&mut self, _x: &Self::Point) -> core::result::Result<(), Self::Error> {
        Ok(())
    }
}

/// The limits of [`minimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TrustOptions {
    /// The first radius.
    pub initial: f64,
    /// The smallest radius (and step) before the run ends.
    pub min: f64,
    /// The most iterations (model steps).
    pub max_iterations: usize,
    /// δ₁ of the relative-decrease test (0: only the stationarity and step tests).
    pub relative_decrease: f64,
}

impl TrustOptions {
    /// A first radius, its floor and an iteration limit; no relative-decrease test.
    pub fn new(initial: f64, min: f64, max_iterations: usize) -> Self {
        Self {
            initial,
            min,
            max_iterations,
            relative_decrease: 0.0,
        }
    }
    /// With the relative-decrease test δ₁.
    pub fn with_relative_decrease(mut self, delta: f64) -> Self {
        self.relative_decrease = delta;
        self
    }
}

/// The result of [`minimize`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Minimized<X> {
    /// The last accepted parameters.
    pub point: X,
    /// Their merit.
    pub merit: f64,
    /// Model steps taken (accepted and rejected).
    pub iterations: usize,
    /// How the run ended.
    pub status: Status,
}

/// Minimizes `model`'s merit from `start` by trust-region model steps (the rules of the module
/// documentation).
pub fn minimize<M: TrustModel>(
    model: &mut M,
    start: M::Point,
    options: &TrustOptions,
) -> core::result::Result<Minimized<M::Point>, M::Error> {
    let mut x = start;
    let mut f = model.merit(&x);
    let mut radius = TrustRadius::new(options.initial, options.min);
    let mut iterations = 0;
    let mut status = Status::MaxIterations;
    if !f.is_finite() {
        status = Status::Diverged;
    }
    while matches!(status, Status::MaxIterations) && iterations < options.max_iterations {
        if let Some(s) = radius.terminate() {
            status = s;
            break;
        }
        iterations += 1;
        let step = model.step(&x, f, radius.radius())?;
        let size = step.size();
        let trial = model.retract(&x, &step.delta);
        let ft = model.merit(&trial);
        if model.admissible(&trial) && ft.is_finite() && ft < f - ROUNDING * (1.0 + f.abs()) {
            let decrease = f - ft;
            x = trial;
            f = ft;
            radius.accepted(size, size >= 0.99 * radius.radius());
            model.accepted(&x)?;
            if options.relative_decrease > 0.0
                && decrease <= options.relative_decrease * (1.0 + f.abs())
            {
                status = Status::Converged {
                    by: ConvergedBy::RelativeDecrease,
                };
            }
        } else {
            let tolerance = stationarity_tolerance(f, options.relative_decrease, step.resolution);
            let certified = radius.certifies(size, step.predicted, tolerance);
            radius.rejected(size);
            if certified {
                status = Status::Converged {
                    by: ConvergedBy::Stationary,
                };
            }
        }
    }
    if matches!(status, Status::MaxIterations) {
        if let Some(s) = radius.terminate() {
            status = s;
        }
    }
    Ok(Minimized {
        point: x,
        merit: f,
        iterations,
        status,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// max(|x − 1|, |y + 2|) + 0.1 (x² ) stepped by a model that ignores the quadratic term
    /// (a wrong model at large radii): the loop must still reach (1, −2) up to the quadratic's
    /// pull, and say converged.
    struct Cheb;
    impl TrustModel for Cheb {
        type Point = [f64; 2];
        type Error = ();
        fn merit(&self, p: &[f64; 2]) -> f64 {
            (p[0] - 1.0).abs().max((p[1] + 2.0).abs())
        }
        fn step(&mut self, p: &[f64; 2], merit: f64, r: f64) -> Result<Step, ()> {
            let d = [(1.0 - p[0]).clamp(-r, r), (-2.0 - p[1]).clamp(-r, r)];
            let after = self.merit(&[p[0] + d[0], p[1] + d[1]]);
            Ok(Step::new(d.to_vec(), merit - after, 0.0))
        }
        fn retract(&self, p: &[f64; 2], d: &[f64]) -> [f64; 2] {
            [p[0] + d[0], p[1] + d[1]]
        }
    }

    #[test]
    fn an_exact_model_reaches_the_optimum_and_says_stationary() {
        let r = minimize(&mut Cheb, [10.0, 10.0], &TrustOptions::new(0.5, 1e-12, 200)).unwrap();
        assert_eq!(r.point, [1.0, -2.0]);
        assert_eq!(r.merit, 0.0);
        // Below the optimum nothing decreases and the model predicts nothing.
        assert_eq!(
            r.status,
            Status::Converged {
                by: ConvergedBy::Stationary
            }
        );
    }

    /// A model that always predicts a decrease the merit never shows.
    struct Liar;
    impl TrustModel for Liar {
        type Point = f64;
        type Error = ();
        fn merit(&self, x: &f64) -> f64 {
            x * x
        }
        fn step(&mut self, _x: &f64, _m: f64, r: f64) -> Result<Step, ()> {
            Ok(Step::new(vec![r], 1.0, 0.0))
        }
        fn retract(&self, x: &f64, d: &[f64]) -> f64 {
            x + d[0]
        }
    }

    #[test]
    fn a_wrong_model_ends_without_descent_not_converged() {
        let r = minimize(&mut Liar, 0.0, &TrustOptions::new(1.0, 1e-9, 500)).unwrap();
        assert_eq!(r.point, 0.0);
        assert_eq!(r.status, Status::NoDescent);
    }

    #[test]
    fn the_iteration_limit_is_a_status() {
        let r = minimize(&mut Cheb, [1e6, 0.0], &TrustOptions::new(0.5, 1e-12, 3)).unwrap();
        assert_eq!(r.iterations, 3);
        assert_eq!(r.status, Status::MaxIterations);
    }

    #[test]
    fn the_radius_grows_on_the_box_and_shrinks_below_a_rejected_step() {
        let mut t = TrustRadius::new(1.0, 1e-3);
        t.accepted(1.0, true);
        assert_eq!(t.radius(), 2.0);
        t.rejected(0.5);
        assert_eq!(t.radius(), 0.25);
        assert_eq!(t.terminate(), None);
        t.accepted(1e-4, false);
        assert_eq!(
            t.terminate(),
            Some(Status::Converged {
                by: ConvergedBy::StepSize
            })
        );
    }
}
