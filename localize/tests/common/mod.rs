//! Helpers shared by the integration tests: seeded poses and points sampled on catalog faces.
#![allow(dead_code)]

pub use lie::test_utils::Rng;
use lie::{SE3, SO3};
use localize::Measurement;
use nalgebra::Vector3;
use surfaces::Model;

/// `n` points sampled on the model's faces (proportional to each face's parameter-box size),
/// expressed in the machine frame of `truth`, with optional Gaussian noise N(mu, sigma²) along the
/// outward normal.
pub fn sample(
    model: &Model,
    truth: &SE3<f64>,
    n: usize,
    rng: &mut Rng,
    mu: f64,
    sigma: f64,
) -> Vec<Measurement> {
    let faces = model.faces();
    let sizes: Vec<f64> = faces.iter().map(|f| f.size()).collect();
    let total: f64 = sizes.iter().sum();
    let mut out = Vec::with_capacity(n);
    // At least 3 points on every face, the rest by size.
    let mut counts: Vec<usize> = sizes
        .iter()
        .map(|s| 3 + ((n as f64 - 3.0 * faces.len() as f64).max(0.0) * s / total) as usize)
        .collect();
    let mut k = 0;
    while counts.iter().sum::<usize>() < n {
        counts[k % faces.len()] += 1;
        k += 1;
    }
    for (f, &c) in faces.iter().zip(&counts) {
        let d = f.domain();
        for _ in 0..c {
            let (u, v) = (
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            );
            let x = f.point(u, v);
            let nrm = f.outward_normal(u, v).unwrap_or_else(Vector3::z);
            let noise = if sigma > 0.0 || mu != 0.0 {
                mu + sigma * rng.normal()
            } else {
                0.0
            };
            out.push(Measurement::new(
                truth.act_point(&(x + nrm * noise)),
                f.id(),
            ));
        }
    }
    out.truncate(n.max(out.len().min(n)));
    out
}

/// A random pose: any orientation, translation within 300 mm.
pub fn random_pose(rng: &mut Rng) -> SE3<f64> {
    SE3::from_parts(
        SO3::from_quaternion_components(rng.quaternion()).unwrap(),
        rng.unit_vector() * rng.range(0.0, 300.0),
    )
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
