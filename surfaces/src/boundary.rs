//! Faces bounded by edge loops (the trimmed faces of a B-rep): the loops as 3-D edge curves in
//! the model frame, and as closed polygons in the surface's parameter plane for the
//! point-in-face test.
//!
//! A face is its surface restricted to the region of the (u, v) plane inside its outer loop and
//! outside its holes. The parameter polygons come from the edges sampled densely (a straight
//! edge of a plane exactly, curved edges at most 2° of turning per segment), mapped to the
//! surface's parameters and unwrapped along periodic directions so that a loop is continuous;
//! the test is the even-odd rule over every loop, at u and u ± one period for periodic
//! surfaces. The nearest point of the boundary is exact for segments and circular arcs (the
//! squared distance to an arc depends only on the angle to the query's projection) and by
//! sampling and golden-section refinement for B-spline edges.

use crate::nurbs::NurbsCurve;
use nalgebra::Vector3;

/// An axis-aligned box in space: (min, max).
pub type Aabb = (Vector3<f64>, Vector3<f64>);

/// One edge of a loop, traversed in the loop's direction.
#[derive(Debug, Clone, PartialEq)]
pub enum EdgeCurve {
    /// The straight segment from the first point to the second.
    Segment(Vector3<f64>, Vector3<f64>),
    /// A circular arc: points c + r (cos t · x + sin t · y) for t from `t0` to `t1` (t1 < t0
    /// runs backwards); x and y orthonormal.
    Arc {
        /// Centre.
        centre: Vector3<f64>,
        /// Unit vector of t = 0.
        x: Vector3<f64>,
        /// Unit vector of t = π/2.
        y: Vector3<f64>,
        /// Radius.
        radius: f64,
        /// Start angle.
        t0: f64,
        /// End angle.
        t1: f64,
    },
    /// An elliptic arc: points c + a cos t · x + b sin t · y for t from `t0` to `t1`; x and y
    /// orthonormal (x along the major axis).
    Ellipse {
        /// Centre.
        centre: Vector3<f64>,
        /// Unit vector of the first semi-axis.
        x: Vector3<f64>,
        /// Unit vector of the second semi-axis.
        y: Vector3<f64>,
        /// First semi-axis.
        a: f64,
        /// Second semi-axis.
        b: f64,
        /// Start angle.
        t0: f64,
        /// End angle.
        t1: f64,
    },
    /// A span of a B-spline curve from parameter `t0` to `t1` (t1 < t0 runs backwards).
    Nurbs {
        /// The curve.
        curve: NurbsCurve,
        /// Start parameter.
        t0: f64,
        /// End parameter.
        t1: f64,
    },
}

impl EdgeCurve {
    /// The point at s ∈ [0, 1] along the edge.
    pub fn point(&self, s: f64) -> Vector3<f64> {
        match self {
            Self::Segment(a, b) => a + (b - a) * s,
            Self::Arc {
                centre,
                x,
                y,
                radius,
                t0,
                t1,
            } => {
                let t = t0 + (t1 - t0) * s;
                centre + (x * t.cos() + y * t.sin()) * *radius
            }
            Self::Ellipse {
                centre,
                x,
                y,
                a,
                b,
                t0,
                t1,
            } => {
                let t = t0 + (t1 - t0) * s;
                centre + x * (a * t.cos()) + y * (b * t.sin())
            }
            Self::Nurbs { curve, t0, t1 } => curve.eval(t0 + (t1 - t0) * s).point,
        }
    }

    /// Points along the edge from its start to its end: 2 for a segment, one per 2° of an arc,
    /// 8 per knot span of a B-spline (at least 32); `refine` times as many pieces on curved
    /// edges.
    pub fn samples(&self, refine: usize) -> Vec<Vector3<f64>> {
        self.sample_fractions(refine)
            .into_iter()
            .map(|s| self.point(s))
            .collect()
    }

    /// The fractions s ∈ [0, 1] of [`EdgeCurve::samples`], from 0 to 1.
    pub fn sample_fractions(&self, refine: usize) -> Vec<f64> {
        let n = match self {
            Self::Segment(..) => 1,
            Self::Arc { t0, t1, .. } => {
                ((t1 - t0).abs() / 2f64.to_radians()).ceil().max(4.0) as usize * refine.max(1)
            }
            Self::Ellipse { t0, t1, .. } => {
                ((t1 - t0).abs() / 2f64.to_radians()).ceil().max(4.0) as usize * refine.max(1)
            }
            Self::Nurbs { curve, .. } => (8 * curve.knots().len()).max(32) * refine.max(1),
        };
        (0..=n).map(|k| k as f64 / n as f64).collect()
    }

