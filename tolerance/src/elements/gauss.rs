//! Gaussian (orthogonal least-squares) fits: Levenberg–Marquardt on the exact geometric
//! residuals in centered and scaled coordinates. Each iteration makes one pass over the points
//! accumulating the sum of squares, JᵀJ and Jᵀd (no m × k matrix). When the column-scaled JᵀJ
//! has a condition number up to 10¹⁰ (κ(J) ≤ 10⁵: whole features and most partial ones) the
//! damped step comes from its Cholesky factor; otherwise — a 10° arc, a short cone patch —
//! from Householder QR of J itself, since forming JᵀJ squares the condition number. Either
//! way the iteration converges to the same stationary point (the solve's error scales with the
//! step, which vanishes); only its contraction needs κ(JᵀJ)·ε ≪ 1, which the switch keeps.

use super::element::Element;
use localize::ConvergedBy;
use nalgebra::{DMatrix, DVector, Vector3};

/// How a Gauss–Newton run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Run {
    pub(crate) element: Element,
    pub(crate) sum_of_squares: f64,
    pub(crate) iterations: usize,
    /// Which test ended a converged run (none: the iteration limit or no finite step).
    pub(crate) converged: Option<ConvergedBy>,
}

/// A linearization reduced by one QR: J = QR and c = the first k entries of Qᵀ(−d). For any
/// damping λ the step solves min ‖Rδ − c‖² + λ‖Dδ‖² (D = diag of J's column norms, which are
/// R's), a 2k × k problem: rejected trial steps cost no second pass over the m rows.
struct Reduced {
    r: DMatrix<f64>,
    c: DVector<f64>,
}

impl Reduced {
    fn new(j: DMatrix<f64>, d: &DVector<f64>) -> Option<Self> {
        let k = j.ncols();
        if j.nrows() < k || !j.iter().chain(d.iter()).all(|x| x.is_finite()) {
            return None;
        }
        let qr = j.qr();
        let mut b = -d;
        qr.q_tr_mul(&mut b);
        Some(Self {
            r: qr.r().rows(0, k).into_owned(),
            c: b.rows(0, k).into_owned(),
        })
    }

    /// The step for damping λ (0: the Gauss–Newton step).
    fn step(&self, lambda: f64) -> Option<DVector<f64>> {
        let k = self.r.ncols();
        if lambda == 0.0 {
            let scale = self.r.diagonal().amax();
            if self.r.diagonal().iter().any(|x| !(x.abs() > 1e-13 * scale)) {
                return None;
            }
            return self.r.solve_upper_triangular(&self.c);
        }
        let mut a = DMatrix::zeros(2 * k, k);
        a.view_mut((0, 0), (k, k)).copy_from(&self.r);
        for col in 0..k {
            a[(k + col, col)] = lambda.sqrt() * self.r.column(col).norm().max(1e-12);
        }
        let mut b = DVector::zeros(2 * k);
        b.rows_mut(0, k).copy_from(&self.c);
        solve_least_squares(a, b)
    }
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

/// The largest condition number of the column-scaled JᵀJ for which the step comes from its
/// Cholesky factor (κ(J) ≤ 10⁵); beyond it, QR of J.
const CHOLESKY_CONDITION: f64 = 1e10;

/// Σd², JᵀJ (lower triangle) and Jᵀd over the points, for K local parameters (a constant, so
/// that the loops unroll).
fn accumulate<const K: usize>(e: &Element, pts: &[Vector3<f64>]) -> (f64, [[f64; 7]; 7], [f64; 7]) {
    let mut a = [[0.0f64; 7]; 7];
    let mut g = [0.0f64; 7];
    let mut ss = 0.0;
    let rows = e.rows();
    for x in pts {
        let (d, row) = rows.row(x);
        ss += d * d;
        for i in 0..K {
            g[i] += row[i] * d;
            for j in 0..=i {
                a[i][j] += row[i] * row[j];
            }
        }
    }
    (ss, a, g)
}

/// The system at an element, from one pass over the points: the sum of squares, JᵀJ, Jᵀd and
/// whether JᵀJ is well enough conditioned for Cholesky.
struct Local {
    ss: f64,
    a: DMatrix<f64>,
    g: DVector<f64>,
    well: bool,
}

impl Local {
    fn new(e: &Element, pts: &[Vector3<f64>]) -> Self {
        let k = e.local_dof();
        let (ss, a, g) = match k {
            2 => accumulate::<2>(e, pts),
            3 => accumulate::<3>(e, pts),
            4 => accumulate::<4>(e, pts),
            5 => accumulate::<5>(e, pts),
            6 => accumulate::<6>(e, pts),
            _ => accumulate::<7>(e, pts),
        };
        let a = DMatrix::from_fn(k, k, |i, j| if j <= i { a[i][j] } else { a[j][i] });
        let g = DVector::from_fn(k, |i, _| g[i]);
        let well = Self::condition(&a) <= CHOLESKY_CONDITION;
        Self { ss, a, g, well }
    }

