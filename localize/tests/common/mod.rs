//! Helpers shared by the integration tests: seeded poses and points sampled on catalog faces.
#![allow(dead_code)]

pub use lie::test_utils::Rng;
use lie::SE3;

#[allow(unused_imports)]
pub use localize::simulate::sample;

/// A random pose: any orientation, translation within 300 mm.
pub fn random_pose(rng: &mut Rng) -> SE3<f64> {
    SE3::from_parts(rng.rotation(), rng.unit_vector() * rng.range(0.0, 300.0))
}

/// truth·exp(ξ) with a rotation of exactly `angle` about a random axis and a translation of up
/// to `shift` mm.
pub fn perturbed(truth: &SE3<f64>, rng: &mut Rng, angle: f64, shift: f64) -> SE3<f64> {
    let xi = lie::Twist::new(
        rng.unit_vector() * rng.range(0.0, shift),
        rng.unit_vector() * angle,
    );
    *truth * SE3::exp(&xi)
}
