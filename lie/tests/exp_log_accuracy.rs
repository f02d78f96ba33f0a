//! Acceptance: for 10⁵ rotations, including angles in [π − 1e-6, π] and [0, 1e-8],
//! ‖exp(log R) − R‖_F ≤ 1e-14 in f64. The rotations are built from quaternions by the textbook
//! formula (not by our exp), so the test does not check exp against itself.

mod common;
use common::Rng;
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};

fn textbook(q: [f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = q;
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// A quaternion of angle θ about a random axis, with a random overall sign (w < 0 half the time).
fn with_angle(rng: &mut Rng, theta: f64) -> [f64; 4] {
    let u = rng.unit_vector();
    let (s, c) = (theta / 2.0).sin_cos();
    let q = [c, s * u.x, s * u.y, s * u.z];
    if rng.uniform() < 0.5 {
        q.map(|x| -x)
    } else {
        q
    }
}

#[test]
fn exp_log_roundtrip_on_1e5_rotations_is_within_1e_14() {
    let mut rng = Rng::new(0x5EED_0001);
    let pi = core::f64::consts::PI;
    let mut worst = [0.0f64; 4];
    for i in 0..100_000 {
        let (class, q) = match i % 4 {
            0 => (0, rng.quaternion()),
            1 => {
                let theta = pi - 1e-6 * rng.uniform();
                (1, with_angle(&mut rng, theta))
            }
            2 => {
                let theta = 1e-8 * rng.uniform();
                (2, with_angle(&mut rng, theta))
            }
            _ => {
                // Exactly π, or quaternions with |w| ≈ 1e-13.
                let theta = if rng.uniform() < 0.5 {
                    pi
                } else {
                    pi - 2e-13 * rng.uniform()
                };
                (3, with_angle(&mut rng, theta))
            }
        };
        let m = textbook(q);
        let r = SO3::from_matrix_unchecked(m);
        let back = SO3::exp(&r.log());
        let err = (back.matrix() - m).norm();
        worst[class] = worst[class].max(err);
        assert!(
            err <= 1e-14,
            "rotation {i} (class {class}, q = {q:?}): error {err:e}"
        );
    }
    eprintln!(
        "worst ‖exp(log R) − R‖_F: random {:e}, near π {:e}, tiny {:e}, at π {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn log_angle_is_accurate_at_both_ends() {
    let mut rng = Rng::new(7);
    for &theta in &[
        0.0,
        1e-300,
        1e-12,
        1e-10,
        1e-8,
        1e-4,
        1.0,
        3.0,
        core::f64::consts::PI - 1e-9,
        core::f64::consts::PI,
    ] {
        for _ in 0..100 {
            let m = textbook(with_angle(&mut rng, theta));
            let w = SO3::from_matrix_unchecked(m).log();
            // Scaled norm: ‖w‖² underflows for θ = 1e-300.
            let m = w.amax();
            let got = if m == 0.0 { 0.0 } else { (w / m).norm() * m };
            // Relative accuracy for small angles, absolute (a few ulps of π) for large ones.
            let tol = if theta < 1.0 { 1e-15 * theta } else { 4e-15 };
            assert!((got - theta).abs() <= tol, "θ = {theta:e}: got {got:e}");
        }
    }
}

#[test]
fn se3_exp_log_roundtrip_near_pi_and_zero() {
    let mut rng = Rng::new(11);
    let pi = core::f64::consts::PI;
    for i in 0..20_000 {
        let theta = match i % 3 {
            0 => pi - 1e-9 * rng.uniform(),
            1 => 1e-10 * rng.uniform(),
            _ => pi * rng.uniform(),
        };
        let r = SO3::from_matrix_unchecked(textbook(with_angle(&mut rng, theta)));
        let p = Vector3::new(
            rng.range(-500.0, 500.0),
            rng.range(-500.0, 500.0),
            rng.range(-500.0, 500.0),
        );
        let g = SE3::from_parts(r, p);
        let back = SE3::exp(&g.log());
        let er = (back.rotation().matrix() - r.matrix()).norm();
        let ep = (back.translation() - p).norm();
        assert!(er <= 1e-14, "θ = {theta:e}: rotation error {er:e}");
        assert!(
            ep <= 1e-12 * 500.0,
            "θ = {theta:e}: translation error {ep:e}"
        );
    }
}