    /// The condition number of D⁻¹AD⁻¹ (D = √diag A: Cholesky's accuracy does not depend on
    /// the columns' scales), or ∞.
    fn condition(a: &DMatrix<f64>) -> f64 {
        let d: Vec<f64> = a.diagonal().iter().map(|x| x.sqrt()).collect();
        if d.iter().any(|x| !(*x > 0.0) || !x.is_finite()) {
            return f64::INFINITY;
        }
        let scaled = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] / (d[i] * d[j]));
        match scaled.try_symmetric_eigen(f64::EPSILON, lie::MAX_SWEEPS) {
            Some(e) => {
                let (lo, hi) = (e.eigenvalues.min(), e.eigenvalues.max());
                if lo > 0.0 {
                    hi / lo
                } else {
                    f64::INFINITY
                }
            }
            None => f64::INFINITY,
        }
    }

    /// The damped step (λ = 0: Gauss–Newton): (JᵀJ + λ diag JᵀJ) δ = −Jᵀd by Cholesky when
    /// well conditioned, else by QR of the damped J (built on first use into `qr`).
    fn step(
        &self,
        e: &Element,
        pts: &[Vector3<f64>],
        lambda: f64,
        qr: &mut Option<Option<Reduced>>,
    ) -> Option<DVector<f64>> {
        if self.well {
            let mut m = self.a.clone();
            for i in 0..m.nrows() {
                m[(i, i)] += lambda * self.a[(i, i)].max(1e-24);
            }
            let x = m.cholesky()?.solve(&(-&self.g));
            return x.iter().all(|v| v.is_finite()).then_some(x);
        }
        qr.get_or_insert_with(|| {
            let (d, j) = e.linearize(pts);
            Reduced::new(j, &d)
        })
        .as_ref()?
        .step(lambda)
    }
}

/// Levenberg–Marquardt from `start` on the (normalized) points: per iteration one pass for
/// the system ([`Local`]), then damped trial steps until one lowers the sum of squares (each
/// trial's pass gives the next system).
pub(crate) fn gauss_newton(start: Element, pts: &[Vector3<f64>], max_iterations: usize) -> Run {
    let mut e = start;
    let mut local = Local::new(&e, pts);
    let mut f = local.ss;
    let mut lambda = 1e-4;
    let mut iterations = 0;
    let mut converged = None;
    'outer: while iterations < max_iterations && f.is_finite() {
        iterations += 1;
        let mut qr = None;
        loop {
            let trial = local
                .step(&e, pts, lambda, &mut qr)
                .map(|delta| (e.updated(delta.as_slice()), delta.amax()))
                .filter(|(t, _)| t.is_finite());
            let Some((trial, step)) = trial else {
                lambda *= 10.0;
                if lambda > 1e12 {
                    break 'outer;
                }
                continue;
            };
            if step <= 1e-14 {
                // A step at the rounding level of the (normalized) parameters: the sum cannot
                // judge it; the polish takes it.
                converged = Some(ConvergedBy::StepSize);
                break 'outer;
            }
            let next = Local::new(&trial, pts);
            if next.ss <= f {
                let decrease = f - next.ss;
                e = trial;
                f = next.ss;
                local = next;
                lambda = (lambda / 10.0).max(1e-15);
                if decrease <= 1e-30 + 1e-15 * f {
                    converged = Some(ConvergedBy::RelativeDecrease);
                    break 'outer;
                }
                break;
            }
            lambda *= 10.0;
            if lambda > 1e12 {
                // No damped step lowers the sum: a minimum to rounding.
                converged = Some(ConvergedBy::Stationary);
                break 'outer;
            }
        }
    }
    if converged.is_some() {
        // Near the minimum the sum changes by rounding only while an ill-conditioned valley's
        // parameters may still be 1e-8 off, and a damped step is short because of λ: finish
        // with undamped steps.
        (e, iterations) = polish(e, local, pts, iterations, max_iterations);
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
    mut local: Local,
    pts: &[Vector3<f64>],
    mut iterations: usize,
    max_iterations: usize,
) -> (Element, usize) {
    let mut last = f64::INFINITY;
    while iterations < max_iterations {
        let Some(delta) = local.step(&e, pts, 0.0, &mut None) else {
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
        local = Local::new(&e, pts);
    }
    (e, iterations)
}

/// The covariance of the local parameters, σ̂²(JᵀJ)⁻¹ with σ̂² = Σd²/(m − k): from the
/// Cholesky factor of JᵀJ when it is well conditioned (one pass, no m × k matrix), else from the
/// QR of J (R⁻¹R⁻ᵀ); `None` when J is rank deficient or there is no degree of freedom left.
pub(crate) fn covariance(e: &Element, pts: &[Vector3<f64>]) -> Option<DMatrix<f64>> {
    let k = e.local_dof();
    let m = pts.len();
    if m <= k {
        return None;
    }
    let local = Local::new(e, pts);
    let sigma2 = local.ss / (m - k) as f64;
    let inverse = if local.well {
        local.a.cholesky()?.inverse()
    } else {
        let (_, j) = e.linearize(pts);
        let r = j.qr().r();
        let rinv = r.view((0, 0), (k, k)).into_owned().try_inverse()?;
        &rinv * rinv.transpose()
    };
    let cov = inverse * sigma2;
    cov.iter().all(|x| x.is_finite()).then_some(cov)
}
