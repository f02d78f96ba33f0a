//! The nearest point of a NURBS curve to a point (point inversion, The NURBS Book §6.1): the
//! one search that the STEP reader's vertex parameters, the edges of bounded faces and the
//! curves of sweeps use.

use super::curve::NurbsCurve;
use nalgebra::Vector3;

/// The squared distance from `q` to the box (lo, hi) (0 inside).
pub(crate) fn box_distance2(q: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    (0..3)
        .map(|i| {
            let d = (lo[i] - q[i]).max(q[i] - hi[i]).max(0.0);
            d * d
        })
        .sum()
}

impl NurbsCurve {
    /// The parameter t ∈ [a, b] (`range`, the whole domain when `None`; either order) of the
    /// point of the curve nearest `q`, the global minimum of ‖C(t) − q‖.
    ///
    /// Each knot span lies in the box of the p + 1 control points acting on it (the convex
    /// hull property of positive weights), so the spans are visited nearest box first and
    /// skipped once their box is no nearer than the best point so far; a span is searched by
    /// 17 samples and [`NurbsCurve::newton_foot`] from the best, kept between its neighbours.
    /// The range's ends compete too.
    pub fn nearest(&self, q: &Vector3<f64>, range: Option<(f64, f64)>) -> f64 {
        let d = self.domain();
        let (t0, t1) = range.unwrap_or((d.min, d.max));
        let (lo, hi) = (d.clamp(t0.min(t1)), d.clamp(t0.max(t1)));
        let (k, p, cps) = (self.knots(), self.degree(), self.control_points());
        let d2 = |t: f64| (self.eval(t).point - q).norm_squared();
        let mut spans: Vec<(f64, f64, f64)> = Vec::new();
        for i in p..cps.len() {
            let (a, b) = (k[i].max(lo), k[i + 1].min(hi));
            if b > a {
                let (l, h) = cps[i - p..=i].iter().fold(
                    (
                        Vector3::repeat(f64::INFINITY),
                        Vector3::repeat(f64::NEG_INFINITY),
                    ),
                    |(l, h), c| (l.inf(c), h.sup(c)),
                );
                spans.push((box_distance2(q, &l, &h), a, b));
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
            let t = self.newton_foot(q, at(j), (at(j.saturating_sub(1)), at((j + 1).min(m))));
            for t in [t, at(j)] {
                let d = d2(t);
                if d < best.1 {
                    best = (t, d);
                }
            }
        }
        best.0
    }

    /// Newton's method on (C(t) − q)·C'(t) = 0 from `t`, kept in `bracket` (a, b): the foot of
    /// `q` nearest the start. It stops where the second derivative of ½‖C − q‖² is not
    /// positive (no minimum ahead) or the step falls below 1e-15 of the parameter.
    pub fn newton_foot(&self, q: &Vector3<f64>, mut t: f64, bracket: (f64, f64)) -> f64 {
        let (a, b) = (bracket.0.min(bracket.1), bracket.0.max(bracket.1));
        t = t.clamp(a, b);
        for _ in 0..30 {
            let e = self.eval(t);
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
}
