//! The simulation of `symmetric-localization-convergence.txt` Section 4, and its published
//! results (Table 1), for the reproduction (`cargo xtask reproduce symmetric`) and the tests.
//!
//! The catalog model `paraboloid` (x² + y² = 2pz, p = 1000), the 25 points x, y ∈ {−20, −10,
//! 0, 10, 20} on it, moved by the rotation of 80° about (1, 1, 0); initial pose the identity;
//! δ = 10⁻⁶.

use crate::error::Result;
use lie::SE3;
use localize::{Measurement, Problem};
use nalgebra::{Matrix3x4, Vector3};
use surfaces::Model;

/// The true configuration: the rotation of 80° about (1, 1, 0).
pub fn section4_truth() -> SE3<f64> {
    let axis = Vector3::new(1.0, 1.0, 0.0).normalize();
    SE3::exp(&lie::Twist::new(
        Vector3::zeros(),
        axis * 80f64.to_radians(),
    ))
}

/// The 25 measured points of Section 4 (the grid points of the paraboloid moved by the truth).
pub fn section4_measurements() -> Vec<Measurement> {
    let truth = section4_truth();
    let mut m = Vec::with_capacity(25);
    for i in -2..=2 {
        for j in -2..=2 {
            let (x, y) = (10.0 * i as f64, 10.0 * j as f64);
            let p = Vector3::new(x, y, (x * x + y * y) / 2000.0);
            m.push(Measurement::new(truth.act_point(&p), "paraboloid"));
        }
    }
    m
}

/// The Section 4 problem on the catalog `paraboloid`.
pub fn section4_problem() -> Result<Problem> {
    let model = Model::catalog("paraboloid").map_err(|e| crate::Error::Localize(e.into()))?;
    Ok(Problem::new(model, &section4_measurements())?)
}

/// The paper's termination tolerance δ.
pub const SECTION4_DELTA: f64 = 1e-6;

/// One row of the paper's Table 1: the resulting configuration [R | p] and the iteration count,
/// `None` where the paper reports divergence.
#[non_exhaustive]
#[derive(Debug, Clone, Copy)]
pub struct Table1Row {
    /// The algorithm as the paper names it.
    pub algorithm: &'static str,
    /// The printed 3×4 matrix [R | p] (four decimals).
    pub configuration: Option<[[f64; 4]; 3]>,
    /// The printed iteration count.
    pub iterations: Option<usize>,
}

impl Table1Row {
    /// The printed matrix.
    pub fn matrix(&self) -> Option<Matrix3x4<f64>> {
        self.configuration
            .map(|c| Matrix3x4::from_fn(|i, j| c[i][j]))
    }
}

/// Table 1 of the paper, as printed.
pub const TABLE_1: [Table1Row; 5] = [
    Table1Row {
        algorithm: "TSL",
        configuration: Some([
            [0.4133, 0.5867, -0.6964, 0.2990],
            [0.5867, 0.4133, 0.6964, -0.2990],
            [0.6964, -0.6964, -0.1735, -0.0952],
        ]),
        iterations: Some(6),
    },
    Table1Row {
        algorithm: "FSL",
        configuration: None,
        iterations: None,
    },
    Table1Row {
        algorithm: "STSL",
        configuration: Some([
            [0.5867, 0.4133, 0.6964, -0.0270],
            [0.4133, 0.5867, -0.6964, 0.0270],
            [-0.6964, 0.6964, 0.1734, 0.2166],
        ]),
        iterations: Some(2),
    },
    Table1Row {
        algorithm: "FSL with bound constraints",
        configuration: Some([
            [0.5868, 0.4132, 0.6964, 0.0],
            [0.4132, 0.5868, -0.6964, 0.0],
            [-0.6964, 0.6964, 0.1736, 0.0],
        ]),
        iterations: Some(4),
    },
    Table1Row {
        algorithm: "SFSL",
        configuration: Some([
            [0.5868, 0.4132, 0.6964, 0.0],
            [0.4132, 0.5868, -0.6964, 0.0],
            [-0.6964, 0.6964, 0.1736, 0.0],
        ]),
        iterations: Some(4),
    },
];
