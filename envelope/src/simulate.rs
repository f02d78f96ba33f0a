//! Simulated measurements of partially machined parts, as in thesis §4.3.5: points chosen
//! uniformly on the CAD faces, the unfinished faces offset outward by their stock ("machine
//! volumes"), moved by a known transformation, with noise N(μ, σ²) along the normals.

use lie::random::Rng;
use lie::SE3;
use localize::Measurement;
use nalgebra::Vector3;
use surfaces::{Model, Role};

/// How many points, how much stock and noise.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Points spread round robin over the finished faces.
    pub finished: usize,
    /// Points spread round robin over the unfinished faces.
    pub unfinished: usize,
    /// Stock on an unfinished face beyond its allowance (0: exactly the allowance).
    pub extra_stock: f64,
    /// Noise mean μ along the normals.
    pub mu: f64,
    /// Noise σ.
    pub sigma: f64,
}

impl Sampling {
    /// `finished` and `unfinished` points, `extra_stock` beyond the allowances, noise N(μ, σ²)
    /// along the normals.
    pub fn new(finished: usize, unfinished: usize, extra_stock: f64, mu: f64, sigma: f64) -> Self {
        Self {
            finished,
            unfinished,
            extra_stock,
            mu,
            sigma,
        }
    }
}

/// The measurements of `model` placed by `truth` (parameters within the middle 90% of each
/// face's box; faces with unbounded parameters are skipped).
pub fn measurements(model: &Model, truth: &SE3<f64>, s: &Sampling, seed: u64) -> Vec<Measurement> {
    let mut rng = Rng::new(seed);
    let bounded = |f: &&surfaces::Face| f.domain().u.is_bounded() && f.domain().v.is_bounded();
    let fin: Vec<_> = model
        .faces()
        .iter()
        .filter(|f| f.role() == Role::Finished)
        .filter(bounded)
        .collect();
    let unf: Vec<_> = model
        .faces()
        .iter()
        .filter(|f| f.role() == Role::Unfinished)
        .filter(bounded)
        .collect();
    let mut out = Vec::new();
    for (faces, n, offset) in [(&fin, s.finished, false), (&unf, s.unfinished, true)] {
        if faces.is_empty() {
            continue;
        }
        for i in 0..n {
            let f = faces[i % faces.len()];
            let d = f.domain();
            let (u, v) = (
                d.u.min + (0.05 + 0.9 * rng.uniform()) * d.u.length(),
                d.v.min + (0.05 + 0.9 * rng.uniform()) * d.v.length(),
            );
            let normal = f.outward_normal(u, v).unwrap_or_else(Vector3::z);
            let stock = if offset {
                f.allowance().unwrap_or(0.0) + s.extra_stock
            } else {
                0.0
            };
            let e = s.mu + s.sigma * rng.normal();
            out.push(Measurement::new(
                truth.act_point(&(f.point(u, v) + normal * (stock + e))),
                f.id(),
            ));
        }
    }
    out
}

/// A 100 × 80 × 50 block: a finished top (tolerance 0.05) and four unfinished sides with an
/// allowance of 1.5 — the test part of a least-squares envelopment that must not depend on
/// where the sides were probed (with a uniform stock its balanced pose is the true one).
pub fn stock_block() -> surfaces::Result<Model> {
    let side = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: f64| {
        format!(
            r#"{{"id": "{id}", "role": "unfinished", "allowance": 1.5, "surface": {{"type": "plane", "origin": {o:?}, "normal": {n:?}, "x_axis": {x:?}}}, "trim": {{"u": [0, {u}], "v": [0, 50]}}}}"#
        )
    };
    let json = format!(
        r#"{{"name": "block", "units": "mm", "faces": [
        {{"id": "top", "role": "finished", "tolerance": 0.05, "surface": {{"type": "plane", "origin": [0, 0, 50], "normal": [0, 0, 1], "x_axis": [1, 0, 0]}}, "trim": {{"u": [0, 100], "v": [0, 80]}}}},
        {}, {}, {}, {}]}}"#,
        side(
            "x0",
            [0.0, 0.0, 50.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            80.0
        ),
        side(
            "x100",
            [100.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            80.0
        ),
        side(
            "y0",
            [0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [1.0, 0.0, 0.0],
            100.0
        ),
        side(
            "y80",
            [0.0, 80.0, 50.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            100.0
        ),
    );
    Model::from_json_str(&json)
}

/// The uniform-stock test case of [`stock_block`]: the block clamped at a known pose, and how it
/// is sampled — 20 points on the finished top, 15 on each side, the sides carrying 2.0 of stock
/// (0.5 beyond the allowance of 1.5), no noise. Its balanced pose is the true one.
pub fn uniform_stock() -> surfaces::Result<(Model, SE3<f64>, Sampling)> {
    Ok((
        stock_block()?,
        SE3::from_yaw_pitch_roll(0.5, 0.02, -0.03, Vector3::new(300.0, 200.0, 80.0)),
        Sampling::new(20, 60, 0.5, 0.0, 0.0),
    ))
}
