//! Simulated measurements: points of a model's faces placed by a known pose, with probing noise
//! along the outward normals (the simulation protocol of thesis §2.8: points chosen on the
//! surfaces, moved by a known transformation, plus N(μ, σ²) noise).

use crate::problem::Measurement;
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::Model;

/// `n` points taken round robin over the model's faces, each at uniformly random parameters of
/// the face's box, moved by `truth` (model → machine), with noise N(`mu`, `sigma`²) along the
/// outward normal (no noise when both are 0).
pub fn sample(
    model: &Model,
    truth: &SE3<f64>,
    n: usize,
    rng: &mut Rng,
    mu: f64,
    sigma: f64,
) -> Vec<Measurement> {
    sample_clustered(model, truth, n, rng, mu, sigma, 1.0)
}

/// As [`sample`], but with the parameters drawn from the corner `fraction` ∈ (0, 1] of each
/// face's box (u and v each from the first `fraction` of their range): clustered instead of
/// spread-out points (thesis §3.3.4, Fig. 3.2).
pub fn sample_clustered(
    model: &Model,
    truth: &SE3<f64>,
    n: usize,
    rng: &mut Rng,
    mu: f64,
    sigma: f64,
    fraction: f64,
) -> Vec<Measurement> {
    let faces = model.faces();
    let fraction = if fraction > 0.0 && fraction <= 1.0 {
        fraction
    } else {
        1.0
    };
    (0..n)
        .map(|i| {
            let f = &faces[i % faces.len()];
            let d = f.domain();
            let (u, v) = (
                d.u.min + rng.uniform() * fraction * d.u.length(),
                d.v.min + rng.uniform() * fraction * d.v.length(),
            );
            let normal = f.outward_normal(u, v).unwrap_or_else(Vector3::z);
            let noise = if sigma > 0.0 || mu != 0.0 {
                mu + sigma * rng.normal()
            } else {
                0.0
            };
            Measurement::new(truth.act_point(&(f.point(u, v) + normal * noise)), f.id())
        })
        .collect()
}
