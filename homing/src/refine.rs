//! Newton's method for the foot-point equations (thesis eq. 2.20: (ψ − q)·ψ_u = (ψ − q)·ψ_v = 0)
//! on a parameter box, with an active set for the bounds (a variable at a bound whose gradient
//! points out of the box is held there, which turns the problem into the 1-D projection onto the
//! edge curve, or the corner), Gauss-Newton steps where the Hessian is not positive definite,
//! backtracking on the squared distance, and wrap-around in periodic directions.

use nalgebra::Vector3;
use surfaces::{Interval, Surface};

/// The parameter box of a search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamBox {
    /// Range of u.
    pub u: Interval,
    /// Range of v.
    pub v: Interval,
    /// u wraps around.
    pub periodic_u: bool,
    /// v wraps around.
    pub periodic_v: bool,
}

impl ParamBox {
    /// Maps (u, v) into the box: clamped, or wrapped in a periodic direction.
    pub fn project(&self, u: f64, v: f64) -> (f64, f64) {
        (
            fit(u, &self.u, self.periodic_u),
            fit(v, &self.v, self.periodic_v),
        )
    }
}

fn fit(t: f64, i: &Interval, periodic: bool) -> f64 {
    if periodic && i.is_bounded() {
        let p = i.length();
        let w = i.min + (t - i.min).rem_euclid(p);
        if w >= i.max {
            i.min
        } else {
            w
        }
    } else {
        i.clamp(t)
    }
}

/// The outcome of one refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refined {
    /// Parameters.
    pub u: f64,
    /// Parameters.
    pub v: f64,
    /// The point ψ(u, v).
    pub point: Vector3<f64>,
    /// ψ_u × ψ_v at (u, v) (not normalized).
    pub cross: Vector3<f64>,
    /// ‖ψ(u, v) − q‖².
    pub dist2: f64,
    /// u is held at a bound.
    pub at_u: Option<bool>,
    /// v is held at a bound (false: min, true: max).
    pub at_v: Option<bool>,
    /// The Hessian of ½‖ψ − q‖² at the end is singular in a free direction.
    pub degenerate: bool,
    /// Iterations.
    pub iterations: u32,
}

