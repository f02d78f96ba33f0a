//! The error bounds of a localization result: the F-test bounds of thesis §3.3 and the
//! linearized covariance region.

use crate::error::{Error, Result};
use crate::quantiles::f_critical;
use lie::{CosetSpace, Subalgebra, SE3};
use localize::linear::CenteredBasis;
use localize::Problem;
use nalgebra::{DMatrix, Matrix3, Matrix6, SymmetricEigen, Vector3};

/// Error bounds in the form of thesis Prop. 3.3.1-3.3.2.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bounds {
    /// Bound of the translation error (mm or model units); infinite when some determined
    /// translation is not constrained at all.
    pub translation_bound: f64,
    /// Bound of the rotation error, radians; infinite likewise. (Serialized in degrees as
    /// `rotation_bound_deg`, the key `cas` prints.)
    #[cfg_attr(
        feature = "serde",
        serde(rename = "rotation_bound_deg", with = "crate::serde_degrees")
    )]
    pub rotation_bound: f64,
    /// The direction of the largest possible translation error (machine frame, unit).
    pub worst_translation_direction: Vector3<f64>,
    /// The axis of the largest possible rotation error (machine frame, unit).
    pub worst_rotation_axis: Vector3<f64>,
}

/// The linearized covariance region.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CovarianceRegion {
    /// The bounds at the requested confidence (serialized inline, beside σ̂ and the matrix).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub bounds: Bounds,
    /// σ̂ = (E*/(n − r))^½, the estimated noise along the normals.
    pub sigma: f64,
    /// Covariance of (δp, δθ): the displacement of the model origin and the rotation vector of
    /// the error, both in the machine frame (mm², mm·rad, rad²). Serialized as 6 rows.
    #[cfg_attr(feature = "serde", serde(with = "rows6"))]
    pub matrix: Matrix6<f64>,
}

/// The reliability of a localization result.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reliability {
    /// The confidence 1 − ε.
    pub confidence: f64,
    /// Degrees of freedom n − r.
    pub dof: usize,
    /// r = dim 𝓜0, the motions the points determine (6 for a regular problem).
    pub determined: usize,
    /// E*: the weighted sum of squared signed distances at the pose.
    pub residual: f64,
    /// True when G0 ≠ {I} or the fit was constrained ([`reliability_in`]): the bounds cover the
    /// determined free directions only (motions along G0 and locked motions are not errors).
    pub determined_only: bool,
    /// The thesis's F-test bounds (Prop. 3.3.1-3.3.2).
    pub f_test: Bounds,
    /// The linearized covariance region.
    pub covariance: CovarianceRegion,
}

/// Orthonormal basis (columns) of the orthogonal complement of `span` in R³.
fn complement3(span: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let mut q: Vec<Vector3<f64>> = Vec::new();
    for s in span {
        let mut x = *s;
        for e in &q {
            x -= e * e.dot(&x);
        }
        if x.norm() > 1e-9 {
            q.push(x.normalize());
        }
    }
    let mut out = Vec::new();
    for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
        let mut x = e;
        for b in q.iter().chain(out.iter()) {
            x -= b * b.dot(&x);
        }
        if x.norm() > 1e-6 {
            out.push(x.normalize());
        }
    }
    out
}

/// The smallest eigenvalue of QᵀJQ and its eigenvector Q·v (None for an empty Q).
fn smallest_in(j: &Matrix3<f64>, q: &[Vector3<f64>]) -> Option<(f64, Vector3<f64>)> {
    if q.is_empty() {
        return None;
    }
    let k = q.len();
    let m = DMatrix::from_fn(k, k, |a, b| q[a].dot(&(j * q[b])));
    let e = m.try_symmetric_eigen(f64::EPSILON, lie::MAX_SWEEPS)?;
    let (i, lam) = e
        .eigenvalues
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let v = e.eigenvectors.column(i);
    let dir = q
        .iter()
        .zip(v.iter())
        .fold(Vector3::zeros(), |acc, (qi, vi)| acc + qi * *vi);
    Some((lam, dir.normalize()))
}

