//! The weighted cross-covariance of the measured and home points (thesis eq. 2.9), shared by
//! the updates that solve the orthogonal Procrustes problem.

use crate::strategy::Correspondences;
use nalgebra::{Matrix3, Vector3};

/// Weighted centroids ȳ (machine) and x̄ (model) and W = Σ w (y − ȳ)(x − x̄)ᵀ (thesis eq. 2.9).
pub(crate) fn cross_covariance(
    c: &Correspondences<'_>,
) -> (Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
    let ybar = c.centroid(c.measured);
    let xbar = c.centroid(c.feet);
    let mut w = Matrix3::zeros();
    for ((y, x), wi) in c.measured.iter().zip(c.feet).zip(c.weights) {
        w += (y - ybar) * (x - xbar).transpose() * *wi;
    }
    (ybar, xbar, w)
}
