//! Coordinates on the homogeneous space SE(3)/G0 (thesis §4.2, eq. 4.6-4.9), equivalence modulo
//! G0 and a distance between cosets.
//!
//! Two poses are equivalent, g1 ~ g2, when g1⁻¹g2 ∈ G0: they place a symmetric feature
//! identically. Locally every g splits as g = exp(m̂)·exp(λ̂) with m ∈ 𝓜0, λ ∈ 𝒢0 (eq. 4.8), and
//! the coordinates (m_1, …, m_r) of m in a basis of 𝓜0 do not depend on the representative of
//! gG0 (eq. 4.9).
//!
//! The distance between cosets is the smallest pose error between their representatives,
//! d(g1G0, g2G0) = min over a ∈ g1G0, b ∈ g2G0 of ‖(p, L·ω)‖ for a⁻¹b = (exp(ω̂), p): the rotation
//! angle and the translation of the relative motion of the closest pair, combined with the
//! characteristic length L of the subalgebra's metric. It is independent of the representatives
//! and symmetric. It is computed by Gauss-Newton with a few starting points (including rotations
//! by 2π/3 about each rotational symmetry direction), so it is a local minimization; with
//! exactly-equivalent inputs it reaches zero to rounding.

use crate::error::{to_f64, Error, Result};
use crate::jacobian::{se3_right, se3_right_inverse};
use crate::scalar::{lit, Real};
use crate::se3::SE3;
use crate::subalgebra::Subalgebra;
use crate::twist::Twist;
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

/// The coset space SE(3)/G0 with a chosen complement 𝓜0.
#[derive(Debug, Clone, PartialEq)]
pub struct CosetSpace<T: Real> {
    g0: Subalgebra<T>,
    m0: Subalgebra<T>,
    /// Columns: scaled basis of 𝓜0 followed by that of 𝒢0.
    frame_inverse: Matrix6<T>,
}

/// The result of [`CosetSpace::distance`]: the relative motion between the closest
/// representatives.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosetDistance<T: Real> {
    /// Rotation angle of the relative motion, radians.
    pub rotation: T,
    /// Translation of the relative motion, length units.
    pub translation: T,
    /// ‖(p, L·θ)‖, length units.
    pub combined: T,
    /// The representative of the first coset that attains it.
    pub first: SE3<T>,
    /// The representative of the second coset that attains it.
    pub second: SE3<T>,
}

fn scaled<T: Real>(xi: &Twist<T>, l: T) -> Vector6<T> {
    let x = xi.to_vector();
    Vector6::new(x[0], x[1], x[2], l * x[3], l * x[4], l * x[5])
}

fn pose_residual<T: Real>(h: &SE3<T>, l: T) -> Vector6<T> {
    let p = h.translation();
    let w = h.rotation().log() * l;
    Vector6::new(p.x, p.y, p.z, w.x, w.y, w.z)
}

/// The 6×6 matrix whose columns are the scaled bases of 𝓜0 then 𝒢0.
fn frame<T: Real>(g0: &Subalgebra<T>, m0: &Subalgebra<T>) -> Matrix6<T> {
    let l = g0.length_scale();
    let cols: Vec<Vector6<T>> = m0
        .basis()
        .iter()
        .chain(g0.basis().iter())
        .map(|b| scaled(b, l))
        .collect();
    Matrix6::from_columns(&cols)
}

impl<T: Real> CosetSpace<T> {
    /// SE(3)/G0 with the metric-orthogonal complement 𝓜0 = 𝒢0^⊥.
    pub fn new(g0: Subalgebra<T>) -> Self {
        let m0 = g0.complement();
        // Both bases are orthonormal in the scaled coordinates and mutually orthogonal, so the
        // frame is an orthogonal matrix and its inverse is its transpose.
        let frame_inverse = frame(&g0, &m0).transpose();
        Self {
            g0,
            m0,
            frame_inverse,
        }
    }

    /// SE(3)/G0 with the reductive complement of [`Subalgebra::reductive_complement`] about the
    /// point nearest `near` (falling back to the metric-orthogonal complement of [`Self::new`]
    /// when there is none).
    pub fn reductive(g0: Subalgebra<T>, near: &Vector3<T>) -> Self {
        match g0.reductive_complement(near) {
            Some(m0) => Self::with_complement(g0.clone(), m0).unwrap_or_else(|_| Self::new(g0)),
            None => Self::new(g0),
        }
    }

