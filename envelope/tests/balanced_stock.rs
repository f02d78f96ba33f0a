//! The least-squares envelopment's default does not depend on where the points were probed: a
//! block whose finished top fixes three motions and whose four unfinished sides carry a uniform
//! 2.0 mm of stock (allowance 1.5) has one balanced pose, the one that leaves 2.0 mm on every
//! side — the pose it was made at. The balanced objective finds it from every random probe
//! layout; the printed Σ d² (eq. 4.12) is pulled toward the points that lie far from the faces'
//! centres and misses it by degrees (measured and printed here, not asserted); the minimax
//! method finds it too.

use envelope::hybrid::{hybrid_with, HybridStatus, Method};
use envelope::simulate::{measurements, uniform_stock};
use envelope::strategies::EnvelopmentObjective;
use lie::SE3;
use localize::Problem;
use nalgebra::Vector3;

#[test]
fn uniform_stock_gives_the_balanced_pose_for_every_probe_layout() {
    let (model, truth, sampling) = uniform_stock().unwrap();
    let start = truth * SE3::from_yaw_pitch_roll(0.08, 0.03, -0.02, Vector3::new(3.0, -2.0, 1.0));
    let mut worst_printed: f64 = 0.0;
    let (mut worst_rot, mut worst_trans) = (0.0f64, 0.0f64);
    for seed in 0..20 {
        let points = measurements(&model, &truth, &sampling, seed);
        let problem = Problem::new(model.clone(), &points).unwrap();
        for (method, objective) in [
            (Method::LeastSquares, EnvelopmentObjective::Balanced),
            (Method::Minimax, EnvelopmentObjective::Balanced),
        ] {
            let r = hybrid_with(&problem, method, &start, objective).unwrap();
            assert_eq!(
                r.status,
                HybridStatus::Satisfactory,
                "seed {seed} {method:?}"
            );
            let e = truth.error_to(&r.pose);
            worst_rot = worst_rot.max(e.rotation.to_degrees());
            worst_trans = worst_trans.max(e.translation);
            assert!(
                e.rotation.to_degrees() < 0.05 && e.translation < 0.01,
                "seed {seed} {method:?}: {:.4}° {:.4} mm from the balanced pose",
                e.rotation.to_degrees(),
                e.translation
            );
        }
        let printed = hybrid_with(
            &problem,
            Method::LeastSquares,
            &start,
            EnvelopmentObjective::Surface,
        )
        .unwrap();
        let e = truth.error_to(&printed.pose);
        worst_printed = worst_printed.max(e.rotation.to_degrees());
    }
    eprintln!(
        "balanced and minimax: at most {worst_rot:.2e}° and {worst_trans:.2e} mm; printed Σ d²: up to {worst_printed:.3}° from the balanced pose over 20 layouts"
    );
}
