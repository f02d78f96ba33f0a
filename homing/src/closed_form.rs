//! Closed-form foot points on the untrimmed analytic surfaces, in their local frames.
//!
//! Every surface of revolution reduces to the meridian half-plane through q (coordinates
//! (ρ, z), ρ = √(x² + y²) ≥ 0, φ = atan2(y, x)): the nearest point lies in it, on the same side
//! of the axis as q. A query on the axis (ρ = 0) or at a center leaves a whole circle or sphere of
//! equally near points: the status is then [`Status::NonUnique`] and u = 0 is returned.

use crate::foot::Status;
use core::f64::consts::TAU;
use nalgebra::Vector3;
use surfaces::analytic::{Cone, Cylinder, Paraboloid, Sphere, Torus};
use surfaces::AnySurface;

/// A closed-form foot point in the local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFoot {
    /// Parameter u.
    pub u: f64,
    /// Parameter v.
    pub v: f64,
    /// ψ(u, v).
    pub point: Vector3<f64>,
    /// The natural unit normal at (u, v).
    pub normal: Vector3<f64>,
    /// Unique or not.
    pub status: Status,
}

/// The unconstrained foot point with its point and natural normal, computed without the
/// trigonometric re-evaluation of ψ(u, v) (the fast path of analytic faces).
pub fn closed_form_foot(s: &AnySurface, q: &Vector3<f64>) -> Option<LocalFoot> {
    let foot = |u: f64, v: f64, point: Vector3<f64>, normal: Vector3<f64>, status: Status| {
        Some(LocalFoot {
            u,
            v,
            point,
            normal,
            status,
        })
    };
    match s {
        AnySurface::Plane(_) => foot(
            q.x,
            q.y,
            Vector3::new(q.x, q.y, 0.0),
            Vector3::z(),
            Status::Unique,
        ),
        AnySurface::Sphere(sp) => {
            let n = q.norm();
            if n == 0.0 {
                return foot(
                    0.0,
                    0.0,
                    Vector3::x() * sp.radius(),
                    Vector3::x(),
                    Status::NonUnique,
                );
            }
            let dir = q / n;
            foot(
                angle(q.y, q.x),
                q.z.atan2(q.xy().norm()),
                dir * sp.radius(),
                dir,
                Status::Unique,
            )
        }
        AnySurface::Cylinder(c) => {
            let rho = q.xy().norm();
            if rho == 0.0 {
                return foot(
                    0.0,
                    q.z,
                    Vector3::new(c.radius(), 0.0, q.z),
                    Vector3::x(),
                    Status::NonUnique,
                );
            }
            let (cx, cy) = (q.x / rho, q.y / rho);
            foot(
                angle(q.y, q.x),
                q.z,
                Vector3::new(c.radius() * cx, c.radius() * cy, q.z),
                Vector3::new(cx, cy, 0.0),
                Status::Unique,
            )
        }
        AnySurface::Paraboloid(p) => {
            let (u, v, status) = paraboloid(p, q);
            let k = 1.0 / p.p();
            foot(
                u,
                v,
                Vector3::new(u, v, (u * u + v * v) * 0.5 * k),
                Vector3::new(u * k, v * k, -1.0).normalize(),
                status,
            )
        }
        _ => {
            let (u, v, status) = closed_form(s, q)?;
            let d = surfaces::Surface::derivatives(s, u, v);
            let n =
                surfaces::Surface::normal(s, u, v).unwrap_or_else(|| d.du.cross(&d.dv).normalize());
            foot(u, v, d.point, n, status)
        }
    }
}

/// The unconstrained foot point: (u, v, status), or `None` for surfaces without a closed form.
pub fn closed_form(s: &AnySurface, q: &Vector3<f64>) -> Option<(f64, f64, Status)> {
    match s {
        AnySurface::Plane(_) => Some((q.x, q.y, Status::Unique)),
        AnySurface::Sphere(sp) => Some(sphere(sp, q)),
        AnySurface::Cylinder(c) => Some(cylinder(c, q)),
        AnySurface::Cone(c) => Some(cone(c, q)),
        AnySurface::Torus(t) => Some(torus(t, q)),
        AnySurface::Paraboloid(p) => Some(paraboloid(p, q)),
        _ => None,
    }
}

