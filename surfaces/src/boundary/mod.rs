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
//!
//! The area of a bounded face (Green's theorem over its loops, B-spline strips by
//! Gauss–Legendre) is in [`area`].

pub mod area;
mod edge;
pub(crate) mod periodic;

pub use edge::{Aabb, EdgeCurve};

use nalgebra::Vector3;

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

/// One closed loop of edges, with its polygon in the parameter plane.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryLoop {
    /// The edges in order, each from where the previous ended.
    pub edges: Vec<EdgeCurve>,
    /// The closed polygon in (u, v) (the last vertex joins the first).
    pub uv: Vec<[f64; 2]>,
    /// The outer loop (false: a hole).
    pub outer: bool,
}

impl BoundaryLoop {
    /// A loop of `edges` (each from where the previous ended) with its closed polygon `uv` in
    /// the surface's parameters; `outer` for the outer loop, false for a hole.
    pub fn new(edges: Vec<EdgeCurve>, uv: Vec<[f64; 2]>, outer: bool) -> Self {
        Self { edges, uv, outer }
    }
}

/// The loops that bound a face.
#[non_exhaustive]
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

/// The squared distance from `q` to a box (0 inside).
fn box_distance2(q: &Vector3<f64>, (lo, hi): &Aabb) -> f64 {
    crate::nurbs::box_distance2(q, lo, hi)
}

#[cfg(test)]
mod tests {
    use super::periodic::unwrap;
    use super::*;
    use crate::nurbs::NurbsCurve;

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