    /// A box that holds the edge, (min, max): exact for a segment; the whole circle's or
    /// ellipse's box for an arc; the control points' box for a B-spline span (a NURBS curve with
    /// positive weights lies in the convex hull of its control points).
    pub fn bounding_box(&self) -> Aabb {
        let around = |c: &Vector3<f64>, x: &Vector3<f64>, y: &Vector3<f64>, a: f64, b: f64| {
            let e = Vector3::from_fn(|i, _| (a * x[i]).hypot(b * y[i]));
            (c - e, c + e)
        };
        match self {
            Self::Segment(a, b) => (a.inf(b), a.sup(b)),
            Self::Arc {
                centre,
                x,
                y,
                radius,
                ..
            } => around(centre, x, y, *radius, *radius),
            Self::Ellipse {
                centre, x, y, a, b, ..
            } => around(centre, x, y, *a, *b),
            Self::Nurbs { curve, .. } => curve.control_points().iter().fold(
                (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                ),
                |(lo, hi), p| (lo.inf(p), hi.sup(p)),
            ),
        }
    }

    /// The nearest point of the edge to `q`.
    pub fn nearest(&self, q: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Segment(a, b) => {
                let d = b - a;
                let l2 = d.norm_squared();
                let s = if l2 > 0.0 {
                    ((q - a).dot(&d) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                a + d * s
            }
            Self::Arc {
                centre,
                x,
                y,
                t0,
                t1,
                ..
            } => {
                let w = q - centre;
                let (px, py) = (w.dot(x), w.dot(y));
                let (lo, hi) = if t0 <= t1 { (*t0, *t1) } else { (*t1, *t0) };
                let s = |t: f64| (t - t0) / (t1 - t0);
                if px == 0.0 && py == 0.0 {
                    // On the axis: every point of the arc is as near.
                    return self.point(0.0);
                }
                let phi = py.atan2(px);
                let tau = core::f64::consts::TAU;
                let w = lo + (phi - lo).rem_euclid(tau);
                let t = if w <= hi {
                    w
                } else if w - hi <= lo + tau - w {
                    hi
                } else {
                    lo
                };
                self.point(s(t))
            }
            Self::Nurbs { curve, t0, t1 } => nurbs_nearest(curve, *t0, *t1, q),
            Self::Ellipse { .. } => {
                // Dense samples, then golden section about the best (the distance along an
                // ellipse has no closed-form minimum).
                let n = 200;
                let d = |s: f64| (self.point(s) - q).norm_squared();
                let mut best = (0, f64::INFINITY);
                for k in 0..=n {
                    let v = d(k as f64 / n as f64);
                    if v < best.1 {
                        best = (k, v);
                    }
                }
                // About the best sample, and for a closed edge (start = end) about the other
                // end as well: a minimum just before the end ties with the start's sample.
                let closed = (self.point(0.0) - self.point(1.0)).norm_squared()
                    <= 1e-24 * (1.0 + self.point(0.0).norm_squared());
                let mut starts = vec![best.0];
                if closed && (best.0 == 0 || best.0 == n) {
                    starts.push(n - best.0);
                }
                let g = (5f64.sqrt() - 1.0) / 2.0;
                let mut pick = (best.0 as f64 / n as f64, best.1);
                for k in starts {
                    let (mut a, mut b) = (
                        (k as f64 - 1.0).max(0.0) / n as f64,
                        (k as f64 + 1.0).min(n as f64) / n as f64,
                    );
                    for _ in 0..80 {
                        let (c, e) = (b - g * (b - a), a + g * (b - a));
                        if d(c) < d(e) {
                            b = e
                        } else {
                            a = c
                        }
                    }
                    let s = 0.5 * (a + b);
                    if d(s) < pick.1 {
                        pick = (s, d(s));
                    }
                }
                let s = pick.0;
                self.point(s)
            }
        }
    }
}

/// The nearest point to `q` of a B-spline curve between parameters t0 and t1. Each knot span
/// lies in the box of the p + 1 control points that act on it (the convex hull property,
/// positive weights); the spans are visited nearest box first, skipped once their box is no
/// nearer than the best point so far, and searched by 16 samples and Newton's method about the
/// best (kept between its neighbours); the edge's ends compete too.
fn nurbs_nearest(curve: &NurbsCurve, t0: f64, t1: f64, q: &Vector3<f64>) -> Vector3<f64> {
    let (lo, hi) = (t0.min(t1), t0.max(t1));
    let (k, p, cps) = (curve.knots(), curve.degree(), curve.control_points());
    let d2 = |t: f64| (curve.eval(t).point - q).norm_squared();
    let mut spans: Vec<(f64, f64, f64)> = Vec::new();
    for i in p..cps.len() {
        let (a, b) = (k[i].max(lo), k[i + 1].min(hi));
        if b > a {
            let b0 = cps[i - p..=i].iter().fold(
                (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                ),
                |(l, h), c| (l.inf(c), h.sup(c)),
            );
            spans.push((box_distance2(q, &b0), a, b));
        }
    }
    spans.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut best = [lo, hi]
        .map(|t| (t, d2(t)))
        .into_iter()
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap_or((lo, f64::INFINITY));
    for (lower, a, b) in spans {
        if lower >= best.1 {
            break;
        }
        let m = 16;
        let at = |j: usize| a + (b - a) * j as f64 / m as f64;
        let (j, _) = (0..=m)
            .map(|j| (j, d2(at(j))))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((0, f64::INFINITY));
        let t = newton_in_bracket(curve, q, at(j), at(j.saturating_sub(1)), at((j + 1).min(m)));
        for t in [t, at(j)] {
            let d = d2(t);
            if d < best.1 {
                best = (t, d);
            }
        }
    }
    curve.eval(best.0).point
}

/// Newton's method for the foot of `q` on a curve from parameter t, kept in [a, b].
fn newton_in_bracket(curve: &NurbsCurve, q: &Vector3<f64>, mut t: f64, a: f64, b: f64) -> f64 {
    for _ in 0..30 {
        let e = curve.eval(t);
        let r = e.point - q;
        let f1 = r.dot(&e.d1);
        let f2 = e.d1.dot(&e.d1) + r.dot(&e.d2);
        if f2.is_nan() || f2 <= 0.0 {
            break;
        }
        let next = (t - f1 / f2).clamp(a, b);
        let done = (next - t).abs() <= 1e-15 * (1.0 + t.abs());
        t = next;
        if done {
            break;
        }
    }
    t
}

/// The squared distance from `q` to a box (0 inside).
fn box_distance2(q: &Vector3<f64>, (lo, hi): &Aabb) -> f64 {
    (0..3)
        .map(|i| {
            let d = (lo[i] - q[i]).max(q[i] - hi[i]).max(0.0);
            d * d
        })
        .sum()
}

/// Whether `test(shift)` holds for a shift of x by whole periods (0 when not periodic) that
/// puts x into [lo, hi]; the shifts −2p … 2p are tried.
fn within_some_shift(
    x: f64,
    lo: f64,
    hi: f64,
    period: Option<f64>,
    test: impl Fn(f64) -> bool,
) -> bool {
    let shifts: &[f64] = match period {
        Some(_) => &[0.0, -1.0, 1.0, -2.0, 2.0],
        None => &[0.0],
    };
    let p = period.unwrap_or(0.0);
    shifts.iter().any(|k| {
        let s = k * p;
        x + s >= lo && x + s <= hi && test(s)
    })
}

/// The even-odd rule for a closed polygon (a ray towards +u).
fn in_polygon(uv: &[[f64; 2]], u: f64, v: f64) -> bool {
    let mut inside = false;
    let n = uv.len();
    for i in 0..n {
        let [ua, va] = uv[i];
        let [ub, vb] = uv[(i + 1) % n];
        if (va > v) != (vb > v) {
            let at = ua + (v - va) / (vb - va) * (ub - ua);
            if u < at {
                inside = !inside;
            }
        }
    }
    inside
}

/// The first place where a loop of edges does not close: (k, gap) when edge k (from 0) ends
/// more than 1e-6 (relative to the loop's size, and at least 1e-6 mm) from where edge k + 1
/// (cyclically) starts.
pub fn first_gap(edges: &[EdgeCurve]) -> Option<(usize, f64)> {
    let size = edges
        .iter()
        .map(|e| e.point(0.0).norm())
        .fold(0.0, f64::max);
    let tol = (1e-6 * (1.0 + size)).max(1e-6);
    (0..edges.len()).find_map(|k| {
        let gap = (edges[k].point(1.0) - edges[(k + 1) % edges.len()].point(0.0)).norm();
        // (A NaN gap does not close either.)
        (gap.is_nan() || gap > tol).then_some((k, gap))
    })
}

/// The periods (u, v) of a surface's closed parameter directions: the domain's length in a
/// periodic direction (2π for cylinders, cones, spheres and tori), none in an open one.
pub fn periods(d: &crate::surface::Domain) -> (Option<f64>, Option<f64>) {
    (
        d.periodic_u.then(|| d.u.length()).filter(|p| p.is_finite()),
        d.periodic_v.then(|| d.v.length()).filter(|p| p.is_finite()),
    )
}

/// One closed loop of edges, with its polygon in the parameter plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryLoop {
    /// The edges in order, each from where the previous ended.
    pub edges: Vec<EdgeCurve>,
    /// The closed polygon in (u, v) (the last vertex joins the first).
    pub uv: Vec<[f64; 2]>,
    /// The outer loop (false: a hole).
    pub outer: bool,
}