fn angle(y: f64, x: f64) -> f64 {
    let a = y.atan2(x);
    if a < 0.0 {
        a + TAU
    } else {
        a
    }
}

fn sphere(_s: &Sphere, q: &Vector3<f64>) -> (f64, f64, Status) {
    let rho = q.xy().norm();
    if rho == 0.0 && q.z == 0.0 {
        return (0.0, 0.0, Status::NonUnique);
    }
    (angle(q.y, q.x), q.z.atan2(rho), Status::Unique)
}

fn cylinder(_c: &Cylinder, q: &Vector3<f64>) -> (f64, f64, Status) {
    if q.x == 0.0 && q.y == 0.0 {
        return (0.0, q.z, Status::NonUnique);
    }
    (angle(q.y, q.x), q.z, Status::Unique)
}

fn cone(c: &Cone, q: &Vector3<f64>) -> (f64, f64, Status) {
    let (sa, ca) = c.half_angle().sin_cos();
    let rho = q.xy().norm();
    // Projection of (ρ, z) onto the generator (sin α, cos α), clamped to the apex.
    let t = (rho * sa + q.z * ca).max(0.0);
    if rho == 0.0 {
        // On the axis: inside the cone every generator is equally near; below the apex the
        // apex itself is the unique foot.
        return (
            0.0,
            t,
            if t > 0.0 {
                Status::NonUnique
            } else {
                Status::Unique
            },
        );
    }
    (angle(q.y, q.x), t, Status::Unique)
}

/// The feet of `q` on a spindle torus's two tube circles in q's meridian plane (q's side, then
/// the other side u + π): each a local minimum of the distance, the nearer the closed form's.
/// A face on one part of the spindle may hold either (`None` when q is on the axis).
pub fn spindle_feet(t: &Torus, q: &Vector3<f64>) -> Option<[(f64, f64); 2]> {
    let rho = q.xy().norm();
    if rho == 0.0 {
        return None;
    }
    let own = (angle(q.y, q.x), angle(q.z, rho - t.major_radius()));
    let other = (angle(-q.y, -q.x), angle(q.z, -(rho + t.major_radius())));
    Some([own, other])
}

fn torus(t: &Torus, q: &Vector3<f64>) -> (f64, f64, Status) {
    let rho = q.xy().norm();
    let (dr, dz) = (rho - t.major_radius(), q.z);
    // A spindle torus: in the meridian plane of q the surface is the tube circle of q's side
    // and that of the other side (u + π), which crosses the axis; inside q's circle the other
    // one can be nearer.
    if t.is_spindle() && rho > 0.0 {
        let (near, far) = (dr.hypot(dz), (rho + t.major_radius()).hypot(dz));
        let r = t.minor_radius();
        if (far - r).abs() < (near - r).abs() {
            let u = angle(-q.y, -q.x);
            return (u, angle(dz, -(rho + t.major_radius())), Status::Unique);
        }
    }
    let unique_u = rho > 0.0;
    let unique_v = dr != 0.0 || dz != 0.0;
    let u = if unique_u { angle(q.y, q.x) } else { 0.0 };
    let v = if unique_v { angle(dz, dr) } else { 0.0 };
    (
        u,
        v,
        if unique_u && unique_v {
            Status::Unique
        } else {
            Status::NonUnique
        },
    )
}

/// Meridian problem for z = s²/(2p): stationary points solve the cubic
/// s³ + 2p(p − z) s − 2p²ρ = 0; for ρ > 0 its only positive root is the global minimum.
fn paraboloid(par: &Paraboloid, q: &Vector3<f64>) -> (f64, f64, Status) {
    let p = par.p();
    let rho = q.xy().norm();
    let a = 2.0 * p * (p - q.z);
    let b = -2.0 * p * p * rho;
    let (s, status) = if rho == 0.0 {
        if a < 0.0 {
            ((-a).sqrt(), Status::NonUnique) // a circle of feet around the axis
        } else {
            (0.0, Status::Unique) // the vertex
        }
    } else {
        // Newton from the right of the root: at s0 = max(ρ, √(2p·z⁺)) the cubic is ≥ 0
        // (f(ρ) = ρ(ρ² − 2pz), f(√(2pz)) = 2p²(√(2pz) − ρ)), and it is convex and increasing
        // beyond its largest root, so the iterates decrease monotonically onto it.
        let s0 = rho.max((2.0 * p * q.z.max(0.0)).sqrt());
        (largest_cubic_root(a, b, s0), Status::Unique)
    };
    let (c, sn) = if rho > 0.0 {
        (q.x / rho, q.y / rho)
    } else {
        (1.0, 0.0)
    };
    (s * c, s * sn, status)
}