/// The reliability of `pose` as the localization of the problem's points, with 𝒢0 the motions
/// the faces leave free ({0} for a regular problem; usually `problem.symmetry()`), at
/// confidence 1 − ε (e.g. 0.99).
///
/// **F-test (thesis §3.3, exactly as stated):** E* = Σ w_i d_i², J_p = Σ w_i n_i n_iᵀ,
/// J_r = Σ w_i (n_i × q_i)(n_i × q_i)ᵀ with q_i = g⁻¹y_i (the thesis prints q_i = R_aᵀy_i, which
/// omits the translation: the rotation error acts on the points in the model frame), l = n − r,
/// F = F_ε(l, l), and d ≤ ((F − 1)E*/λ_p)^½, θ ≤ ((F − 1)E*/λ_r)^½ with λ the smallest
/// eigenvalues (over the translations and rotation axes that G0 does not contain).
///
/// **Covariance:** the n × r Jacobian J of the signed distances with respect to the coordinates
/// m of 𝓜0 (written about the centroid c of the points, rotations scaled by their RMS radius ρ),
/// σ̂² = E*/(n − r), Cov(m) = σ̂²(JᵀJ)⁻¹. The error of the reported transform is the motion
/// exp(m̂): the model origin moves by A m = v_c + ω × (0 − c) and the rotation vector is B m = ω.
/// With C_A = A Cov(m) Aᵀ of rank k, (Am)ᵀC_A⁻¹(Am)/k ~ F(k, n − r), so
/// ‖p̂ − p‖ ≤ (k F_ε(k, n − r) λ_max(C_A))^½ with probability ≥ 1 − ε, and likewise for the
/// rotation angle with B.
pub fn reliability(
    problem: &Problem,
    pose: &SE3<f64>,
    g0: &Subalgebra<f64>,
    confidence: f64,
) -> Result<Reliability> {
    reliability_of(problem, pose, g0, None, confidence)
}

/// [`reliability()`] of a constrained fit (a DOF lock, [`localize::Lock`]; a 2.5D fit): the
/// pose moved only along the twists `free` (body twists in the model frame at `pose`, e.g.
/// [`localize::Lock::free_at`]), so the locked motions carry no error and the bounds are formed
/// in the free motions modulo 𝒢0. The F-test takes its translations from the pure translations
/// in the span of `free` and its rotation axes from the rotation parts of `free` (each less what
/// 𝒢0 contains); the covariance region takes the Jacobian over the free motions modulo 𝒢0, and
/// n − r with r their dimension. With all six motions free it is [`reliability()`].
pub fn reliability_in(
    problem: &Problem,
    pose: &SE3<f64>,
    g0: &Subalgebra<f64>,
    free: &[lie::Twist<f64>],
    confidence: f64,
) -> Result<Reliability> {
    reliability_of(problem, pose, g0, Some(free), confidence)
}

/// The orthonormal basis of span(`within`) less its projection on span(`minus`) (R³).
fn within_less(within: &[Vector3<f64>], minus: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let gram = |v: &[Vector3<f64>]| -> Vec<Vector3<f64>> {
        let mut q: Vec<Vector3<f64>> = Vec::new();
        for s in v {
            let mut x = *s;
            for e in &q {
                x -= e * e.dot(&x);
            }
            if x.norm() > 1e-9 * s.norm().max(1.0) {
                q.push(x.normalize());
            }
        }
        q
    };
    let m = gram(minus);
    let rest: Vec<Vector3<f64>> = gram(within)
        .into_iter()
        .map(|x| m.iter().fold(x, |a, e| a - e * e.dot(&a)))
        .collect();
    gram(&rest)
}

