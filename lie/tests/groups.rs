//! Group axioms and exp/log/adjoint invariants, each run in the four regimes of
//! `lie::test_utils` (identity, exp(1e-8·random), random, adversarial near π).

use lie::test_utils::{any_pose, any_rotation, pose, twist_in_principal_range, Regime};
use lie::{Twist, SE2, SE3, SO3};
use nalgebra::{Isometry3, Matrix4, Vector2, Vector3};
use proptest::prelude::*;

const SCALE: f64 = 100.0; // mm

fn pose_close(a: &SE3<f64>, b: &SE3<f64>, tol_r: f64, tol_p: f64) -> bool {
    (a.rotation().matrix() - b.rotation().matrix()).norm() <= tol_r
        && (a.translation() - b.translation()).norm() <= tol_p
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn associativity(a in any_pose(SCALE), b in any_pose(SCALE), c in any_pose(SCALE)) {
        prop_assert!(pose_close(&((a * b) * c), &(a * (b * c)), 1e-14, 1e-12));
    }

    #[test]
    fn inverse_and_identity(g in any_pose(SCALE)) {
        let e = SE3::identity();
        prop_assert!(pose_close(&(g * g.inverse()), &e, 1e-14, 1e-12));
        prop_assert!(pose_close(&(g.inverse() * g), &e, 1e-14, 1e-12));
        prop_assert!(pose_close(&(g * e), &g, 0.0, 0.0));
        prop_assert!(pose_close(&(e * g), &g, 0.0, 0.0));
    }

    #[test]
    fn action_is_compatible_with_composition(a in any_pose(SCALE), b in any_pose(SCALE), x in prop::array::uniform3(-SCALE..SCALE)) {
        let x = Vector3::from(x);
        let lhs = (a * b).act_point(&x);
        let rhs = a.act_point(&b.act_point(&x));
        prop_assert!((lhs - rhs).norm() <= 1e-12);
        prop_assert!((a.inverse_act_point(&a.act_point(&x)) - x).norm() <= 1e-12);
    }

    #[test]
    fn exp_of_log_is_identity_map(g in any_pose(SCALE)) {
        let back = SE3::exp(&g.log());
        prop_assert!(pose_close(&back, &g, 1e-14, 1e-12), "{g:?} -> {back:?}");
    }

    #[test]
    fn log_of_exp_in_principal_range(xi in twist_in_principal_range(SCALE)) {
        let back = SE3::exp(&xi).log();
        let e = (back.to_vector() - xi.to_vector()).norm();
        // Near θ = π the log is ill-conditioned in v: |dv| ≈ |v| ε / (π − θ).
        let theta = xi.omega.norm();
        let tol = 1e-13 * (1.0 + xi.v.norm()) / (core::f64::consts::PI - theta).clamp(1e-6, 1.0);
        prop_assert!(e <= tol.max(1e-13), "ξ = {xi:?}: error {e:e} > {tol:e}");
    }

    #[test]
    fn rotation_log_exp(r in any_rotation()) {
        let back = SO3::exp(&r.log());
        prop_assert!((back.matrix() - r.matrix()).norm() <= 1e-14);
        prop_assert!(r.log().norm() <= core::f64::consts::PI + 4e-15);
    }

    #[test]
    fn adjoint_is_a_homomorphism(a in any_pose(SCALE), b in any_pose(SCALE)) {
        let lhs = (a * b).adjoint();
        let rhs = a.adjoint() * b.adjoint();
        prop_assert!((lhs - rhs).norm() <= 1e-12 * (1.0 + lhs.norm()));
    }

    #[test]
    fn conjugation_is_exp_of_adjoint(g in any_pose(SCALE), xi in twist_in_principal_range(10.0)) {
        let lhs = g * SE3::exp(&xi) * g.inverse();
        let rhs = SE3::exp(&Twist::from_vector(&(g.adjoint() * xi.to_vector())));
        prop_assert!(pose_close(&lhs, &rhs, 1e-12, 1e-10), "{lhs:?} vs {rhs:?}");
        let direct = g.adjoint_act(&xi).to_vector();
        prop_assert!((direct - g.adjoint() * xi.to_vector()).norm() <= 1e-12 * (1.0 + direct.norm()));
    }

    #[test]
    fn hat_vee_and_bracket(xi in twist_in_principal_range(SCALE), eta in twist_in_principal_range(SCALE)) {
        prop_assert_eq!(Twist::vee(&xi.hat()), xi);
        // [ξ̂, η̂] = (ad_ξ η)^ = ([ξ, η])^
        let commutator = xi.hat() * eta.hat() - eta.hat() * xi.hat();
        let b = xi.bracket(&eta);
        prop_assert!((commutator - b.hat()).norm() <= 1e-10 * (1.0 + commutator.norm()));
        prop_assert!((xi.ad() * eta.to_vector() - b.to_vector()).norm() <= 1e-10 * (1.0 + b.to_vector().norm()));
    }

    #[test]
    fn conversions_round_trip(g in any_pose(SCALE)) {
        let iso: Isometry3<f64> = g.into();
        let back = SE3::from(iso);
        prop_assert!(pose_close(&back, &g, 1e-14, 1e-12));
        // Point action agrees with nalgebra's.
        let x = nalgebra::Point3::new(1.0, -2.0, 3.0);
        prop_assert!(((iso * x) - g.transform_point(&x)).norm() <= 1e-12);
        let h = g.to_homogeneous();
        let back = SE3::try_from_homogeneous(&h, 1e-9).unwrap();
        prop_assert!(pose_close(&back, &g, 1e-14, 0.0));
        let r3 = g.rotation().to_rotation3();
        prop_assert!((SO3::from_rotation3(&r3).matrix() - g.rotation().matrix()).norm() == 0.0);
    }

    #[test]
    fn yaw_pitch_roll_round_trip(r in any_rotation()) {
        let (y, p, ro) = r.yaw_pitch_roll();
        let back = SO3::from_yaw_pitch_roll(y, p, ro);
        prop_assert!((back.matrix() - r.matrix()).norm() <= 1e-9, "{r:?} -> ({y}, {p}, {ro})");
    }

    #[test]
    fn pose_error_is_symmetric_and_zero_on_equal(a in any_pose(SCALE), b in any_pose(SCALE)) {
        let e = a.error_to(&b);
        let f = b.error_to(&a);
        prop_assert!((e.rotation - f.rotation).abs() <= 1e-12);
        prop_assert!((e.translation - f.translation).abs() <= 1e-12);
        prop_assert!(a.error_to(&a).rotation <= 1e-14); // RᵀR = I to rounding; the quaternion log keeps its angle at that level
        prop_assert!(a.error_to(&a).translation == 0.0);
    }

    #[test]
    fn se2_axioms_and_exp_log(theta in -3.1f64..3.1, x in -100.0f64..100.0, y in -100.0f64..100.0, t2 in -3.0f64..3.0) {
        let g = SE2::new(theta, Vector2::new(x, y));
        let h = SE2::new(t2, Vector2::new(y, -x));
        let back = SE2::exp(&g.log());
        prop_assert!((back.to_homogeneous() - g.to_homogeneous()).norm() <= 1e-12);
        prop_assert!(((g * g.inverse()).to_homogeneous() - nalgebra::Matrix3::identity()).norm() <= 1e-12);
        prop_assert!(((g * h).adjoint() - g.adjoint() * h.adjoint()).norm() <= 1e-10);
        // SE(2) agrees with SE(3) on the plane.
        let p = Vector2::new(3.0, 4.0);
        let q3 = g.to_se3().act_point(&Vector3::new(p.x, p.y, 0.0));
        let q2 = g.act_point(&p);
        prop_assert!((q3.xy() - q2).norm() <= 1e-12 && q3.z == 0.0);
    }
}