    /// SE(3)/G0 with a given complement; errors unless 𝓜0 ⊕ 𝒢0 = se(3).
    pub fn with_complement(g0: Subalgebra<T>, m0: Subalgebra<T>) -> Result<Self> {
        let m0 = m0.with_length_scale(g0.length_scale())?;
        let err = Error::NotComplementary {
            m0: m0.dim(),
            g0: g0.dim(),
        };
        if m0.dim() + g0.dim() != 6 {
            return Err(err);
        }
        let frame = frame(&g0, &m0);
        let Some(svd) = frame.try_svd(
            false,
            false,
            T::default_epsilon() * nalgebra::convert(5.0),
            crate::scalar::MAX_SWEEPS,
        ) else {
            return Err(err);
        };
        let smin = svd.singular_values.min();
        if !smin.is_finite() || smin <= g0.tolerance() {
            return Err(err);
        }
        let frame_inverse = frame.try_inverse().ok_or(err)?;
        Ok(Self {
            g0,
            m0,
            frame_inverse,
        })
    }

    /// 𝒢0.
    pub fn g0(&self) -> &Subalgebra<T> {
        &self.g0
    }

    /// 𝓜0.
    pub fn m0(&self) -> &Subalgebra<T> {
        &self.m0
    }

    /// dim SE(3)/G0 = 6 − dim 𝒢0.
    pub fn dim(&self) -> usize {
        self.m0.dim()
    }

    /// Coefficients of ξ in the frame [𝓜0 basis | 𝒢0 basis].
    fn frame_coefficients(&self, xi: &Twist<T>) -> Vector6<T> {
        self.frame_inverse * scaled(xi, self.g0.length_scale())
    }

    /// Splits a twist along the direct sum: ξ = m + λ with m ∈ 𝓜0, λ ∈ 𝒢0.
    pub fn decompose(&self, xi: &Twist<T>) -> (Twist<T>, Twist<T>) {
        let c = self.frame_coefficients(xi);
        let r = self.dim();
        let m = self.m0.from_coordinates(&c.as_slice()[..r]);
        let lambda = self.g0.from_coordinates(&c.as_slice()[r..]);
        (m, lambda)
    }

    /// g = exp(m̂)·exp(λ̂) with m ∈ 𝓜0, λ ∈ 𝒢0 (thesis eq. 4.8), by Newton's method on λ
    /// starting from λ = 0. The split exists near the identity coset; far from it Newton may
    /// fail, which is reported as [`Error::NoConvergence`].
    pub fn split(&self, g: &SE3<T>) -> Result<(Twist<T>, Twist<T>)> {
        let r = self.dim();
        let k = self.g0.dim();
        if k == 0 {
            return Ok((g.log(), Twist::zero()));
        }
        let l = self.g0.length_scale();
        let gb = self.g0.basis();
        let mut c = DVector::<T>::zeros(k);
        let tol = lit::<T>(100.0) * T::default_epsilon();
        let mut last = T::zero();
        for _ in 0..60 {
            let lambda = self.g0.from_coordinates(c.as_slice());
            let zeta = (*g * SE3::exp(&(-lambda))).log();
            let coeff = self.frame_coefficients(&zeta);
            let f = DVector::from_iterator(k, coeff.iter().skip(r).copied());
            last = f.norm();
            let scale = T::one() + scaled(&zeta, l).norm();
            if last <= tol * scale {
                let (m, _) = self.decompose(&zeta);
                return Ok((m, lambda));
            }
            // dζ/dc = −J_r(ζ)⁻¹ J_r(−λ) G.
            let jz = se3_right_inverse(&zeta) * se3_right(&(-lambda));
            let mut jac = DMatrix::<T>::zeros(k, k);
            for (j, b) in gb.iter().enumerate() {
                let col = -(jz * b.to_vector());
                let coeff = self.frame_coefficients(&Twist::from_vector(&col));
                for i in 0..k {
                    jac[(i, j)] = coeff[r + i];
                }
            }
            let Some(step) = jac.lu().solve(&f) else {
                break;
            };
            c -= step;
            if !c.iter().all(|x| x.is_finite()) {
                break;
            }
        }
        Err(Error::NoConvergence {
            what: "coset split g = exp(m)exp(λ)",
            iterations: 60,
            residual: to_f64(last),
            hint:
                "the pose is far from the identity coset; split g0⁻¹g relative to a nearby pose g0",
        })
    }

    /// The coordinates (m_1, …, m_r) of gG0 in the orthonormal basis of 𝓜0 (thesis eq. 4.9).
    pub fn coordinates(&self, g: &SE3<T>) -> Result<DVector<T>> {
        let (m, _) = self.split(g)?;
        Ok(self.m0.coordinates(&m))
    }

    /// The representative exp(m̂) of the coset with coordinates `m` (eq. 4.9 inverted).
    pub fn from_coordinates(&self, m: &[T]) -> SE3<T> {
        SE3::exp(&self.m0.from_coordinates(m))
    }

    /// True when g1⁻¹g2 ∈ G0 within `tolerance` (length units; a rotation counts as L·θ).
    pub fn equivalent(&self, g1: &SE3<T>, g2: &SE3<T>, tolerance: T) -> bool {
        let k = g1.inverse() * *g2;
        let (_, value) = self.minimize(&k, false);
        value <= tolerance
    }

