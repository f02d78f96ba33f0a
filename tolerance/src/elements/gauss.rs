//! Gaussian (orthogonal least-squares) fits: Levenberg–Marquardt on the exact geometric
//! residuals, each step the least-squares solution of the damped linearization by Householder
//! QR (not the normal equations: their condition number is the square of the Jacobian's), in
//! centered and scaled coordinates.

use super::geometry::Element;
use nalgebra::{DMatrix, DVector, Vector3};

/// How a Gauss–Newton run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Run {
    pub(crate) element: Element,
    pub(crate) sum_of_squares: f64,
    pub(crate) iterations: usize,
    pub(crate) converged: bool,
}

/// min ‖J δ + d‖² + λ‖D δ‖² by QR of the stacked [J; √λ D], D = diag of J's column norms.
pub(crate) fn damped_step(j: &DMatrix<f64>, d: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    let (m, k) = j.shape();
    let mut a = DMatrix::zeros(m + k, k);
    a.view_mut((0, 0), (m, k)).copy_from(j);
    let mut b = DVector::zeros(m + k);
    b.rows_mut(0, m).copy_from(&(-d));
    for c in 0..k {
        let norm = j.column(c).norm().max(1e-12);
        a[(m + c, c)] = lambda.sqrt() * norm;
    }
    solve_least_squares(a, b)
}

/// The least-squares solution of A x ≈ b (A tall, full column rank) by Householder QR.
pub(crate) fn solve_least_squares(a: DMatrix<f64>, mut b: DVector<f64>) -> Option<DVector<f64>> {
    let k = a.ncols();
    if a.nrows() < k || !a.iter().chain(b.iter()).all(|x| x.is_finite()) {
        return None;
    }
    let qr = a.qr();
    qr.q_tr_mul(&mut b);
    let r = qr.r();
    let rk = r.view((0, 0), (k, k)).into_owned();
    let top = b.rows(0, k).into_owned();
    let scale = rk.diagonal().iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if rk.diagonal().iter().any(|x| !(x.abs() > 1e-13 * scale)) {
        return None;
    }
    rk.solve_upper_triangular(&top)
}

fn sum_of_squares(e: &Element, pts: &[Vector3<f64>]) -> f64 {
    pts.iter().map(|x| e.residual(x).powi(2)).sum()
}

/// Levenberg–Marquardt from `start` on the (normalized) points.
pub(crate) fn gauss_newton(start: Element, pts: &[Vector3<f64>], max_iterations: usize) -> Run {
    let mut e = start;
    let mut f = sum_of_squares(&e, pts);
    let mut lambda = 1e-4;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations && f.is_finite() {
        iterations += 1;
        let (d, j) = e.linearize(pts);
        let Some(delta) = damped_step(&j, &d, lambda) else {
            lambda *= 10.0;
            if lambda > 1e12 {
                break;
            }
            continue;
        };
        let trial = e.updated(delta.as_slice());
        let ft = sum_of_squares(&trial, pts);
        if trial.is_finite() && ft <= f {
            let decrease = f - ft;
            e = trial;
            f = ft;
            lambda = (lambda / 10.0).max(1e-15);
            let step = delta.amax();
            if step <= 1e-14 || decrease <= 1e-30 + 1e-16 * f {
                converged = true;
                break;
            }
        } else {
            lambda *= 10.0;
            if lambda > 1e12 {
                // No damped step lowers the sum: a minimum to rounding.
                converged = true;
                break;
            }
        }
    }
    Run {
        element: e,
        sum_of_squares: f,
        iterations,
        converged,
    }
}

/// The covariance of the local parameters, σ̂²(JᵀJ)⁻¹ with σ̂² = Σd²/(m − k), from the QR of J
/// (R⁻¹R⁻ᵀ), or `None` when J is rank deficient or there is no degree of freedom left.
pub(crate) fn covariance(e: &Element, pts: &[Vector3<f64>]) -> Option<DMatrix<f64>> {
    let (d, j) = e.linearize(pts);
    let (m, k) = j.shape();
    if m <= k {
        return None;
    }
    let sigma2 = d.norm_squared() / (m - k) as f64;
    let r = j.qr().r();
    let rk = r.view((0, 0), (k, k)).into_owned();
    let rinv = rk.try_inverse()?;
    let cov = &rinv * rinv.transpose() * sigma2;
    cov.iter().all(|x| x.is_finite()).then_some(cov)
}