/// The loops that bound a face.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceBoundary {
    /// The loops (one outer, any number of holes).
    pub loops: Vec<BoundaryLoop>,
    /// The period of u when the surface is closed in u (2π for cylinders, cones, spheres, tori).
    pub period_u: Option<f64>,
    /// The period of v when closed in v (2π for tori).
    pub period_v: Option<f64>,
    /// Each loop's box in (u, v): [u_min, u_max, v_min, v_max] ([`FaceBoundary::new`] fills it;
    /// empty: not used).
    pub boxes: Vec<[f64; 4]>,
    /// Each edge's box in space, (loop, edge, box), for the nearest-point search.
    edge_boxes: Vec<(usize, usize, Aabb)>,
}

impl FaceBoundary {
    /// The boundary of `loops`, with their boxes for the point-in-face test.
    pub fn new(loops: Vec<BoundaryLoop>, period_u: Option<f64>, period_v: Option<f64>) -> Self {
        let boxes = loops
            .iter()
            .map(|l| {
                l.uv.iter().fold(
                    [
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                    ],
                    |b, p| {
                        [
                            b[0].min(p[0]),
                            b[1].max(p[0]),
                            b[2].min(p[1]),
                            b[3].max(p[1]),
                        ]
                    },
                )
            })
            .collect();
        let edge_boxes = loops
            .iter()
            .enumerate()
            .flat_map(|(li, l)| {
                l.edges
                    .iter()
                    .enumerate()
                    .map(move |(ei, e)| (li, ei, e.bounding_box()))
            })
            .collect();
        Self {
            loops,
            period_u,
            period_v,
            boxes,
            edge_boxes,
        }
    }

