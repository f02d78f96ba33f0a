//! The nearest face by the bounding-volume hierarchy against brute force (every face's foot
//! point) on random points around every catalog model, with and without a hint of the face to
//! try first, and the pruning it achieves.

use homing::ModelHoming;
use lie::random::Rng;
use nalgebra::Vector3;
use surfaces::{catalog, Model};

#[test]
fn the_hierarchy_finds_the_nearest_face_of_every_catalog_model() {
    let mut rng = Rng::new(17);
    for name in catalog::NAMES {
        let model = Model::catalog(name).unwrap();
        let h = ModelHoming::new(&model);
        // Points in the faces' finite boxes, widened by 20%.
        let boxes = h.tree().boxes();
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for b in boxes.iter().filter(|b| b.lo.iter().all(|x| x.is_finite())) {
            lo = lo.inf(&b.lo);
            hi = hi.sup(&b.hi);
        }
        if !(lo.x <= hi.x) {
            (lo, hi) = (Vector3::repeat(-50.0), Vector3::repeat(50.0));
        }
        let pad = (hi - lo) * 0.2;
        let (lo, hi) = (lo - pad, hi + pad);
        let mut evaluated = 0usize;
        let n = 300;
        for _ in 0..n {
            let q = Vector3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            );
            let (face, foot, k) = h.tree().nearest(h.faces(), &q).unwrap().unwrap();
            evaluated += k;
            let brute = h
                .faces()
                .iter()
                .map(|f| f.foot_point(&q, None).unwrap().signed_distance.abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                (foot.signed_distance.abs() - brute).abs() <= 1e-9 * (1.0 + brute),
                "{name}: face {face} at {} vs brute force {brute} for {q}",
                foot.signed_distance.abs()
            );
            // A hint (any face, right or wrong) changes the cost, never the answer.
            let hint = (rng.uniform() * h.len() as f64) as usize % h.len();
            let (_, hinted, _) = h
                .tree()
                .nearest_hinted(h.faces(), &q, Some(hint))
                .unwrap()
                .unwrap();
            assert!(
                (hinted.signed_distance.abs() - brute).abs() <= 1e-9 * (1.0 + brute),
                "{name}: hint {hint}: {} vs brute force {brute} for {q}",
                hinted.signed_distance.abs()
            );
        }
        eprintln!(
            "{name:>24}: {} faces, {:.1} foot points per query",
            h.len(),
            evaluated as f64 / n as f64
        );
        if h.len() >= 10 {
            assert!(evaluated < n * h.len() * 3 / 4, "{name}: the boxes prune");
        }
    }
}
