//! The line searches of paper eq. 12 (STSL) and eq. 13 (SFSL) along a step m̂, with the foot
//! points fixed:
//!
//! - eq. 12: f(λ) = Σ w_i ‖g⁻¹y_i − e^{λm̂} x_i‖²,
//! - eq. 13: f(λ) = Σ w_i ⟨e^{−λm̂} g⁻¹y_i − x_i, n_i⟩²,
//!
//! over λ ∈ (0, 1]. The paper asks for a point that decreases the objective, not the exact
//! minimizer ("we need not find the minimum in the line search", after an interval containing
//! it is determined): [`LineSearch::Wolfe`] brackets the minimum in (0, 1] and shrinks the
//! bracket by cubic interpolation until the strong Wolfe conditions hold (Nocedal and Wright,
//! Algorithms 3.5-3.6). [`LineSearch::Exact`] minimizes f over (0, 1] (a scan of
//! 32 points, then golden sections around the best), for comparison with the published runs.

use lie::{Twist, SE3};
use localize::Correspondences;

/// How the step length λ ∈ (0, 1] is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LineSearch {
    /// λ = 1: the plain TSL/FSL step.
    None,
    /// The first of λ = 1, λ₂, … with the sufficient decrease f(λ) ≤ f(0) + c₁λf'(0) (Armijo,
    /// c₁ = 10⁻⁴), each trial the minimizer of the quadratic through f(0), f'(0) and the last
    /// trial, kept within [0.1, 0.5] of it.
    Armijo,
    /// A λ with the strong Wolfe conditions f(λ) ≤ f(0) + c₁λf'(0), |f'(λ)| ≤ c₂|f'(0)|
    /// (c₁ = 10⁻⁴, c₂ = 0.01), by bracketing and cubic interpolation; λ = 1 when f still descends
    /// there.
    #[default]
    Wolfe,
    /// The minimizer of f over (0, 1] to about 1e-10.
    Exact,
    /// No search on eq. 12/13: the executor's safeguard instead (`localize`'s
    /// [`Acceptance::Backtracking`](localize::Acceptance::Backtracking)), which halves the step
    /// until the *true* objective, with the foot points of the trial pose, does not increase
    /// (eq. 11 by construction).
    Safeguard,
}

/// Which of the two line-search objectives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Along {
    /// Eq. 12.
    PointToPoint,
    /// Eq. 13.
    PointToPlane,
}

/// f(λ) of eq. 12 or 13 and its derivative f'(λ). With g_λ = e^{λm̂} = (R_λ, p_λ) and
/// m̂z = ω × z + v: for eq. 12, d/dλ g_λx = R_λ(m̂x), so f' = −2 Σ w ⟨y − g_λx, R_λ(m̂x)⟩; for
/// eq. 13, d/dλ g_λ⁻¹y = −m̂(g_λ⁻¹y), so f' = −2 Σ w ⟨z − x, n⟩⟨m̂z, n⟩ with z = g_λ⁻¹y.
pub(crate) fn objective(
    c: &Correspondences<'_>,
    m: &Twist<f64>,
    along: Along,
    lambda: f64,
) -> (f64, f64) {
    let g = SE3::exp(&m.scale(lambda));
    let velocity = |z: &nalgebra::Vector3<f64>| m.omega.cross(z) + m.v;
    let mut f = 0.0;
    let mut df = 0.0;
    match along {
        Along::PointToPoint => {
            let r = g.rotation().matrix();
            for ((y, x), w) in c.transformed.iter().zip(c.feet).zip(c.weights) {
                let e = y - g.act_point(x);
                f += w * e.norm_squared();
                df -= 2.0 * w * e.dot(&(r * velocity(x)));
            }
        }
        Along::PointToPlane => {
            let gi = g.inverse();
            for (y, x, n, w) in c.planes() {
                let z = gi.act_point(y);
                let d = n.dot(&(z - x));
                f += w * d * d;
                df -= 2.0 * w * d * n.dot(&velocity(&z));
            }
        }
    }
    (f, df)
}

/// Sufficient decrease c₁ and curvature c₂ of the Wolfe conditions.
const C1: f64 = 1e-4;
/// c₂ = 0.01: an accurate search. The TSL step can overshoot the minimum along it by a factor
/// of four or more far from the solution (the paper's Section 4 run), and where the search stops
/// decides where STSL ends along weakly determined directions: c₂ = 0.1 stopped 7e-3 mm from the
/// exact search's end point there, c₂ = 0.01 within 1e-4.
const C2: f64 = 0.01;

