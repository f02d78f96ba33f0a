//! The linear least-squares problems of one symmetric update, over 𝓜0.
//!
//! With the foot points fixed, both linearizations are linear in the coordinates m of the step
//! m̂ = Σ m_j η̂_j ∈ 𝓜0:
//! - TSL (paper eq. 5-7): the 3n rows g⁻¹y_i − x_i ≈ η̂(m) x_i (the lever is the foot point x_i,
//!   as eq. 5 linearizes (I + m̂) x_i);
//! - FSL (paper eq. 8-10): the n rows ⟨g⁻¹y_i − x_i, n_i⟩ ≈ ⟨η̂(m) g⁻¹y_i, n_i⟩ (the lever is
//!   the transformed point, as eq. 8 linearizes (I − m̂) g⁻¹y_i).
//!
//! The rows are formed in *centered and scaled* coordinates: a twist (v, ω) about the model
//! origin is written about the weighted centroid c of the transformed points g⁻¹y_i, as
//! (v + ω × c, ρ ω) with ρ the weighted root-mean-square distance of those points from c, and the
//! 𝓜0 basis is orthonormalized there. The coordinates m are those of this orthonormal basis, so
//! ‖m‖² = ‖v + ω × c‖² + ρ²‖ω‖², a length: it bounds the root-mean-square displacement of the
//! points by the motion, to first order (Σ w_i ‖v_c + ω × (y_i − c)‖² / Σ w_i ≤ ‖m‖², the cross
//! terms vanishing about the centroid). The system is solved by Householder QR of the weighted rows
//! followed by the SVD of the r×r triangular factor (no normal equations), which gives the
//! singular values for the rank decision and for the ball-constrained problem (paper eq. 15,
//! Golub and Van Loan §12.1.1): minimize ‖A m − b‖ subject to ‖m‖ ≤ α. Its solution is
//! m(μ) = V (Σ² + μI)⁻¹ Σ Uᵀb with μ = 0 when the unconstrained minimizer lies in the ball, and
//! otherwise μ > 0 the root of the secular equation ‖m(μ)‖ = α, found by Newton's method on
//! 1/‖m(μ)‖ − 1/α (nearly linear in μ) safeguarded by bisection.

use lie::Twist;
use localize::linear::CenteredBasis;
use localize::Correspondences;
use nalgebra::{DMatrix, DVector, Vector3};

/// Which linearization the rows come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Linearization {
    /// Point to point, lever x_i (TSL, paper eq. 5-7).
    PointToPoint,
    /// Point to tangent plane, lever g⁻¹y_i (FSL, paper eq. 8-10; thesis eq. 4.14-4.16).
    PointToPlane,
}

/// The weighted rows A m ≈ b of one update over the span of a set of twists.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    /// Orthonormal basis of the subspace in centered, scaled coordinates.
    basis: CenteredBasis,
    a: DMatrix<f64>,
    b: DVector<f64>,
}

/// The solution of a reduced least-squares problem.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedStep {
    /// The step as a twist about the model origin.
    pub twist: Twist<f64>,
    /// Its coordinates m in the orthonormal centered basis (‖m‖ is a length).
    pub coordinates: DVector<f64>,
    /// The Lagrange multiplier μ of the ball constraint (0 when it is inactive).
    pub multiplier: f64,
    /// The number of singular values kept (the rest are below the rank tolerance).
    pub rank: usize,
}

impl ReducedSystem {
    /// The rows of `linearization` for the correspondences, over the span of `subspace` (twists
    /// about the model origin; they need not be orthonormal, and a dependent one is dropped).
    pub fn new(
        c: &Correspondences<'_>,
        subspace: &[Twist<f64>],
        linearization: Linearization,
    ) -> Self {
        let center = c.centroid(c.transformed);
        let length = rms_radius(c, &center).unwrap_or(c.length_scale);
        let basis = CenteredBasis::new(subspace, center, length);
        let r = basis.dim();
        let per_point = match linearization {
            Linearization::PointToPoint => 3,
            Linearization::PointToPlane => 1,
        };
        let rows = per_point * c.transformed.len();
        let mut a = DMatrix::<f64>::zeros(rows, r);
        let mut b = DVector::<f64>::zeros(rows);
        for (i, (((y, x), n), w)) in c
            .transformed
            .iter()
            .zip(c.feet)
            .zip(c.normals)
            .zip(c.weights)
            .enumerate()
        {
            let sw = w.sqrt();
            match linearization {
                Linearization::PointToPoint => {
                    let d = y - x;
                    for k in 0..3 {
                        b[3 * i + k] = sw * d[k];
                    }
                    for j in 0..r {
                        let u = basis.velocity(j, x);
                        for k in 0..3 {
                            a[(3 * i + k, j)] = sw * u[k];
                        }
                    }
                }
                Linearization::PointToPlane => {
                    b[i] = sw * n.dot(&(y - x));
                    for j in 0..r {
                        a[(i, j)] = sw * n.dot(&basis.velocity(j, y));
                    }
                }
            }
        }
        Self { basis, a, b }
    }

    /// The dimension r of the subspace.
    pub fn dim(&self) -> usize {
        self.basis.dim()
    }

    /// ρ, the length that scales rotations in the coordinates (see the module docs).
    pub fn scale(&self) -> f64 {
        self.basis.scale()
    }