#[test]
fn se2_exp_log_at_small_and_pi() {
    for &w in &[0.0, 1e-12, 1e-6, 1e-3, 3.0, core::f64::consts::PI] {
        let xi = lie::Twist2::new(Vector2::new(2.0, -5.0), w);
        let back = SE2::exp(&xi).log();
        assert!(
            (back.to_vector() - xi.to_vector()).norm() <= 1e-13,
            "ω = {w}"
        );
        // Against the 3×3 matrix exponential by its series.
        let a = xi.hat();
        let mut term = nalgebra::Matrix3::identity();
        let mut sum = term;
        for k in 1..40 {
            term = term * a / k as f64;
            sum += term;
        }
        assert!(
            (SE2::exp(&xi).to_homogeneous() - sum).norm() <= 1e-12,
            "ω = {w}"
        );
    }
}

#[test]
fn se3_exp_matches_matrix_exponential_series() {
    for &t in &[0.0, 1e-9, 1e-3, 0.5, 2.0, 3.1] {
        let xi = Twist::new(
            Vector3::new(1.0, -2.0, 0.5),
            Vector3::new(0.3, -0.4, 0.866).normalize() * t,
        );
        let a = xi.hat();
        let mut term = Matrix4::identity();
        let mut sum = term;
        for k in 1..60 {
            term = term * a / k as f64;
            sum += term;
        }
        assert!(
            (SE3::exp(&xi).to_homogeneous() - sum).norm() <= 1e-13,
            "θ = {t}"
        );
    }
}

