//! The bounds of a constrained fit ([`tolerance::reliability_in`], issue 24) against a Monte
//! Carlo study of the same fit: the bracket with z, rx and ry locked, 400 noisy probings fitted
//! with the lock from the truth. The locked motions carry no error (the covariance's rows for
//! them vanish, as the fits' errors do), the free motions' covariance matches the empirical one,
//! and with all six motions free `reliability_in` is `reliability`.

use lie::random::Rng;
use lie::{Subalgebra, Twist, SE3};
use localize::{localize, HongTan, LocalizeOptions, Lock, LockFrame, Motion, Problem};
use nalgebra::{Matrix6, Vector3, Vector6};
use surfaces::Model;
use tolerance::{reliability, reliability_in};

#[test]
fn the_bounds_of_a_locked_fit_match_its_monte_carlo_covariance() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::identity();
    let sigma = 0.01;
    let lock = Lock::motions(&[Motion::Z, Motion::Rx, Motion::Ry], LockFrame::Model);
    let options = LocalizeOptions::new()
        .with_lock(lock.clone())
        .with_relative_decrease(1e-14);
    let mut rng = Rng::new(8);
    // One probe layout; the noise is redrawn per trial along the normals.
    let clean = localize::simulate::sample(&model, &truth, 80, &mut rng, 0.0, 0.0);
    let normals: Vec<Vector3<f64>> = {
        let p = Problem::new(model.clone(), &clean).unwrap();
        let (_, feet) = p.feet_at(&truth).unwrap();
        feet.iter().map(|f| f.normal).collect()
    };
    let trials = 400;
    let mut errors: Vec<Vector6<f64>> = Vec::new();
    let mut predicted = Matrix6::zeros();
    for _ in 0..trials {
        let m: Vec<_> = clean
            .iter()
            .zip(&normals)
            .map(|(c, n)| {
                let mut c = c.clone();
                c.point += n * sigma * rng.normal();
                c
            })
            .collect();
        let p = Problem::new(model.clone(), &m).unwrap();
        let r = localize(&p, &mut HongTan, &truth, &options, None).unwrap();
        let dp = r.pose.translation() - truth.translation();
        let dtheta = (*r.pose.rotation() * truth.rotation().inverse()).log();
        errors.push(Vector6::new(dp.x, dp.y, dp.z, dtheta.x, dtheta.y, dtheta.z));
        let rel = reliability_in(&p, &r.pose, p.symmetry(), &lock.free_at(&r.pose), 0.99).unwrap();
        assert_eq!(rel.determined, 3);
        assert_eq!(rel.dof, 80 - 3);
        assert!(rel.determined_only);
        // σ̂ varies per trial: compare at the true σ.
        predicted += rel.covariance.matrix * (sigma * sigma / rel.covariance.sigma.powi(2));
    }
    predicted /= trials as f64;
    let mut empirical = Matrix6::zeros();
    for e in &errors {
        empirical += e * e.transpose();
    }
    empirical /= trials as f64;
    // The locked motions: z, rx, ry (model = machine frame at the identity).
    for k in [2, 3, 4] {
        assert!(empirical[(k, k)] < 1e-24, "{empirical}");
        assert!(predicted[(k, k)].abs() < 1e-20, "{predicted}");
    }
    // The free ones: 400 trials estimate a variance to ±7 % (one standard error).
    for k in [0, 1, 5] {
        let ratio = empirical[(k, k)] / predicted[(k, k)];
        eprintln!("motion {k}: empirical / predicted variance {ratio:.3}");
        assert!(
            (0.8..1.25).contains(&ratio),
            "{k}: {ratio}: {empirical} vs {predicted}"
        );
    }
    let c01 = predicted[(0, 1)] / (predicted[(0, 0)] * predicted[(1, 1)]).sqrt();
    let e01 = empirical[(0, 1)] / (empirical[(0, 0)] * empirical[(1, 1)]).sqrt();
    assert!((c01 - e01).abs() < 0.15, "correlation {c01} vs {e01}");
}

#[test]
fn with_every_motion_free_it_is_the_unconstrained_reliability() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.3, 0.2, -0.1, Vector3::new(10.0, 5.0, -3.0));
    let mut rng = Rng::new(4);
    let m = localize::simulate::sample(&model, &truth, 60, &mut rng, 0.0, 0.01);
    let p = Problem::new(model, &m).unwrap();
    let all: Vec<Twist<f64>> = (0..6).map(Twist::basis).collect();
    let g0 = Subalgebra::trivial(p.length_scale()).unwrap();
    let a = reliability(&p, &truth, &g0, 0.99).unwrap();
    let b = reliability_in(&p, &truth, &g0, &all, 0.99).unwrap();
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs());
    assert!(close(
        a.f_test.translation_bound,
        b.f_test.translation_bound
    ));
    assert!(close(a.f_test.rotation_bound, b.f_test.rotation_bound));
    assert!(close(
        a.covariance.bounds.translation_bound,
        b.covariance.bounds.translation_bound
    ));
    assert!(close(
        a.covariance.bounds.rotation_bound,
        b.covariance.bounds.rotation_bound
    ));
    assert_eq!(a.dof, b.dof);
    // Everything locked: nothing to bound, an error rather than a number.
    assert!(reliability_in(&p, &truth, &g0, &[], 0.99).is_err());
}