/// The largest real root of s³ + a s + b = 0 with b < 0 (so that root is positive), by Newton's
/// method from `s0`, a point at or to the right of it; the trigonometric or Cardano formula if
/// Newton has not converged after 60 steps.
fn largest_cubic_root(a: f64, b: f64, s0: f64) -> f64 {
    let newton = |mut s: f64, steps: usize| -> (f64, bool) {
        for _ in 0..steps {
            let f = s * s * s + a * s + b;
            let df = 3.0 * s * s + a;
            if !(df > 0.0) {
                return (s, false);
            }
            let step = f / df;
            s -= step;
            if step.abs() <= 4.0 * f64::EPSILON * s.abs() {
                return (s, true);
            }
        }
        (s, false)
    };
    let (s, ok) = newton(s0, 60);
    if ok {
        return s;
    }
    let disc = (b / 2.0).powi(2) + (a / 3.0).powi(3);
    let start = if disc < 0.0 {
        // Three real roots (a < 0).
        let m = 2.0 * (-a / 3.0).sqrt();
        let arg = (3.0 * b / (a * m)).clamp(-1.0, 1.0);
        m * (arg.acos() / 3.0).cos()
    } else {
        // Avoid cancellation: the larger-magnitude cube root first.
        let w = (-b / 2.0 + disc.sqrt()).cbrt();
        if w != 0.0 {
            w - a / (3.0 * w)
        } else {
            (-b).cbrt()
        }
    };
    newton(start, 4).0
}

#[cfg(test)]
mod tests {
    use super::closed_form;
    use nalgebra::Vector3;
    use surfaces::analytic::Torus;
    use surfaces::{AnySurface, Surface};

    /// The distance from q to the torus by brute force: a 2000 × 2000 grid of (u, v), then the
    /// best cell refined by a 200 × 200 grid around it.
    fn brute(t: &AnySurface, q: &Vector3<f64>) -> f64 {
        let tau = std::f64::consts::TAU;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        let n = 2000;
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (tau * i as f64 / n as f64, tau * j as f64 / n as f64);
                let d = (t.point(u, v) - q).norm();
                if d < best.0 {
                    best = (d, u, v);
                }
            }
        }
        let h = tau / n as f64;
        let (_, u0, v0) = best;
        for i in 0..=200 {
            for j in 0..=200 {
                let (u, v) = (
                    u0 + h * (i as f64 / 100.0 - 1.0),
                    v0 + h * (j as f64 / 100.0 - 1.0),
                );
                best.0 = best.0.min((t.point(u, v) - q).norm());
            }
        }
        best.0
    }

    /// Spindle tori (minor ≥ major, as STEP files carry them): the closed-form foot is the
    /// nearest point, inside the lemon (where the far side's tube is nearer), in the apple,
    /// outside and near the cusps, against a brute-force search.
    #[test]
    fn spindle_torus_feet_are_nearest() {
        for (major, minor) in [(0.32, 2.0), (1.0, 1.5), (1.0, 1.0)] {
            let t = AnySurface::Torus(Torus::new(major, minor).unwrap());
            for q in [
                Vector3::new(0.1, 0.05, 0.3),
                Vector3::new(0.0, 0.4, -0.2),
                Vector3::new(0.9, -0.3, 0.5),
                Vector3::new(2.5, 0.2, 0.1),
                Vector3::new(0.05, 0.0, 1.9),
                Vector3::new(-1.2, 0.7, -1.1),
            ] {
                let (u, v, _) = closed_form(&t, &q).unwrap();
                let d = (t.point(u, v) - q).norm();
                let b = brute(&t, &q);
                assert!(
                    d <= b + 1e-9 && d >= b - 1e-6,
                    "R {major} r {minor} q {q:?}: closed form {d}, brute force {b}"
                );
            }
        }
    }
}
