//! Bookkeeping of loops in the parameter plane: periods of closed directions, unwrapping,
//! closure of a loop of edges.

use super::edge::EdgeCurve;

/// Every place where a loop of edges does not close: (k, gap) when edge k (from 0) ends more
/// than 1e-6 (relative to the loop's size, and at least 1e-6 mm) from where edge k + 1
/// (cyclically) starts.
pub fn gaps(edges: &[EdgeCurve]) -> impl Iterator<Item = (usize, f64)> + '_ {
    let size = edges
        .iter()
        .map(|e| e.point(0.0).norm())
        .fold(0.0, f64::max);
    let tol = (1e-6 * (1.0 + size)).max(1e-6);
    (0..edges.len()).filter_map(move |k| {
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

/// Unwraps a sequence of parameter values of period `p` so that consecutive values differ by
/// less than p/2 (continuing from `from` when given).
#[cfg_attr(not(feature = "step"), allow(dead_code))]
pub fn unwrap(values: &mut [f64], p: f64, from: Option<f64>) {
    let mut prev = from;
    for x in values.iter_mut() {
        if let Some(q) = prev {
            *x += ((q - *x) / p).round() * p;
        }
        prev = Some(*x);
    }
}
