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
    lm(start, pts, max_iterations, 0)
}

/// Levenberg–Marquardt with the first `held` local parameters fixed.
fn lm(start: Element, pts: &[Vector3<f64>], max_iterations: usize, held: usize) -> Run {
    let mut e = start;
    let mut f = sum_of_squares(&e, pts);
    let mut lambda = 1e-4;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations && f.is_finite() {
        iterations += 1;
        let (d, j) = e.linearize(pts);
        let free = j.columns(held, j.ncols() - held).into_owned();
        let Some(delta) = damped_step(&free, &d, lambda).map(|step| {
            DVector::from_fn(
                j.ncols(),
                |c, _| if c < held { 0.0 } else { step[c - held] },
            )
        }) else {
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
            if step <= 1e-15 {
                converged = true;
                break;
            }
            if decrease <= 1e-30 + 1e-15 * f {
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
    if converged && held == 0 {
        // Near the minimum the sum changes by rounding only while an ill-conditioned valley's
        // parameters may still be 1e-8 off, and a damped step is short because of λ: finish
        // with undamped steps.
        (e, iterations) = polish(e, pts, iterations, max_iterations);
        f = sum_of_squares(&e, pts);
    }
    Run {
        element: e,
        sum_of_squares: f,
        iterations,
        converged,
    }
}

/// Undamped Gauss–Newton steps judged by their lengths, not by the sum of squares (which
/// rounding blurs near the minimum): taken while each is shorter than 0.9 of the one before,
/// so the iteration contracts to the stationary point (linearly where the residuals' curvature
/// is comparable to JᵀJ's smallest eigenvalue: a 10° cone patch contracts by 0.5 a step);
/// stops at a step of 1e-16 or when the steps stop shrinking (rounding reached).
fn polish(
    mut e: Element,
    pts: &[Vector3<f64>],
    mut iterations: usize,
    max_iterations: usize,
) -> (Element, usize) {
    let mut last = f64::INFINITY;
    while iterations < max_iterations {
        let (d, j) = e.linearize(pts);
        let Some(delta) = solve_least_squares(j, -d) else {
            break;
        };
        let step = delta.amax();
        if !(step < 0.9 * last) {
            break;
        }
        let trial = e.updated(delta.as_slice());
        if !trial.is_finite() {
            break;
        }
        iterations += 1;
        e = trial;
        last = step;
        if step <= 1e-16 {
            break;
        }
    }
    (e, iterations)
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