    /// Whether (u, v) lies inside the face: the even-odd rule over the loops, each loop's
    /// polygon tested at the point shifted by whole periods into its box (a loop spans at most
    /// one period, so on a periodic surface a point is inside a loop for one shift or none; a
    /// hole across the seam is found whichever side of it the point is given on).
    pub fn contains(&self, u: f64, v: f64) -> bool {
        let mut inside = false;
        for (k, l) in self.loops.iter().enumerate() {
            let b = self.boxes.get(k).copied().unwrap_or([
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
            ]);
            if within_some_shift(u, b[0], b[1], self.period_u, |du| {
                within_some_shift(v, b[2], b[3], self.period_v, |dv| {
                    in_polygon(&l.uv, u + du, v + dv)
                })
            }) {
                inside = !inside;
            }
        }
        inside
    }

    /// The bounding box of the loops in (u, v): ((u_min, u_max), (v_min, v_max)).
    pub fn uv_box(&self) -> ([f64; 2], [f64; 2]) {
        let mut b = (
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
        );
        for p in self.loops.iter().flat_map(|l| &l.uv) {
            b.0[0] = b.0[0].min(p[0]);
            b.0[1] = b.0[1].max(p[0]);
            b.1[0] = b.1[0].min(p[1]);
            b.1[1] = b.1[1].max(p[1]);
        }
        b
    }

