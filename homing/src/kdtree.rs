//! A static 3-D k-d tree over sample points, for seeding foot-point searches (thesis Fig. 2.5:
//! reference points on a sampled grid, so that the global nearest point is found and not only
//! a perpendicular one).

use nalgebra::Vector3;

/// A balanced k-d tree stored as a permuted array (median splits, cycling axes).
#[derive(Debug, Clone)]
pub struct KdTree {
    points: Vec<Vector3<f64>>,
    /// Original index of each stored point.
    ids: Vec<usize>,
}

impl KdTree {
    /// Builds the tree.
    pub fn new(points: &[Vector3<f64>]) -> Self {
        let mut items: Vec<(Vector3<f64>, usize)> = points.iter().copied().zip(0..).collect();
        build(&mut items, 0);
        Self {
            points: items.iter().map(|x| x.0).collect(),
            ids: items.iter().map(|x| x.1).collect(),
        }
    }

    /// The k nearest points to q as (squared distance, original index), nearest first.
    pub fn nearest(&self, q: &Vector3<f64>, k: usize, out: &mut Vec<(f64, usize)>) {
        out.clear();
        if k == 0 || self.points.is_empty() {
            return;
        }
        self.search(q, 0, self.points.len(), 0, &mut |d2, id| {
            if out.len() < k || d2 < out[out.len() - 1].0 {
                let pos = out.partition_point(|x| x.0 <= d2);
                out.insert(pos, (d2, id));
                out.truncate(k);
            }
            if out.len() < k {
                f64::INFINITY
            } else {
                out[out.len() - 1].0
            }
        });
    }

    /// The nearest point to q as (squared distance, original index), without allocating.
    pub fn nearest_one(&self, q: &Vector3<f64>) -> Option<(f64, usize)> {
        let mut best = (f64::INFINITY, usize::MAX);
        self.search(q, 0, self.points.len(), 0, &mut |d2, id| {
            if d2 < best.0 {
                best = (d2, id);
            }
            best.0
        });
        (best.1 != usize::MAX).then_some(best)
    }

    /// Visits the nodes of [lo, hi) nearest first; `visit(d², id)` records a candidate and
    /// returns the squared distance beyond which the search may prune.
    fn search(
        &self,
        q: &Vector3<f64>,
        lo: usize,
        hi: usize,
        axis: usize,
        visit: &mut dyn FnMut(f64, usize) -> f64,
    ) -> f64 {
        if lo >= hi {
            return f64::INFINITY;
        }
        let mid = lo + (hi - lo) / 2;
        let p = &self.points[mid];
        let mut bound = visit((p - q).norm_squared(), self.ids[mid]);
        let diff = q[axis] - p[axis];
        let next = (axis + 1) % 3;
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        let b = self.search(q, first.0, first.1, next, visit);
        if b < f64::INFINITY {
            bound = bound.min(b);
        }
        if diff * diff < bound {
            let b = self.search(q, second.0, second.1, next, visit);
            bound = bound.min(b);
        }
        bound
    }
}

fn build(items: &mut [(Vector3<f64>, usize)], axis: usize) {
    if items.len() <= 1 {
        return;
    }
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
    let (left, right) = items.split_at_mut(mid);
    build(left, (axis + 1) % 3);
    build(&mut right[1..], (axis + 1) % 3);
}

#[cfg(test)]
mod tests {
    //! The k-d tree against a brute-force search.
    use super::KdTree;
    use lie::test_utils::Rng;
    use nalgebra::Vector3;

    #[test]
    fn nearest_points_match_brute_force() {
        let mut rng = Rng::new(91);
        for n in [1usize, 2, 7, 100, 1000] {
            let pts: Vec<Vector3<f64>> = (0..n)
                .map(|_| Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 10.0)
                .collect();
            let tree = KdTree::new(&pts);
            let mut out = Vec::new();
            for _ in 0..200 {
                let q = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 12.0;
                let mut brute: Vec<(f64, usize)> = pts
                    .iter()
                    .enumerate()
                    .map(|(i, p)| ((p - q).norm_squared(), i))
                    .collect();
                brute.sort_by(|a, b| a.0.total_cmp(&b.0));
                for k in [1usize, 4, 9] {
                    tree.nearest(&q, k, &mut out);
                    assert_eq!(out.len(), k.min(n));
                    for (a, b) in out.iter().zip(&brute) {
                        assert_eq!(a.0, b.0, "n = {n}, k = {k}");
                    }
                }
                let one = tree.nearest_one(&q).unwrap();
                assert_eq!(one.0, brute[0].0);
                assert_eq!(pts[one.1], pts[brute[0].1]);
            }
        }
        assert!(KdTree::new(&[]).nearest_one(&Vector3::zeros()).is_none());
    }
}