fn reliability_of(
    problem: &Problem,
    pose: &SE3<f64>,
    g0: &Subalgebra<f64>,
    free: Option<&[lie::Twist<f64>]>,
    confidence: f64,
) -> Result<Reliability> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(Error::BadConfidence(confidence));
    }
    let eps = 1.0 - confidence;
    // A symmetric problem's pose is a coset representative: measure as the localization did.
    let problem = &*problem.for_coset_poses()?;
    let (q, feet) = problem.feet_at(pose)?;
    let w = problem.weights();
    let n = q.len();
    // The motions to bound: the free ones (all of se(3) without a lock) modulo 𝒢0.
    let l = g0.length_scale();
    let estimated: Option<Vec<lie::Twist<f64>>> = match free {
        None => None,
        Some(f) => {
            let span = Subalgebra::span(f, l)?;
            let shared = span.intersection(g0)?;
            let rest: Vec<lie::Twist<f64>> = span
                .basis()
                .iter()
                .map(|b| *b - shared.project(b))
                .collect();
            Some(Subalgebra::span(&rest, l)?.basis())
        }
    };
    let r = estimated.as_ref().map_or(6 - g0.dim(), Vec::len);
    if r == 0 {
        return Err(Error::Numerical(
            "every motion is locked or free by symmetry: there is nothing to bound",
        ));
    }
    if n <= r {
        return Err(Error::TooFewDegreesOfFreedom {
            d1: r as i64,
            d2: n as i64 - r as i64,
        });
    }
    let dof = n - r;
    let residual: f64 = feet
        .iter()
        .zip(w)
        .map(|(f, wi)| wi * f.signed_distance * f.signed_distance)
        .sum();
    // Points carried to 1e300 (a diverged run, a corrupted file) give no bound, not a panic.
    if !(residual.is_finite() && q.iter().all(|p| p.iter().all(|x| x.is_finite()))) {
        return Err(Error::Numerical(
            "the residuals at this pose are not finite (a diverged pose, or points out of range): no bound",
        ));
    }
    let rot = pose.rotation().matrix();

    // F-test.
    let mut jp = Matrix3::zeros();
    let mut jr = Matrix3::zeros();
    for ((f, qi), wi) in feet.iter().zip(&q).zip(w) {
        let nr = f.normal.cross(qi);
        jp += f.normal * f.normal.transpose() * *wi;
        jr += nr * nr.transpose() * *wi;
    }
    let g0_axes: Vec<Vector3<f64>> = g0
        .basis()
        .iter()
        .map(|b| b.omega)
        .filter(|o| o.norm() > 0.0)
        .collect();
    // Pure translations of 𝒢0 are those in the intersection with the translation algebra.
    let t_alg = Subalgebra::span(
        &[Vector3::x(), Vector3::y(), Vector3::z()].map(|e| lie::Twist::new(e, Vector3::zeros())),
        g0.length_scale(),
    )?;
    let t0: Vec<Vector3<f64>> = g0
        .intersection(&t_alg)?
        .basis()
        .iter()
        .map(|b| b.v)
        .collect();
    let f = f_critical(eps, dof as f64, dof as f64)?;
    let bound = |lam_dir: Option<(f64, Vector3<f64>)>| -> (f64, Vector3<f64>) {
        match lam_dir {
            Some((lam, dir)) if lam > 0.0 => (((f - 1.0) * residual / lam).sqrt(), rot * dir),
            Some((_, dir)) => (f64::INFINITY, rot * dir),
            None => (0.0, Vector3::zeros()),
        }
    };
    let (t_dirs, r_axes) = match free {
        None => (complement3(&t0), complement3(&g0_axes)),
        Some(f) => {
            let fs = Subalgebra::span(f, l)?;
            let translations: Vec<Vector3<f64>> = fs
                .intersection(&t_alg)?
                .basis()
                .iter()
                .map(|b| b.v)
                .collect();
            let axes: Vec<Vector3<f64>> = f.iter().map(|b| b.omega).collect();
            (
                within_less(&translations, &t0),
                within_less(&axes, &g0_axes),
            )
        }
    };
    let (d, d_dir) = bound(smallest_in(&jp, &t_dirs));
    let (theta, t_dir) = bound(smallest_in(&jr, &r_axes));
    let f_test = Bounds {
        translation_bound: d,
        rotation_bound: theta,
        worst_translation_direction: d_dir,
        worst_rotation_axis: t_dir,
    };

    // Covariance over 𝓜0, in centered, scaled coordinates.
    let wsum: f64 = w.iter().sum();
    let c = q
        .iter()
        .zip(w)
        .fold(Vector3::zeros(), |a, (p, wi)| a + p * *wi)
        / wsum;
    let rho = (q
        .iter()
        .zip(w)
        .map(|(p, wi)| wi * (p - c).norm_squared())
        .sum::<f64>()
        / wsum)
        .sqrt()
        .max(1e-9 * problem.length_scale());
    let m0 = match &estimated {
        Some(e) => e.clone(),
        None => CosetSpace::reductive(g0.clone(), &c).m0().basis(),
    };
    let basis = CenteredBasis::new(&m0, c, rho);
    let rr = basis.dim();
    if rr == 0 || rr != r {
        return Err(Error::Numerical(
            "the motions to bound could not be formed at these points (their coordinates are out of range)",
        ));
    }
    let mut jac = DMatrix::<f64>::zeros(n, rr);
    for (i, ((f, qi), wi)) in feet.iter().zip(&q).zip(w).enumerate() {
        for j in 0..rr {
            jac[(i, j)] = wi.sqrt() * f.normal.dot(&basis.velocity(j, qi));
        }
    }
    let sigma2 = residual / dof as f64;
    if !jac.iter().all(|x| x.is_finite()) {
        return Err(Error::Numerical(
            "the Jacobian of the residuals is not finite (points out of range)",
        ));
    }
    let svd = jac
        .try_svd(false, true, 5.0 * f64::EPSILON, lie::MAX_SWEEPS)
        .ok_or(Error::Numerical("SVD of the Jacobian did not converge"))?;
    let vt = svd.v_t.ok_or(Error::Numerical("SVD of the Jacobian"))?;
    let smax = svd.singular_values.iter().fold(0.0f64, |a, s| a.max(*s));
    // Cov(m) = σ̂² V Σ⁻² Vᵀ; an undetermined direction makes it infinite.
    let mut cov_m = DMatrix::<f64>::zeros(rr, rr);
    let mut singular = false;
    for k in 0..svd.singular_values.len() {
        let s = svd.singular_values[k];
        if !(s > 1e-12 * smax) {
            singular = true;
            continue;
        }
        let v = vt.row(k).transpose();
        cov_m += &v * v.transpose() * (sigma2 / (s * s));
    }
    // A: origin displacement, B: rotation vector, per coordinate (model frame), then machine.
    let mut ab = DMatrix::<f64>::zeros(6, rr);
    for j in 0..rr {
        let (vc, om) = basis.split(j);
        let a = rot * (vc + om.cross(&(-c)));
        let b = rot * om;
        for k in 0..3 {
            ab[(k, j)] = a[k];
            ab[(3 + k, j)] = b[k];
        }
    }
    let cov6 = &ab * &cov_m * ab.transpose();
    let matrix = Matrix6::from_fn(|i, j| cov6[(i, j)]);
    let region = |block: Matrix3<f64>, rank: usize| -> Result<(f64, Vector3<f64>)> {
        if rank == 0 {
            return Ok((0.0, Vector3::zeros()));
        }
        let e = SymmetricEigen::try_new(block, f64::EPSILON, lie::MAX_SWEEPS).ok_or(
            Error::Numerical("eigenvalues of the covariance did not converge"),
        )?;
        let (i, lam) = e
            .eigenvalues
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        let dir = e.eigenvectors.column(i).into_owned();
        if singular {
            return Ok((f64::INFINITY, dir));
        }
        let fk = f_critical(eps, rank as f64, dof as f64)?;
        Ok(((rank as f64 * fk * lam.max(0.0)).sqrt(), dir))
    };
    let rank_of = |rows: std::ops::Range<usize>| -> usize {
        let m = ab.rows(rows.start, rows.len()).into_owned();
        let Some(svd) = m.try_svd(false, false, 5.0 * f64::EPSILON, lie::MAX_SWEEPS) else {
            return 0;
        };
        let s = svd.singular_values;
        let top = s.iter().fold(0.0f64, |a, x| a.max(*x));
        s.iter()
            .filter(|x| **x > 1e-9 * top.max(f64::MIN_POSITIVE))
            .count()
    };
    let (t_bound, t_dir) = region(matrix.fixed_view::<3, 3>(0, 0).into_owned(), rank_of(0..3))?;
    let (r_bound, r_dir) = region(matrix.fixed_view::<3, 3>(3, 3).into_owned(), rank_of(3..6))?;
    Ok(Reliability {
        confidence,
        dof,
        determined: r,
        residual,
        determined_only: g0.dim() > 0 || estimated.is_some(),
        f_test,
        covariance: CovarianceRegion {
            bounds: Bounds {
                translation_bound: t_bound,
                rotation_bound: r_bound,
                worst_translation_direction: t_dir,
                worst_rotation_axis: r_dir,
            },
            sigma: sigma2.sqrt(),
            matrix,
        },
    })
}

/// A 6×6 matrix as six rows of six numbers (feature `serde`).
#[cfg(feature = "serde")]
mod rows6 {
    use nalgebra::Matrix6;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(m: &Matrix6<f64>, s: S) -> Result<S::Ok, S::Error> {
        let rows: [[f64; 6]; 6] = core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
        rows.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix6<f64>, D::Error> {
        let rows: [[f64; 6]; 6] = Deserialize::deserialize(d)?;
        Ok(Matrix6::from_fn(|i, j| rows[i][j]))
    }
}