    /// The nearest point of the boundary to `q` (model frame): (point, loop, edge). The edges
    /// are visited nearest box first, and those whose box is no nearer than the best point so
    /// far are skipped.
    pub fn nearest(&self, q: &Vector3<f64>) -> Option<(Vector3<f64>, usize, usize)> {
        let mut order: Vec<(f64, usize, usize)> = self
            .edge_boxes
            .iter()
            .map(|(l, e, b)| (box_distance2(q, b), *l, *e))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(Vector3<f64>, usize, usize, f64)> = None;
        for (lower, li, ei) in order {
            if best.as_ref().is_some_and(|b| lower >= b.3) {
                break;
            }
            let p = self.loops[li].edges[ei].nearest(q);
            let d = (p - q).norm_squared();
            if best.as_ref().is_none_or(|b| d < b.3) {
                best = Some((p, li, ei, d));
            }
        }
        best.map(|(p, l, e, _)| (p, l, e))
    }
}

/// Unwraps a sequence of parameter values of period `p` so that consecutive values differ by
/// less than p/2 (continuing from `from` when given).
pub fn unwrap(values: &mut [f64], p: f64, from: Option<f64>) {
    let mut prev = from;
    for x in values.iter_mut() {
        if let Some(q) = prev {
            *x += ((q - *x) / p).round() * p;
        }
        prev = Some(*x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(lo: f64, hi: f64, outer: bool) -> BoundaryLoop {
        BoundaryLoop {
            edges: vec![],
            uv: vec![[lo, lo], [hi, lo], [hi, hi], [lo, hi]],
            outer,
        }
    }

    #[test]
    fn a_square_with_a_square_hole() {
        let b = FaceBoundary::new(
            vec![square(0.0, 10.0, true), square(4.0, 6.0, false)],
            None,
            None,
        );
        assert!(b.contains(1.0, 1.0));
        assert!(b.contains(9.0, 5.0));
        assert!(!b.contains(5.0, 5.0));
        assert!(!b.contains(11.0, 5.0));
        assert!(!b.contains(-1.0, 5.0));
        assert_eq!(b.uv_box(), ([0.0, 10.0], [0.0, 10.0]));
    }

    #[test]
    fn periodic_parameters_are_tried_a_period_away() {
        let tau = core::f64::consts::TAU;
        let b = FaceBoundary::new(
            vec![BoundaryLoop {
                edges: vec![],
                uv: vec![[5.0, 0.0], [7.0, 0.0], [7.0, 1.0], [5.0, 1.0]],
                outer: true,
            }],
            Some(tau),
            None,
        );
        assert!(b.contains(6.5, 0.5));
        assert!(b.contains(6.5 - tau, 0.5));
        assert!(b.contains(0.3, 0.5)); // 0.3 + 2π = 6.58
        assert!(!b.contains(2.0, 0.5));
    }

    /// A cylinder's band u ∈ [0, 2π], v ∈ [0, 1] with a hole across the seam (u ∈ [−0.2, 0.2]):
    /// a point in the hole is outside whichever side of the seam it is given on (each loop is
    /// tested at its own shift; one shift for all loops found the band without the hole).
    #[test]
    fn a_hole_across_the_seam() {
        let tau = core::f64::consts::TAU;
        let hole = BoundaryLoop {
            edges: vec![],
            uv: vec![[-0.2, 0.4], [0.2, 0.4], [0.2, 0.6], [-0.2, 0.6]],
            outer: false,
        };
        let band = BoundaryLoop {
            edges: vec![],
            uv: vec![[0.0, 0.0], [tau, 0.0], [tau, 1.0], [0.0, 1.0]],
            outer: true,
        };
        let b = FaceBoundary::new(vec![band, hole], Some(tau), None);
        assert!(!b.contains(0.1, 0.5));
        assert!(!b.contains(tau - 0.1, 0.5));
        assert!(!b.contains(-0.1, 0.5));
        assert!(b.contains(tau - 0.3, 0.5));
        assert!(b.contains(3.0, 0.5));
        assert!(b.contains(-0.1, 0.3));
        assert!(!b.contains(3.0, 1.5));
    }

    /// The nearest point of a B-spline edge (degree 5, 14 control points, a span of it from
    /// t = 0.13 to 0.91 and backwards) against brute force: 5·10⁴ samples of the span, the best
    /// refined by golden section. Ours is never farther, and the same point to 1e-9.
    #[test]
    fn nearest_points_of_b_spline_edges_against_brute_force() {
        // A small xorshift generator (this crate's tests do not pull in lie's fixtures).
        struct Rng(u64);
        impl Rng {
            fn range(&mut self, a: f64, b: f64) -> f64 {
                self.0 ^= self.0 << 13;
                self.0 ^= self.0 >> 7;
                self.0 ^= self.0 << 17;
                a + (b - a) * (self.0 >> 11) as f64 / (1u64 << 53) as f64
            }
        }
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let cps: Vec<Vector3<f64>> = (0..14)
            .map(|i| Vector3::new(5.0 * i as f64, rng.range(-8.0, 8.0), rng.range(-3.0, 3.0)))
            .collect();
        let curve = NurbsCurve::clamped_uniform(5, cps).unwrap();
        for (t0, t1) in [(0.13, 0.91), (0.91, 0.13)] {
            let e = EdgeCurve::Nurbs {
                curve: curve.clone(),
                t0,
                t1,
            };
            for _ in 0..60 {
                let q = Vector3::new(
                    rng.range(-10.0, 75.0),
                    rng.range(-15.0, 15.0),
                    rng.range(-8.0, 8.0),
                );
                let d = |s: f64| (e.point(s) - q).norm();
                let n = 50_000;
                let k = (0..=n)
                    .min_by(|a, b| d(*a as f64 / n as f64).total_cmp(&d(*b as f64 / n as f64)))
                    .unwrap();
                let (mut a, mut b) = (
                    (k.max(1) - 1) as f64 / n as f64,
                    (k + 1).min(n) as f64 / n as f64,
                );
                for _ in 0..100 {
                    let g = 0.618_033_988_749_894_9;
                    let (c, f) = (b - g * (b - a), a + g * (b - a));
                    if d(c) < d(f) {
                        b = f
                    } else {
                        a = c
                    }
                }
                let brute = d(0.5 * (a + b)).min(d(k as f64 / n as f64));
                let ours = (e.nearest(&q) - q).norm();
                assert!(
                    ours <= brute + 1e-12,
                    "{q}: ours {ours}, brute force {brute}"
                );
                assert!(
                    ours >= brute - 1e-9,
                    "{q}: ours {ours}, brute force {brute}"
                );
            }
        }
    }

    #[test]
    fn nearest_points_of_segments_and_arcs() {
        let s = EdgeCurve::Segment(Vector3::zeros(), Vector3::new(10.0, 0.0, 0.0));
        assert_eq!(s.nearest(&Vector3::new(-3.0, 4.0, 0.0)), Vector3::zeros());
        assert_eq!(
            s.nearest(&Vector3::new(3.0, 4.0, 1.0)),
            Vector3::new(3.0, 0.0, 0.0)
        );
        let a = EdgeCurve::Arc {
            centre: Vector3::zeros(),
            x: Vector3::x(),
            y: Vector3::y(),
            radius: 2.0,
            t0: 0.0,
            t1: core::f64::consts::FRAC_PI_2,
        };
        // Within the arc's angles: the radial projection.
        let p = a.nearest(&Vector3::new(1.0, 1.0, 5.0));
        assert!((p - Vector3::new(2f64.sqrt(), 2f64.sqrt(), 0.0)).norm() < 1e-12);
        // Beyond it: the nearer end (by angle), checked against 10⁵ samples of the arc.
        for q in [
            Vector3::new(-1.0, -0.1, 0.3),
            Vector3::new(-0.1, -1.0, -2.0),
            Vector3::new(-3.0, 3.0, 1.0),
        ] {
            let p = a.nearest(&q);
            let brute = (0..=100_000)
                .map(|k| (a.point(k as f64 / 1e5) - q).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                ((p - q).norm() - brute).abs() < 1e-9,
                "{q}: {} vs {brute}",
                (p - q).norm()
            );
        }
    }

    #[test]
    fn unwrapping_keeps_a_loop_continuous() {
        let tau = core::f64::consts::TAU;
        let mut v = vec![6.0, 6.2, 0.1, 0.3, 6.1];
        unwrap(&mut v, tau, None);
        assert!(
            (v[2] - (0.1 + tau)).abs() < 1e-12 && (v[4] - 6.1).abs() < 1e-12,
            "{v:?}"
        );
    }
}
