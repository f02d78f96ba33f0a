//! The k-d tree against a brute-force search.

use homing::kdtree::KdTree;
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