/// The step length λ ∈ [0, 1] along m (0 when no decrease was found: the current pose is then
/// stationary along m).
pub(crate) fn step_length(
    search: LineSearch,
    c: &Correspondences<'_>,
    m: &Twist<f64>,
    along: Along,
) -> f64 {
    let phi = |lambda: f64| objective(c, m, along, lambda);
    match search {
        LineSearch::None | LineSearch::Safeguard => 1.0,
        LineSearch::Armijo => {
            let (f0, d0) = phi(0.0);
            if !(d0 < 0.0) {
                return 0.0;
            }
            let mut lambda = 1.0;
            for _ in 0..40 {
                let fl = phi(lambda).0;
                if fl <= f0 + C1 * lambda * d0 {
                    return lambda;
                }
                // Minimizer of the quadratic through f(0), f'(0) and f(λ), kept in [0.1λ, 0.5λ].
                let a = (fl - f0 - d0 * lambda) / (lambda * lambda);
                let t = if a > 0.0 && a.is_finite() {
                    -d0 / (2.0 * a)
                } else {
                    0.5 * lambda
                };
                lambda = t.clamp(0.1 * lambda, 0.5 * lambda);
            }
            0.0
        }
        LineSearch::Wolfe => {
            let (f0, d0) = phi(0.0);
            if !(d0 < 0.0) {
                return 0.0;
            }
            let (f1, d1) = phi(1.0);
            if f1 <= f0 + C1 * d0 && (d1.abs() <= -C2 * d0 || d1 < 0.0) {
                // λ = 1 satisfies both conditions, or f still descends at the end of (0, 1].
                return 1.0;
            }
            if f1 > f0 + C1 * d0 || f1 >= f0 {
                zoom(&phi, (0.0, f0, d0), (1.0, f1, d1), f0, d0)
            } else {
                // f1 is sufficiently lower and f'(1) ≥ 0: the minimum lies in (0, 1).
                zoom(&phi, (1.0, f1, d1), (0.0, f0, d0), f0, d0)
            }
        }
        LineSearch::Exact => {
            let f = |t: f64| phi(t).0;
            let n = 32;
            let mut best = (0.0, f(0.0));
            for i in 1..=n {
                let t = i as f64 / n as f64;
                let ft = f(t);
                if ft < best.1 {
                    best = (t, ft);
                }
            }
            if best.0 == 0.0 {
                // No grid point decreases f: look between 0 and the first grid point.
                best.0 = 0.5 / n as f64;
            }
            let h = 1.0 / n as f64;
            let t =
                lie::scalar::golden_section(f, (best.0 - h).max(0.0), (best.0 + h).min(1.0), 1e-10);
            if f(t) < f(0.0) {
                t
            } else {
                0.0
            }
        }
    }
}

/// The zoom phase of the Wolfe search (Nocedal and Wright, Algorithm 3.6): `lo` satisfies the
/// sufficient decrease with the lowest f so far, and the minimum lies between `lo` and `hi`.
/// Trials are minimizers of the cubic through both ends, kept inside the interval.
fn zoom(
    phi: &dyn Fn(f64) -> (f64, f64),
    mut lo: (f64, f64, f64),
    mut hi: (f64, f64, f64),
    f0: f64,
    d0: f64,
) -> f64 {
    for _ in 0..40 {
        let t = cubic_minimizer(lo, hi);
        let (ft, dt) = phi(t);
        if ft > f0 + C1 * t * d0 || ft >= lo.1 {
            hi = (t, ft, dt);
        } else {
            if dt.abs() <= -C2 * d0 {
                return t;
            }
            if dt * (hi.0 - lo.0) >= 0.0 {
                hi = lo;
            }
            lo = (t, ft, dt);
        }
        if (hi.0 - lo.0).abs() <= 1e-12 {
            break;
        }
    }
    lo.0
}

/// The minimizer of the cubic interpolating f and f' at a and b, safeguarded into the middle 80%
/// of the interval (bisection when the cubic has no interior minimum).
fn cubic_minimizer(a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
    let (x0, f0, g0) = a;
    let (x1, f1, g1) = b;
    let h = x1 - x0;
    let d1 = g0 + g1 - 3.0 * (f1 - f0) / h;
    let disc = d1 * d1 - g0 * g1;
    let (lo, hi) = (x0.min(x1), x0.max(x1));
    let mid = 0.5 * (x0 + x1);
    if !(disc >= 0.0) {
        return mid;
    }
    let d2 = disc.sqrt() * h.signum();
    let t = x1 - h * (g1 + d2 - d1) / (g1 - g0 + 2.0 * d2);
    let margin = 0.1 * (hi - lo);
    if t.is_finite() && t > lo + margin && t < hi - margin {
        t
    } else {
        mid
    }
}
