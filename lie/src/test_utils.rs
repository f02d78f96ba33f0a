//! Shared proptest strategies (feature `test-utils`): poses and twists in the four regimes every
//! crate tests against — at the identity, at exp(1e-8·random), at random poses, and at
//! adversarial ones (θ = π exactly, conjugated π rotations, quaternions with w ≈ 1e-13 and w < 0).

use crate::se3::SE3;
use crate::so3::SO3;
use crate::twist::Twist;
use nalgebra::Vector3;
use proptest::prelude::*;

/// The four regimes of rotations.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Exactly the identity.
    Identity,
    /// exp(1e-8 · random unit-scale vector).
    Tiny,
    /// Uniformly random rotations (normalized Gaussian quaternions).
    Random,
    /// θ = π exactly, conjugated π rotations, quaternions with w ≈ ±1e-13 and w < 0.
    Adversarial,
}

/// A uniformly random unit vector (z uniform in [−1, 1], azimuth uniform; no rejection).
pub fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..=1.0, 0.0f64..core::f64::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// A uniformly random unit quaternion (w, x, y, z) with either sign of w (Shoemake's method).
pub fn quaternion() -> impl Strategy<Value = [f64; 4]> {
    (
        0.0f64..1.0,
        0.0f64..core::f64::consts::TAU,
        0.0f64..core::f64::consts::TAU,
    )
        .prop_map(|(u, a, b)| {
            let (s1, s2) = ((1.0 - u).sqrt(), u.sqrt());
            [s2 * b.cos(), s1 * a.sin(), s1 * a.cos(), s2 * b.sin()]
        })
}

/// Rotations of one regime.
pub fn rotation(regime: Regime) -> BoxedStrategy<SO3<f64>> {
    match regime {
        Regime::Identity => Just(SO3::identity()).boxed(),
        Regime::Tiny => unit_vector()
            .prop_flat_map(|u| (Just(u), 0.0f64..1.0))
            .prop_map(|(u, s)| SO3::exp(&(u * (1e-8 * s))))
            .boxed(),
        Regime::Random => quaternion().prop_map(quat_rotation).boxed(),
        Regime::Adversarial => prop_oneof![
            // θ = π exactly about a random axis.
            unit_vector().prop_map(|u| SO3::exp(&(u * core::f64::consts::PI))),
            // A π rotation about a coordinate axis, conjugated by a random rotation.
            (quaternion(), 0usize..3).prop_map(|(q, i)| {
                let h = quat_rotation(q);
                let mut e = Vector3::zeros();
                e[i] = core::f64::consts::PI;
                h * SO3::exp(&e) * h.inverse()
            }),
            // Quaternions with w ≈ ±1e-13 (angles within 2e-13 of π), and w < 0.
            (unit_vector(), -1.0f64..1.0).prop_map(|(u, s)| {
                let w = 1e-13 * s;
                let k = (1.0 - w * w).sqrt();
                quat_rotation([w, k * u.x, k * u.y, k * u.z])
            }),
            quaternion().prop_map(|q| {
                let w = -q[0].abs();
                quat_rotation([w, q[1], q[2], q[3]])
            }),
        ]
        .boxed(),
    }
}

/// The rotation matrix of a quaternion by the textbook formula (independent of our exp/log).
pub fn quat_rotation(q: [f64; 4]) -> SO3<f64> {
    SO3::from_quaternion_components(q).unwrap_or_else(|_| SO3::identity())
}

/// Rotations from all four regimes.
pub fn any_rotation() -> BoxedStrategy<SO3<f64>> {
    prop_oneof![
        rotation(Regime::Identity),
        rotation(Regime::Tiny),
        rotation(Regime::Random),
        rotation(Regime::Adversarial),
    ]
    .boxed()
}

/// Poses with rotations of one regime and translations of size up to `scale`
/// (zero translation for the identity regime, 1e-8·scale for the tiny one).
pub fn pose(regime: Regime, scale: f64) -> BoxedStrategy<SE3<f64>> {
    let t = match regime {
        Regime::Identity => 0.0,
        Regime::Tiny => 1e-8 * scale,
        _ => scale,
    };
    (rotation(regime), -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(move |(r, x, y, z)| SE3::from_parts(r, Vector3::new(x, y, z) * t))
        .boxed()
}

/// Poses from all four regimes.
pub fn any_pose(scale: f64) -> BoxedStrategy<SE3<f64>> {
    prop_oneof![
        pose(Regime::Identity, scale),
        pose(Regime::Tiny, scale),
        pose(Regime::Random, scale),
        pose(Regime::Adversarial, scale),
    ]
    .boxed()
}

/// Twists with |ω| < π − 1e-6 (where log(exp ξ) = ξ), |v| ≤ `scale`, in the regimes
/// zero, tiny (1e-8), random, and near π.
pub fn twist_in_principal_range(scale: f64) -> BoxedStrategy<Twist<f64>> {
    let pi = core::f64::consts::PI;
    (unit_vector(), unit_vector(), 0.0f64..1.0, 0usize..4)
        .prop_map(move |(a, b, s, regime)| {
            let theta = match regime {
                0 => 0.0,
                1 => 1e-8 * s,
                2 => (pi - 1e-6) * s,
                _ => pi - 1e-6 - 1e-3 * s,
            };
            Twist::new(b * (scale * s), a * theta)
        })
        .boxed()
}

pub use crate::random::Rng;
