//! The area of a bounded face: Green's theorem over its loops' polygons in the parameter
//! plane.
//!
//! On a surface whose area element g = ‖ψ_u × ψ_v‖ depends on v only (plane, cylinder, cone,
//! sphere, torus), ∬ g du dv = −∮ G(v) du with G' = g, in closed form; on an extrusion g
//! depends on u only and on a surface of revolution on v only, integrated the same way with
//! the curve's speed; on a B-spline surface g depends on both, and ∬ g du dv = ∮ M(u, v) dv
//! with M the strip integral from the box's u_min to u, by Gauss–Legendre on the knot spans.
//! The polygon sides take the trapezoidal rule: callers refine the polygons and extrapolate
//! (the error is c h² on curved edges); the long straight sides that refining leaves as they
//! are take Gauss–Legendre.

use crate::any::AnySurface;
use crate::nurbs::NurbsSurface;
use crate::surface::{Interval, Surface};

/// The signed area of the surface inside a closed (u, v) polygon, positive when the polygon
/// runs counterclockwise: ∬ g(v) du dv = −∮ G(v) du (Green's theorem) with g = ‖ψ_u × ψ_v‖ (1
/// for a plane, R for a cylinder, v sin α for a cone, R² cos v for a sphere, r (R + r cos v) for
/// a torus) and G' = g; the trapezoidal rule on each polygon side.
pub fn signed_area(s: &AnySurface, uv: &[[f64; 2]]) -> f64 {
    signed_area_with(s, uv, None)
}

/// The B-spline strip integrals already computed, by (start, u, v) bits: polygons refined
/// twice share half their vertices.
pub type Strips = core::cell::RefCell<std::collections::HashMap<(u64, u64, u64), f64>>;

/// [`signed_area`], reusing (and adding to) the strip integrals of `strips` on a B-spline
/// surface.
///
/// Each side takes the trapezoidal rule, except a side longer than 1/16 of the polygon's box
/// (a straight piece of the boundary in (u, v): a line edge, the jump across a degenerate edge
/// of a B-spline patch, which the file gives no curve for): 4-point Gauss–Legendre on pieces of
/// at most that length, where the refinement of the curved edges, which Richardson's
/// extrapolation assumes, does not shorten it.
pub fn signed_area_with(s: &AnySurface, uv: &[[f64; 2]], strips: Option<&Strips>) -> f64 {
    let n = uv.len();
    if n < 2 {
        return 0.0;
    }
    // The integrand f and the differential's coordinate k: ∬ g du dv = σ ∮ f(u, v) d(uv_k).
    let start = match s {
        // (Any start u_a gives the same area: the strips' difference h(v) integrates to zero
        // round a closed loop. The loop's own smallest u, clamped into the box, spares the
        // spans of the surface to its left.)
        AnySurface::Nurbs(b) => b
            .domain()
            .u
            .clamp(uv.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min)),
        _ => 0.0,
    };
    let (k, sigma) = match s {
        AnySurface::Nurbs(_) | AnySurface::Revolution(_) => (1, 1.0),
        _ => (0, -1.0),
    };
    let f = |u: f64, v: f64| -> f64 {
        match s {
            AnySurface::Cylinder(c) => c.radius() * v,
            AnySurface::Cone(c) => 0.5 * v * v * c.half_angle().sin(),
            AnySurface::Sphere(sp) => sp.radius() * sp.radius() * v.sin(),
            AnySurface::Torus(t) => {
                t.minor_radius() * (t.major_radius() * v + t.minor_radius() * v.sin())
            }
            // g = ‖c'(u)‖ depends on u: ∬ g du dv = −∮ v g(u) du (u unwrapped round a
            // closed curve: evaluated in its domain).
            AnySurface::Extrusion(e) => v * e.curve().eval(wrap(u, e.curve().domain())).d1.norm(),
            // g = x(v) ‖c'(v)‖ depends on v: ∬ g du dv = ∮ u g(v) dv.
            AnySurface::Revolution(rev) => {
                let c = rev.profile().eval(wrap(v, rev.profile().domain()));
                u * c.point.x * c.d1.norm()
            }
            // g = ‖ψ_u × ψ_v‖ depends on both: ∬ g du dv = ∮ M(u, v) dv with M(u, v) the
            // strip integral ∫ g(s, v) ds from u_a to u (Gauss–Legendre on the knot spans).
            AnySurface::Nurbs(b) => nurbs_strip(b, start, u, v),
            _ => v,
        }
    };
    // The vertices' values (a B-spline strip once per vertex of both refinements).
    let mut known = strips.map(|c| c.borrow_mut());
    let values: Vec<f64> = uv
        .iter()
        .map(|&[u, v]| match (s, known.as_deref_mut()) {
            (AnySurface::Nurbs(_), Some(c)) => *c
                .entry((start.to_bits(), u.to_bits(), v.to_bits()))
                .or_insert_with(|| f(u, v)),
            _ => f(u, v),
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in uv {
        for c in 0..2 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let long = (hi[0] - lo[0]).max(hi[1] - lo[1]) / 16.0;
    let mut sum = 0.0;
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = (uv[i], uv[j]);
        let d = b[k] - a[k];
        if d == 0.0 {
            continue;
        }
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        if length > long && long > 0.0 {
            let pieces = ((length / long).ceil() as usize).min(1024);
            for piece in 0..pieces {
                let (t0, t1) = (
                    piece as f64 / pieces as f64,
                    (piece + 1) as f64 / pieces as f64,
                );
                for (x, w) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                    let t = t0 + (t1 - t0) * 0.5 * (1.0 + x);
                    let (u, v) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
                    sum += w * 0.5 * (t1 - t0) * f(u, v) * d;
                }
            }
        } else {
            sum += 0.5 * (values[i] + values[j]) * d;
        }
    }
    sigma * sum
}

