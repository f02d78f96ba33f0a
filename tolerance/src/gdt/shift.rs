//! Datum shift: a datum feature of size referenced at its maximum or least material boundary
//! may move within its simulator (at MMB a pin of MMB size in a hole, a ring about a pin; at
//! LMB a boundary of LMB size in the material: around a hole, inside a pin, ASME Y14.5-2009
//! 4.11.10). The controlled feature is evaluated at the most favourable admissible shift: a
//! translation τ across the datum axis such that the datum feature's points stay clear of the
//! simulator (a hole at MMB and a pin at LMB: every point at least the boundary's radius from
//! the shifted axis; a pin at MMB and a hole at LMB: at most). The
//! objective (the position zone's diameter) is convex in τ, the admissible set is not in general
//! (a feature probed at discrete points admits more shift between them): it is searched along
//! 144 rays to their admissible reach and refined by a compass search with the exact
//! admissibility test. Only translations are shifted; a rotation the simulator would also admit
//! (a secondary datum feature of size with a tertiary) is not explored. The shift is never added to the tolerance.

use super::control::{position_value, to_line};
use nalgebra::{Vector2, Vector3};

/// The datum feature: its nominal axis, its points (model frame), the simulator radius, and
/// whether the points must stay outside the simulator (a hole at MMB, a pin at LMB) rather
/// than inside it.
pub(super) struct Simulator<'a> {
    pub point: Vector3<f64>,
    pub axis: Vector3<f64>,
    pub points: &'a [Vector3<f64>],
    pub radius: f64,
    pub outside: bool,
}

impl Simulator<'_> {
    /// Whether the datum feature moved by −τ clears the simulator.
    fn admits(&self, tau: &Vector3<f64>) -> bool {
        self.points.iter().all(|q| {
            let r = to_line(&(q - tau), &self.point, &self.axis);
            if self.outside {
                r >= self.radius - 1e-12 * self.radius.max(1.0)
            } else {
                r <= self.radius + 1e-12 * self.radius.max(1.0)
            }
        })
    }
}

/// The most favourable admissible shift for a position control whose derived axis is `ends`
/// about the true position (p, a): (τ, the value there).
///
/// The admissible set is bounded by circles: in the plane across the datum axis, τ is
/// admissible when it lies outside (hole) or inside (pin) the circle of the simulator's radius
/// about each datum point's projection. The optimum of the convex objective over it is the
/// objective's own minimizer when admissible, otherwise on one of those circles (a 1-D search
/// per circle) or at the intersection of two; every candidate is tested exactly, and only those
/// reached from τ = 0 without leaving the admissible set count (the pin stays in the hole).
pub(super) fn best_shift(
    sim: &Simulator<'_>,
    ends: &[Vector3<f64>; 2],
    p: &Vector3<f64>,
    a: &Vector3<f64>,
) -> (Vector3<f64>, f64) {
    let (t1, t2) = lie::subalgebra::tangents(&sim.axis);
    let lift = |x: &Vector2<f64>| t1 * x.x + t2 * x.y;
    let value = |x: &Vector2<f64>| {
        let tau = lift(x);
        position_value(&[ends[0] - tau, ends[1] - tau], p, a)
    };
    let reachable =
        |x: &Vector2<f64>| (0..=64).all(|k| sim.admits(&lift(&(x * (k as f64 / 64.0)))));
    let mut best = (Vector2::zeros(), f64::INFINITY);
    let offer = |x: Vector2<f64>, best: &mut (Vector2<f64>, f64)| {
        let v = value(&x);
        if v < best.1 && reachable(&x) {
            *best = (x, v);
        }
    };
    offer(Vector2::zeros(), &mut best);
    // The objective's minimizer: the midpoint of the ends' offsets across the true axis.
    let across = |e: &Vector3<f64>| {
        let w = e - p;
        let w = w - a * w.dot(a);
        Vector2::new(w.dot(&t1), w.dot(&t2))
    };
    offer(0.5 * (across(&ends[0]) + across(&ends[1])), &mut best);
    // The circles: centres o_i (the datum points' projections, relative to the datum axis).
    let centres: Vec<Vector2<f64>> = sim
        .points
        .iter()
        .map(|q| {
            let w = q - sim.point;
            Vector2::new(w.dot(&t1), w.dot(&t2))
        })
        .collect();
    let r = sim.radius;
    for o in &centres {
        // The objective on the circle o + r(cos θ, sin θ): a scan, then golden section.
        let on = |t: f64| o + Vector2::new(t.cos(), t.sin()) * r;
        let n = 720;
        let (mut bt, mut bv) = (0.0, f64::INFINITY);
        for k in 0..n {
            let t = k as f64 * std::f64::consts::TAU / n as f64;
            let v = value(&on(t));
            if v < bv && sim.admits(&lift(&on(t))) {
                (bt, bv) = (t, v);
            }
        }
        if !bv.is_finite() {
            continue;
        }
        let h = std::f64::consts::TAU / n as f64;
        let t = lie::scalar::golden_section(|t| value(&on(t)), bt - h, bt + h, 1e-15);
        offer(on(t), &mut best);
    }
    // Intersections of two circles.
    for i in 0..centres.len() {
        for j in i + 1..centres.len() {
            let (c1, c2) = (centres[i], centres[j]);
            let d = (c2 - c1).norm();
            if !(d > 0.0 && d < 2.0 * r) {
                continue;
            }
            let mid = (c1 + c2) * 0.5;
            let hh = (r * r - 0.25 * d * d).max(0.0).sqrt();
            let perp = Vector2::new(-(c2 - c1).y, (c2 - c1).x) / d;
            for x in [mid + perp * hh, mid - perp * hh] {
                // Intersections are on both circles: admit them with a rounding allowance.
                offer(x, &mut best);
            }
        }
    }
    (lift(&best.0), best.1)
}
