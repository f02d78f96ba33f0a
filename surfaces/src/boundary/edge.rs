//! The edges of a face's loops: segments, circular and elliptic arcs, B-spline spans, as
//! curves in the model frame with their samples, boxes and nearest points.

use crate::nurbs::NurbsCurve;
use nalgebra::Vector3;

/// An axis-aligned box in space: (min, max).
pub type Aabb = (Vector3<f64>, Vector3<f64>);

/// One edge of a loop, traversed in the loop's direction.
#[non_exhaustive]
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
    /// A span of a B-spline curve from parameter `t0` to `t1` (t1 < t0 runs backwards). On a
    /// closed curve the span may run past an end of the curve's domain and on from the other:
    /// a parameter outside the domain is taken modulo the domain's length (an edge across the
    /// seam of a closed B-spline).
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
            Self::Nurbs { curve, t0, t1 } => curve.eval(on_curve(curve, t0 + (t1 - t0) * s)).point,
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
            Self::Nurbs { curve, t0, t1 } => {
                // A span across a closed curve's seam is searched on both sides of it.
                let d = curve.domain();
                let (lo, hi) = (t0.min(*t1), t0.max(*t1));
                let pieces = if lo < d.min && curve.is_closed() {
                    vec![(d.min, hi), (lo + d.length(), d.max)]
                } else if hi > d.max && curve.is_closed() {
                    vec![(lo, d.max), (d.min, hi - d.length())]
                } else {
                    vec![(lo, hi)]
                };
                pieces
                    .into_iter()
                    .map(|r| curve.eval(curve.nearest(q, Some(r))).point)
                    .min_by(|a, b| (a - q).norm_squared().total_cmp(&(b - q).norm_squared()))
                    .unwrap_or_else(|| self.point(0.0))
            }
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
                let mut pick = (best.0 as f64 / n as f64, best.1);
                for k in starts {
                    let s = lie::scalar::golden_section(
                        d,
                        (k as f64 - 1.0).max(0.0) / n as f64,
                        (k as f64 + 1.0).min(n as f64) / n as f64,
                        1e-16,
                    );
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

/// The parameter of a closed curve's span brought into the curve's domain (modulo its length);
/// on an open curve, or inside the domain, the parameter as it is.
fn on_curve(curve: &NurbsCurve, t: f64) -> f64 {
    let d = curve.domain();
    if (d.min..=d.max).contains(&t) || !(d.length() > 0.0) || !curve.is_closed() {
        return t;
    }
    d.min + (t - d.min).rem_euclid(d.length())
}