/// Refines (u0, v0) to a local minimum of ‖ψ(u, v) − q‖ on the box. `scale` is a length of the
/// problem (part size), used for the convergence test: the tangential residuals
/// |(ψ − q)·ψ_u| / ‖ψ_u‖ (a length) must fall below 4ε·(scale + ‖q‖), or the step stall.
pub fn refine<S: Surface + ?Sized>(
    s: &S,
    q: &Vector3<f64>,
    u0: f64,
    v0: f64,
    b: &ParamBox,
    scale: f64,
) -> Refined {
    let (mut u, mut v) = b.project(u0, v0);
    let mut d = s.derivatives(u, v);
    let mut r = d.point - q;
    let mut f = r.norm_squared();
    // Rounding level: a looser 1e-12·scale saves a Newton iteration but leaves enough noise in
    // the objective to stop the linearly converging least-squares updates early (measured).
    let tol = 4.0 * f64::EPSILON * (scale + q.norm());
    let mut iterations = 0;
    let mut at_u = None;
    let mut at_v = None;
    let mut degenerate = false;
    let lu = if b.u.is_bounded() {
        b.u.length()
    } else {
        f64::INFINITY
    };
    let lv = if b.v.is_bounded() {
        b.v.length()
    } else {
        f64::INFINITY
    };
    for it in 0..64 {
        iterations = it;
        let (gu, gv) = (r.dot(&d.du), r.dot(&d.dv));
        let held = |t: f64, g: f64, i: &Interval, periodic: bool| -> Option<bool> {
            if periodic {
                None
            } else if t <= i.min && g > 0.0 {
                Some(false)
            } else if t >= i.max && g < 0.0 {
                Some(true)
            } else {
                None
            }
        };
        at_u = held(u, gu, &b.u, b.periodic_u);
        at_v = held(v, gv, &b.v, b.periodic_v);
        let (nu, nv) = (d.du.norm(), d.dv.norm());
        let res_u = if at_u.is_some() || nu == 0.0 {
            0.0
        } else {
            gu.abs() / nu
        };
        let res_v = if at_v.is_some() || nv == 0.0 {
            0.0
        } else {
            gv.abs() / nv
        };
        let huu = d.du.norm_squared() + r.dot(&d.duu);
        let huv = d.du.dot(&d.dv) + r.dot(&d.duv);
        let hvv = d.dv.norm_squared() + r.dot(&d.dvv);
        let det = huu * hvv - huv * huv;
        degenerate = match (at_u.is_none(), at_v.is_none()) {
            (true, true) => det <= 1e-12 * (huu * hvv).abs().max(f64::MIN_POSITIVE),
            (true, false) => huu <= 1e-12 * d.du.norm_squared(),
            (false, true) => hvv <= 1e-12 * d.dv.norm_squared(),
            (false, false) => false,
        };
        if res_u <= tol && res_v <= tol {
            break;
        }
        // Newton step on the free variables; Gauss-Newton where the Hessian is not positive.
        let (mut du, mut dv) = match (at_u.is_none(), at_v.is_none()) {
            (true, true) => {
                let (a, bb, c) = if huu > 0.0 && det > 0.0 {
                    (huu, huv, hvv)
                } else {
                    (d.du.norm_squared(), d.du.dot(&d.dv), d.dv.norm_squared())
                };
                let dt = a * c - bb * bb;
                if dt > 0.0 {
                    ((-c * gu + bb * gv) / dt, (bb * gu - a * gv) / dt)
                } else {
                    (
                        -gu / a.max(f64::MIN_POSITIVE),
                        -gv / c.max(f64::MIN_POSITIVE),
                    )
                }
            }
            (true, false) => (
                -gu / if huu > 0.0 {
                    huu
                } else {
                    d.du.norm_squared().max(f64::MIN_POSITIVE)
                },
                0.0,
            ),
            (false, true) => (
                0.0,
                -gv / if hvv > 0.0 {
                    hvv
                } else {
                    d.dv.norm_squared().max(f64::MIN_POSITIVE)
                },
            ),
            (false, false) => break,
        };
        // A step never crosses more than half the box.
        if du.abs() > 0.5 * lu {
            du *= 0.5 * lu / du.abs();
        }
        if dv.abs() > 0.5 * lv {
            dv *= 0.5 * lv / dv.abs();
        }
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let (un, vn) = b.project(u + t * du, v + t * dv);
            let dn = s.derivatives(un, vn);
            let rn = dn.point - q;
            let fnew = rn.norm_squared();
            // Near the minimum the decrease of f falls below its rounding (a residual of 1e-8
            // changes f by 1e-16 relative): then accept a step that reduces the residual.
            let res_new = || {
                let (a, c) = (dn.du.norm(), dn.dv.norm());
                let ru = if at_u.is_some() || a == 0.0 {
                    0.0
                } else {
                    rn.dot(&dn.du).abs() / a
                };
                let rv = if at_v.is_some() || c == 0.0 {
                    0.0
                } else {
                    rn.dot(&dn.dv).abs() / c
                };
                ru.max(rv)
            };
            if fnew <= f
                || (fnew <= f * (1.0 + 16.0 * f64::EPSILON) && res_new() < res_u.max(res_v))
            {
                let moved = (dn.point - d.point).norm();
                u = un;
                v = vn;
                d = dn;
                r = rn;
                f = fnew;
                accepted = moved > f64::EPSILON * (scale + q.norm());
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    Refined {
        u,
        v,
        point: d.point,
        cross: d.du.cross(&d.dv),
        dist2: f,
        at_u,
        at_v,
        degenerate,
        iterations,
    }
}