    /// ‖b‖²: the linearized objective at m = 0.
    #[cfg(test)]
    pub fn residual_norm_squared(&self) -> f64 {
        self.b.norm_squared()
    }

    /// ‖A m − b‖² for coordinates m.
    #[cfg(test)]
    pub fn linearized_objective(&self, m: &DVector<f64>) -> f64 {
        (&self.a * m - &self.b).norm_squared()
    }

    /// The twist (about the model origin) with coordinates m.
    pub fn twist(&self, m: &DVector<f64>) -> Twist<f64> {
        self.basis.twist(m.as_slice())
    }

    /// The minimum-norm least-squares step with ‖m‖ ≤ `radius` (`None`: unconstrained). Singular
    /// values below `rank_tolerance`·σ_max are treated as zero.
    pub fn solve(&self, radius: Option<f64>, rank_tolerance: f64) -> ReducedStep {
        let r = self.dim();
        let zero = || ReducedStep {
            twist: Twist::zero(),
            coordinates: DVector::zeros(r),
            multiplier: 0.0,
            rank: 0,
        };
        if r == 0 || self.a.nrows() == 0 {
            return zero();
        }
        // Reduce to an r×r (or smaller) problem by QR, then SVD.
        let (m_small, c_small) = if self.a.nrows() > r {
            let qr = self.a.clone().qr();
            let mut qtb = self.b.clone();
            qr.q_tr_mul(&mut qtb);
            (qr.r(), qtb.rows(0, r).into_owned())
        } else {
            (self.a.clone(), self.b.clone())
        };
        if !m_small.iter().chain(c_small.iter()).all(|x| x.is_finite()) {
            return zero();
        }
        let Some(svd) =
            m_small.try_svd(true, true, 5.0 * f64::EPSILON, localize::linear::MAX_SWEEPS)
        else {
            return zero();
        };
        let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
            return zero();
        };
        let sigma = &svd.singular_values;
        let smax = sigma.iter().fold(0.0f64, |a, s| a.max(*s));
        if !(smax > 0.0) || !smax.is_finite() {
            return zero();
        }
        let z = u.transpose() * c_small;
        let kept: Vec<usize> = (0..sigma.len())
            .filter(|&i| sigma[i] > rank_tolerance * smax)
            .collect();
        let coords = |mu: f64| -> DVector<f64> {
            let mut m = DVector::zeros(r);
            for &i in &kept {
                let s = sigma[i];
                m.axpy(s * z[i] / (s * s + mu), &vt.row(i).transpose(), 1.0);
            }
            m
        };
        let mut mu = 0.0;
        let mut m = coords(0.0);
        if let Some(alpha) = radius {
            if m.norm() > alpha {
                mu = secular_root(alpha, &kept, sigma.as_slice(), z.as_slice());
                m = coords(mu);
            }
        }
        ReducedStep {
            twist: self.twist(&m),
            coordinates: m,
            multiplier: mu,
            rank: kept.len(),
        }
    }
}

/// ρ: the weighted root-mean-square distance of the transformed points from their centroid,
/// `None` when the points coincide.
fn rms_radius(c: &Correspondences<'_>, center: &Vector3<f64>) -> Option<f64> {
    let w = c.total_weight();
    let s: f64 = c
        .transformed
        .iter()
        .zip(c.weights)
        .map(|(y, wi)| wi * (y - center).norm_squared())
        .sum();
    let rho = (s / w).sqrt();
    (rho.is_finite() && rho > 1e-9 * c.length_scale).then_some(rho)
}

/// The μ > 0 with ‖m(μ)‖ = α, ‖m(μ)‖² = Σ (σ_i z_i / (σ_i² + μ))², given ‖m(0)‖ > α.
fn secular_root(alpha: f64, kept: &[usize], sigma: &[f64], z: &[f64]) -> f64 {
    let norm_and_derivative = |mu: f64| -> (f64, f64) {
        let mut n2 = 0.0;
        let mut dn2 = 0.0;
        for &i in kept {
            let s = sigma[i];
            let d = s * s + mu;
            let t = s * z[i] / d;
            n2 += t * t;
            dn2 -= 2.0 * t * t / d;
        }
        (n2.sqrt(), dn2)
    };
    // ‖m(μ)‖ ≤ ‖Σz‖/μ, so the root lies below ‖Σz‖/α.
    let sz = kept
        .iter()
        .map(|&i| (sigma[i] * z[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let (mut lo, mut hi) = (0.0, sz / alpha);
    let mut mu = 0.0;
    for _ in 0..100 {
        let (n, dn2) = norm_and_derivative(mu);
        if (n - alpha).abs() <= 1e-14 * alpha {
            break;
        }
        if n > alpha {
            lo = mu;
        } else {
            hi = mu;
        }
        // Newton on ψ(μ) = 1/‖m‖ − 1/α: ψ' = −(d‖m‖²/dμ)/(2‖m‖³).
        let psi = 1.0 / n - 1.0 / alpha;
        let dpsi = -dn2 / (2.0 * n * n * n);
        let mut next = mu - psi / dpsi;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - mu).abs() <= 1e-16 * mu.max(f64::MIN_POSITIVE) {
            mu = next;
            break;
        }
        mu = next;
    }
    mu
}

#[cfg(test)]
mod tests;
