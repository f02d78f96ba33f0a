//! The parameters (u, v) of a point of a face's surface, for the loops' polygons: closed forms
//! on analytic surfaces, point inversion on B-spline surfaces and on the curves of sweeps.

use crate::any::AnySurface;
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::step::reader::{Reader, R};
use crate::surface::Surface;
use core::cell::OnceCell;
use core::f64::consts::TAU;
use nalgebra::Vector3;

/// The coarse grid of a B-spline surface's points that seeds its point inversion, made once
/// per face when first needed (every point of a loop whose continuation fails searches it).
#[derive(Debug, Default)]
pub(crate) struct SeedGrid(OnceCell<Vec<([f64; 2], Vector3<f64>)>>);

/// The parameters (u, v) of a point `q` of the surface (local frame); `prev`, those of the
/// previous point of a loop, seed the inversion of swept curves; `grid`, the face's seed
/// grid (a fresh one when the caller keeps none).
pub(crate) fn parameters(
    r: &Reader<'_>,
    f: u64,
    s: &AnySurface,
    q: &Vector3<f64>,
    prev: Option<[f64; 2]>,
    grid: &SeedGrid,
) -> R<[f64; 2]> {
    let ang = |y: f64, x: f64| y.atan2(x).rem_euclid(TAU);
    Ok(match s {
        AnySurface::Plane(_) => [q.x, q.y],
        AnySurface::Cylinder(_) => [ang(q.y, q.x), q.z],
        AnySurface::Cone(c) => [ang(q.y, q.x), q.z / c.half_angle().cos()],
        AnySurface::Sphere(_) => [ang(q.y, q.x), q.z.atan2(q.xy().norm())],
        AnySurface::Torus(t) => {
            // On a spindle torus a point near the axis may lie on the inner part (the lemon)
            // of the opposite meridian, u + π, where R + r cos v = −ρ: the tube circle it
            // lies on decides.
            let (rho, big, small) = (q.xy().norm(), t.major_radius(), t.minor_radius());
            let off = |signed: f64| ((signed - big).hypot(q.z) - small).abs();
            if t.is_spindle() && off(-rho) < off(rho) {
                [
                    (ang(q.y, q.x) + core::f64::consts::PI).rem_euclid(TAU),
                    q.z.atan2(-rho - big).rem_euclid(TAU),
                ]
            } else {
                [ang(q.y, q.x), q.z.atan2(rho - big)]
            }
        }
        AnySurface::Nurbs(n) => invert(n, q, prev, r.tolerance, grid),
        AnySurface::Extrusion(e) => [
            invert_curve(e.curve(), &Vector3::new(q.x, q.y, 0.0), prev.map(|p| p[0])),
            q.z,
        ],
        AnySurface::Revolution(rev) => [
            ang(q.y, q.x),
            invert_curve(
                rev.profile(),
                &Vector3::new(q.xy().norm(), 0.0, q.z),
                prev.map(|p| p[1]),
            ),
        ],
        _ => return Err(r.err(Some(f), "no parameters for this surface")),
    })
}

/// The parameters of the point of a B-spline surface nearest `q`: from `hint` (the previous
/// sample of a loop) when Gauss–Newton steps from there converge onto the point (within 1e-6
/// of the surface's size, or the file's tolerance `tol` mm: intersection edges lie within their
/// tolerance of the surface), else the best of a 33 × 33 grid (`grid`, made once), then
/// Gauss–Newton steps kept in the box.
fn invert(
    n: &NurbsSurface,
    q: &Vector3<f64>,
    hint: Option<[f64; 2]>,
    tol: f64,
    grid: &SeedGrid,
) -> [f64; 2] {
    if let Some([u, v]) = hint {
        let (u, v, converged) = gauss_newton(n, q, u, v);
        if converged && (n.point(u, v) - q).norm() <= (1e-6 * (1.0 + n.size())).max(tol) {
            return [u, v];
        }
    }
    let points = grid.0.get_or_init(|| {
        let d = n.domain();
        let k = 32;
        let mut g = Vec::with_capacity((k + 1) * (k + 1));
        for i in 0..=k {
            for j in 0..=k {
                let (u, v) = (
                    d.u.min + d.u.length() * i as f64 / k as f64,
                    d.v.min + d.v.length() * j as f64 / k as f64,
                );
                g.push(([u, v], n.point(u, v)));
            }
        }
        g
    });
    let mut best = (n.domain().u.min, n.domain().v.min, f64::INFINITY);
    for ([u, v], p) in points {
        let e = (p - q).norm_squared();
        if e < best.2 {
            best = (*u, *v, e);
        }
    }
    let (u, v, _) = gauss_newton(n, q, best.0, best.1);
    [u, v]
}

/// Gauss–Newton steps for the foot of `q` on a B-spline surface from (u, v), kept in the box:
/// (u, v, whether the steps converged).
fn gauss_newton(n: &NurbsSurface, q: &Vector3<f64>, mut u: f64, mut v: f64) -> (f64, f64, bool) {
    let d = n.domain();
    for _ in 0..30 {
        let der = n.derivatives(u, v);
        let r = der.point - q;
        let a = nalgebra::Matrix2::new(
            der.du.dot(&der.du),
            der.du.dot(&der.dv),
            der.du.dot(&der.dv),
            der.dv.dot(&der.dv),
        );
        let b = nalgebra::Vector2::new(-r.dot(&der.du), -r.dot(&der.dv));
        let Some(step) = a.lu().solve(&b) else {
            return (u, v, false);
        };
        let (nu, nv) = (d.u.clamp(u + step.x), d.v.clamp(v + step.y));
        let moved = (nu - u).hypot(nv - v);
        (u, v) = (nu, nv);
        if moved < 1e-14 * (1.0 + d.u.length() + d.v.length()) {
            return (u, v, true);
        }
    }
    (u, v, false)
}

/// The parameter of the point of a curve nearest `q`: continued from `hint` (the previous
/// sample of a loop) when Newton's method from there lands on the point, else the global
/// search of [`NurbsCurve::nearest`].
fn invert_curve(c: &NurbsCurve, q: &Vector3<f64>, hint: Option<f64>) -> f64 {
    let d = c.domain();
    if let Some(h) = hint {
        let t = c.newton_foot(q, h, (d.min, d.max));
        if (c.eval(t).point - q).norm() <= 1e-9 * (1.0 + q.norm()) {
            return t;
        }
    }
    c.nearest(q, None)
}