    /// The distance between the cosets g1G0 and g2G0 (see the module docs).
    pub fn distance(&self, g1: &SE3<T>, g2: &SE3<T>) -> CosetDistance<T> {
        let k = g1.inverse() * *g2;
        let (c, _) = self.minimize(&k, true);
        let n = self.g0.dim();
        let a = *g1 * SE3::exp(&self.g0.from_coordinates(&c.as_slice()[..n]));
        let b = *g2 * SE3::exp(&self.g0.from_coordinates(&c.as_slice()[n..]));
        let rel = a.inverse() * b;
        let theta = rel.rotation().angle();
        let p = rel.translation().norm();
        let l = self.g0.length_scale();
        CosetDistance {
            rotation: theta,
            translation: p,
            combined: (p * p + l * l * theta * theta).sqrt(),
            first: a,
            second: b,
        }
    }

    /// Minimizes ‖r(exp(−λ1) k exp(λ2))‖ over λ2 (and λ1 when `two_sided`), λ ∈ 𝒢0.
    fn minimize(&self, k: &SE3<T>, two_sided: bool) -> (DVector<T>, T) {
        let n = self.g0.dim();
        let l = self.g0.length_scale();
        let np = if two_sided { 2 * n } else { n };
        let eval = |c: &DVector<T>| -> Vector6<T> {
            let (c1, c2) = if two_sided {
                (&c.as_slice()[..n], &c.as_slice()[n..])
            } else {
                (&[][..], c.as_slice())
            };
            let left = if two_sided {
                SE3::exp(&(-self.g0.from_coordinates(c1)))
            } else {
                SE3::identity()
            };
            pose_residual(&(left * *k * SE3::exp(&self.g0.from_coordinates(c2))), l)
        };
        if n == 0 {
            let c = DVector::zeros(0);
            let v = eval(&c).norm();
            return (c, v);
        }
        // Starting points: λ2 = 0, λ2 = −P_𝒢0 log k, and rotations by 2π/3, 4π/3 about each
        // basis direction that rotates.
        let proj = self.g0.coordinates(&(-k.log()));
        let mut seeds: Vec<DVector<T>> = Vec::new();
        let pad = |c2: &DVector<T>| -> DVector<T> {
            let mut s = DVector::zeros(np);
            s.rows_mut(np - n, n).copy_from(c2);
            s
        };
        seeds.push(DVector::zeros(np));
        seeds.push(pad(&proj));
        for (i, b) in self.g0.basis().iter().enumerate() {
            let w = b.omega.norm();
            if w > T::default_epsilon() {
                for j in 1..3 {
                    let mut c2 = proj.clone();
                    c2[i] += lit::<T>(2.0 * core::f64::consts::PI / 3.0 * j as f64) / w;
                    seeds.push(pad(&c2));
                }
            }
        }
        let mut best: Option<(DVector<T>, T)> = None;
        for seed in seeds {
            let (c, v) = gauss_newton(&eval, seed, l);
            if best.as_ref().is_none_or(|b| v < b.1) {
                best = Some((c, v));
            }
        }
        best.unwrap_or_else(|| (DVector::zeros(np), eval(&DVector::zeros(np)).norm()))
    }
}

/// Gauss-Newton with a central-difference Jacobian, a truncated-SVD step (rank-deficient
/// directions are left alone) and backtracking.
fn gauss_newton<T: Real>(
    eval: &dyn Fn(&DVector<T>) -> Vector6<T>,
    mut c: DVector<T>,
    l: T,
) -> (DVector<T>, T) {
    let np = c.len();
    let h = T::default_epsilon().cbrt() * l;
    let mut r = eval(&c);
    let mut f = r.norm();
    for _ in 0..100 {
        let mut jac = DMatrix::<T>::zeros(6, np);
        for j in 0..np {
            let mut cp = c.clone();
            let mut cm = c.clone();
            cp[j] += h;
            cm[j] -= h;
            let d = (eval(&cp) - eval(&cm)) / (h + h);
            jac.column_mut(j).copy_from(&d);
        }
        let Some(svd) = jac.try_svd(
            true,
            true,
            T::default_epsilon() * nalgebra::convert(5.0),
            crate::scalar::MAX_SWEEPS,
        ) else {
            break;
        };
        let smax = svd.singular_values.max();
        let eps = smax * lit::<T>(1e-10);
        let Ok(step) = svd.solve(&DVector::from_column_slice(r.as_slice()), eps) else {
            break;
        };
        let mut t = T::one();
        let mut improved = false;
        for _ in 0..40 {
            let trial = &c - &step * t;
            let rt = eval(&trial);
            let ft = rt.norm();
            if ft < f {
                c = trial;
                r = rt;
                let gain = f - ft;
                f = ft;
                improved = gain > lit::<T>(10.0) * T::default_epsilon() * (T::one() + f);
                break;
            }
            t *= lit::<T>(0.5);
        }
        if !improved || f == T::zero() {
            break;
        }
    }
    (c, f)
}