#[test]
fn f32_group_axioms() {
    use nalgebra::Vector3 as V;
    let g =
        SE3::<f32>::from_axis_angle(&V::new(1.0, 2.0, 3.0), 2.5, V::new(10.0, -20.0, 5.0)).unwrap();
    let h = SE3::<f32>::exp(&Twist::new(V::new(0.5, 0.1, -0.2), V::new(1e-4, 0.0, 3.0)));
    let k = SE3::<f32>::from_yaw_pitch_roll(0.3, -1.2, 2.9, V::new(1.0, 1.0, 1.0));
    let e = SE3::<f32>::identity();
    let close = |a: &SE3<f32>, b: &SE3<f32>, tol: f32| {
        (a.rotation().matrix() - b.rotation().matrix()).norm() <= tol
            && (a.translation() - b.translation()).norm() <= tol * 100.0
    };
    assert!(close(&((g * h) * k), &(g * (h * k)), 1e-5));
    assert!(close(&(g * g.inverse()), &e, 1e-5));
    for x in [g, h, k] {
        assert!(close(&SE3::exp(&x.log()), &x, 2e-5), "{x:?}");
        let lhs = (x * g).adjoint();
        assert!((lhs - x.adjoint() * g.adjoint()).norm() <= 1e-4 * lhs.norm());
    }
    // Near π and near 0 in f32.
    for t in [
        0.0f32,
        1e-7,
        1e-3,
        3.1,
        core::f32::consts::PI - 1e-3,
        core::f32::consts::PI,
    ] {
        let r = SO3::<f32>::exp(&(V::new(0.0, 0.6, 0.8) * t));
        assert!(
            (SO3::exp(&r.log()).matrix() - r.matrix()).norm() <= 2e-6,
            "θ = {t}"
        );
    }
    let s = lie::SE2::<f32>::new(1.0, nalgebra::Vector2::new(1.0, 2.0));
    assert!((SE2::exp(&s.log()).to_homogeneous() - s.to_homogeneous()).norm() <= 1e-5);
}

#[test]
fn regimes_are_all_exercised() {
    // The strategies produce what they claim: identity exactly, tiny angles, and mostly angles
    // at π in the adversarial regime (three of its four generators are at or within 2e-13 of π).
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let id = pose(Regime::Identity, 1.0)
        .new_tree(&mut runner)
        .unwrap()
        .current();
    assert_eq!(id, SE3::identity());
    let mut near_pi = 0;
    for _ in 0..200 {
        let t = pose(Regime::Tiny, 1.0)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        assert!(t.rotation().angle() <= 1e-8);
        let a = pose(Regime::Adversarial, 1.0)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        if a.rotation().angle() >= core::f64::consts::PI - 1e-12 {
            near_pi += 1;
        }
    }
    assert!(
        near_pi >= 100,
        "only {near_pi} of 200 adversarial rotations are at π"
    );
}