/// A parameter unwrapped round a closed curve, brought back into the curve's domain `d`.
fn wrap(t: f64, d: Interval) -> f64 {
    if d.contains(t, 0.0) || !(d.length() > 0.0) {
        t
    } else {
        d.min + (t - d.min).rem_euclid(d.length())
    }
}

/// ∫ ‖ψ_u × ψ_v‖(s, v) ds from `start` (in the domain) to u: 4-point Gauss–Legendre on each
/// knot span, each span split in 2. Along a closed direction u and v may be unwrapped beyond
/// the domain (a loop round a closed surface): v is brought back into it, and u beyond it adds
/// whole turns (the strip round the surface) to the strip of its remainder.
fn nurbs_strip(n: &NurbsSurface, start: f64, u: f64, v: f64) -> f64 {
    let d = n.domain();
    let v = if d.periodic_v { wrap(v, d.v) } else { v };
    if d.periodic_u && d.u.length() > 0.0 && !d.u.contains(u, 0.0) {
        let p = d.u.length();
        let turns = ((u - d.u.min) / p).floor();
        let rest = (u - d.u.min - turns * p).clamp(0.0, p);
        if turns.is_finite() {
            return turns * strip(n, d.u.min, d.u.max, v) + strip(n, start, d.u.min + rest, v);
        }
    }
    strip(n, start, d.u.clamp(u), v)
}

/// ∫ ‖ψ_u × ψ_v‖(s, v) ds from a to b (both in the domain; negative when b < a).
fn strip(n: &NurbsSurface, a: f64, b: f64, v: f64) -> f64 {
    if b < a {
        return -strip(n, b, a, v);
    }
    let mut total = 0.0;
    let mut from = a;
    let knots = n.knots_u();
    // The knots strictly between a and b, in order (the knot vector is sorted).
    let first = knots.partition_point(|k| *k <= a);
    for &k in knots[first..].iter().take_while(|k| **k < b).chain([&b]) {
        if k <= from {
            continue;
        }
        for half in 0..2 {
            let (lo, hi) = (
                from + (k - from) * half as f64 / 2.0,
                from + (k - from) * (half + 1) as f64 / 2.0,
            );
            for (x, wt) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                let s = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x;
                let der = n.derivatives(s, v);
                total += wt * 0.5 * (hi - lo) * der.du.cross(&der.dv).norm();
            }
        }
        from = k;
    }
    total
}

/// The 4-point Gauss–Legendre nodes on [-1, 1] and their weights.
const GAUSS4: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
/// The weights of [`GAUSS4`].
const GAUSS4_WEIGHTS: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

/// The area of a whole B-spline patch: Gauss–Legendre, 4 × 4 points in each of 64 × 64 cells.
pub fn patch_area(n: &NurbsSurface) -> f64 {
    let d = n.domain();
    let k = 64;
    let (hu, hv) = (d.u.length() / k as f64, d.v.length() / k as f64);
    let mut a = 0.0;
    for i in 0..k {
        for j in 0..k {
            for (xa, wa) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                for (xb, wb) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                    let u = d.u.min + hu * (i as f64 + 0.5 + 0.5 * xa);
                    let v = d.v.min + hv * (j as f64 + 0.5 + 0.5 * xb);
                    let der = n.derivatives(u, v);
                    a += wa * wb * 0.25 * hu * hv * der.du.cross(&der.dv).norm();
                }
            }
        }
    }
    a
}
