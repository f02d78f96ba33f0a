//! Constructors, conversions, one-parameter subgroups and error reporting.

use lie::{Error, OneParameterSubgroup, SE3, SO2, SO3};
use nalgebra::{Matrix3, Matrix4, UnitQuaternion, Vector3};

#[test]
fn yaw_pitch_roll_is_z_y_x() {
    let (y, p, r) = (0.3f64, -0.7f64, 1.1f64);
    let expected = SO3::exp(&(Vector3::z() * y))
        * SO3::exp(&(Vector3::y() * p))
        * SO3::exp(&(Vector3::x() * r));
    let got = SO3::from_yaw_pitch_roll(y, p, r);
    assert!((got.matrix() - expected.matrix()).norm() <= 1e-15);
    let (a, b, c) = got.yaw_pitch_roll();
    assert!((a - y).abs() < 1e-14 && (b - p).abs() < 1e-14 && (c - r).abs() < 1e-14);
    // Table 2.1 starts: (α, β, γ) = (45°, 45°, 45°) gives this matrix.
    let d = 45f64.to_radians();
    let m = SO3::from_yaw_pitch_roll(d, d, d);
    let h = 0.5f64;
    let s = 0.5f64.sqrt();
    let expect = Matrix3::new(h, h * s - h, h * s + h, h, h * s + h, h * s - h, -s, h, h);
    assert!((m.matrix() - expect).norm() <= 1e-15);
    // Gimbal lock: pitch = ±90° still reproduces the matrix.
    for pitch in [core::f64::consts::FRAC_PI_2, -core::f64::consts::FRAC_PI_2] {
        let m = SO3::from_yaw_pitch_roll(0.4, pitch, -0.9);
        let (a, b, c) = m.yaw_pitch_roll();
        assert!((SO3::from_yaw_pitch_roll(a, b, c).matrix() - m.matrix()).norm() <= 1e-12);
    }
}

#[test]
fn axis_angle_and_quaternion_conversions() {
    let axis = Vector3::new(1.0f64, 2.0, 2.0);
    let r = SO3::<f64>::from_axis_angle(&axis, 1.2).unwrap();
    let (a, t) = r.axis_angle().unwrap();
    assert!((a - axis / 3.0).norm() <= 1e-15 && (t - 1.2).abs() <= 1e-15);
    let q = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 1.2);
    assert!((SO3::from_unit_quaternion(&q).matrix() - r.matrix()).norm() <= 1e-15);
    assert!(r.to_unit_quaternion().angle_to(&q) <= 1e-15);
    assert!(SO3::<f64>::identity().axis_angle().is_none());
    // nalgebra's own scaled_axis is exactly what we avoid near 0 and π; ours is exact there.
    let tiny = SO3::<f64>::exp(&Vector3::new(1e-12, 0.0, 0.0));
    assert!((tiny.log().x - 1e-12).abs() <= 1e-27);
}

#[test]
fn re_orthonormalization_finds_the_nearest_rotation() {
    let r = SO3::from_axis_angle(&Vector3::new(0.2, -1.0, 0.4), 2.0).unwrap();
    let drift = r.matrix() + Matrix3::new(1e-6, -2e-6, 0.0, 3e-6, 0.0, 1e-6, 0.0, 2e-6, -1e-6);
    let fixed = SO3::from_matrix_nearest(&drift).unwrap();
    assert!((fixed.matrix().transpose() * fixed.matrix() - Matrix3::identity()).norm() <= 4e-15);
    assert!((fixed.matrix() - r.matrix()).norm() <= 1e-5);
    // Closer than the original rotation to the drifted matrix (it is the nearest one).
    assert!((fixed.matrix() - drift).norm() <= (r.matrix() - drift).norm() + 1e-16);
    // A reflection is mapped to a proper rotation.
    let refl = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    assert!(
        SO3::from_matrix_nearest(&refl)
            .unwrap()
            .matrix()
            .determinant()
            > 0.0
    );
}

#[test]
fn screws_rotations_and_translations() {
    let q = Vector3::new(5.0f64, 0.0, 0.0);
    let screw = OneParameterSubgroup::screw(&q, &Vector3::z(), 2.0).unwrap();
    // A point at distance 3 from the axis follows the helix (q + 3(cos t, sin t), 2t).
    let x = q + Vector3::new(3.0, 0.0, 0.0);
    for &t in &[0.0f64, 0.5, 3.0, 7.0] {
        let y = screw.at(t).act_point(&x);
        let expected = q + Vector3::new(3.0 * t.cos(), 3.0 * t.sin(), 2.0 * t);
        assert!((y - expected).norm() <= 1e-12, "t = {t}");
    }
    assert!((screw.pitch().unwrap() - 2.0).abs() <= 1e-15);
    let (p, d) = screw.axis().unwrap();
    assert!((p - q).norm() <= 1e-15 && (d - Vector3::z()).norm() <= 1e-15);
    let rot = OneParameterSubgroup::rotation_about(&q, &Vector3::z()).unwrap();
    assert!(
        (rot.at(1.0).act_point(&q) - q).norm() <= 1e-14,
        "points on the axis are fixed"
    );
    let tr = OneParameterSubgroup::translation_along(&Vector3::new(0.0, 3.0, 4.0)).unwrap();
    assert!(
        (tr.at(10.0).act_point(&Vector3::zeros()) - Vector3::new(0.0, 6.0, 8.0)).norm() <= 1e-14
    );
    assert!(tr.pitch().is_none() && tr.axis().is_none());
}

#[test]
fn bad_inputs_are_clear_errors() {
    assert!(matches!(
        SO3::from_axis_angle(&Vector3::zeros(), 1.0),
        Err(Error::ZeroDirection { .. })
    ));
    assert!(matches!(
        SO3::from_axis_angle(&Vector3::x(), f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    let not_rot = Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    let e = SO3::try_from_matrix(&not_rot, 1e-9).unwrap_err();
    assert!(
        e.to_string().contains("not a rotation") && e.to_string().contains("from_matrix_nearest"),
        "{e}"
    );
    let refl = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    assert!(matches!(
        SO3::try_from_matrix(&refl, 1e-9),
        Err(Error::NotARotation { .. })
    ));
    let mut h = Matrix4::identity();
    h[(3, 0)] = 1.0;
    assert!(matches!(
        SE3::try_from_homogeneous(&h, 1e-9),
        Err(Error::NotHomogeneous { .. })
    ));
    h[(3, 0)] = f64::INFINITY;
    assert!(matches!(
        SE3::try_from_homogeneous(&h, 1e-9),
        Err(Error::NonFinite { .. })
    ));
    assert!(SO2::from_cos_sin(0.0f64, 0.0).is_err());
    assert!(SO3::from_quaternion_components([0.0f64; 4]).is_err());
    assert!(OneParameterSubgroup::screw(&Vector3::zeros(), &Vector3::z(), f64::NAN).is_err());
    assert!(OneParameterSubgroup::translation_along(&Vector3::<f64>::zeros()).is_err());
    // A slightly drifted matrix within tolerance is accepted and cleaned.
    let r = SO3::from_axis_angle(&Vector3::x(), 0.3).unwrap();
    let drift = r.matrix() * (1.0 + 1e-12);
    let ok = SO3::try_from_matrix(&drift, 1e-9).unwrap();
    assert!((ok.matrix().transpose() * ok.matrix() - Matrix3::identity()).norm() <= 4e-15);
}
