use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::{SE3, SO3};
use nalgebra::Matrix3;

/// Menq's update (thesis Algorithm 5, eq. 2.26), kept faithful as a baseline: the generalized
/// inverse R = (YYᵀ)⁻¹(YXᵀ) with Y, X the centered measured and home points as columns (a
/// general 3×3 matrix, not a rotation), then the Euler angles β = atan2(−r31, √(r11² + r21²)),
/// α = atan2(r21/cos β, r11/cos β), γ = atan2(r32/cos β, r33/cos β), R = R_z(α)R_y(β)R_x(γ), and
/// p = ȳ − R x̄. Coplanar points make YYᵀ singular: the update then reports
/// [`Proposal::Singular`].
///
/// As printed, Y holds the measured points y_i (machine frame) and the result is the new pose
/// itself (the default). With `linearized`, Y holds y_i^{k−1} = (g^{k−1})⁻¹y_i instead — the
/// Gauss-Newton reading, linearized about the current estimate — so the generalized inverse is a
/// near-identity matrix, its Euler angles are a small correction, and g^k = g^{k−1}·(ΔR, Δp).
/// (With a general 3×3 matrix the two are not equivalent, because Euler-angle extraction of a
/// non-orthogonal matrix does not commute with rotations.) The crate README gives the measured
/// success rates of both.
///
/// With `orthogonalized` the rotation is the nearest rotation to the regression matrix (its
/// polar factor, U diag(1, 1, det UVᵀ) Vᵀ from the SVD) instead of its Euler angles: **not
/// Menq's update**, offered only so that the effect of the Euler-angle step can be measured
/// (crate README).
#[derive(Debug, Clone, Copy, Default)]
#[non_exhaustive]
pub struct Menq {
    /// Linearize about the current estimate (see above); `false` is the update as printed.
    pub linearized: bool,
    /// Replace the Euler-angle extraction by the nearest rotation (not Menq's update).
    pub orthogonalized: bool,
}

impl Menq {
    /// Menq's update with both switches: `linearized` about the current estimate,
    /// `orthogonalized` (the nearest rotation instead of the Euler angles; not Menq's update).
    pub fn new(linearized: bool, orthogonalized: bool) -> Self {
        Self {
            linearized,
            orthogonalized,
        }
    }
}

impl UpdateStrategy for Menq {
    fn name(&self) -> &'static str {
        match (self.linearized, self.orthogonalized) {
            (false, false) => "menq",
            (true, false) => "menq-linearized",
            (false, true) => "menq-orthogonalized",
            (true, true) => "menq-linearized-orthogonalized",
        }
    }
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        _state: &IterState<'_>,
    ) -> crate::error::Result<Proposal> {
        let ys = if self.linearized {
            c.transformed
        } else {
            c.measured
        };
        let ybar = c.centroid(ys);
        let xbar = c.centroid(c.feet);
        let mut yy = Matrix3::zeros();
        let mut yx = Matrix3::zeros();
        for ((y, x), w) in ys.iter().zip(c.feet).zip(c.weights) {
            let (yt, xt) = (y - ybar, x - xbar);
            yy += yt * yt.transpose() * *w;
            yx += yt * xt.transpose() * *w;
        }
        // Relative conditioning test before inverting.
        let Some(svd) = yy.try_svd(false, false, 5.0 * f64::EPSILON, crate::linear::MAX_SWEEPS)
        else {
            return Ok(Proposal::Singular);
        };
        let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
        if !(smin > 1e-12 * smax) {
            return Ok(Proposal::Singular);
        }
        let Some(inv) = yy.try_inverse() else {
            return Ok(Proposal::Singular);
        };
        let m = inv * yx;
        let r = if self.orthogonalized {
            match SO3::from_matrix_nearest(&m) {
                Ok(r) => r,
                Err(_) => return Ok(Proposal::Singular),
            }
        } else {
            let beta = (-m[(2, 0)]).atan2((m[(0, 0)].powi(2) + m[(1, 0)].powi(2)).sqrt());
            let cb = beta.cos();
            let alpha = (m[(1, 0)] / cb).atan2(m[(0, 0)] / cb);
            let gamma = (m[(2, 1)] / cb).atan2(m[(2, 2)] / cb);
            SO3::from_yaw_pitch_roll(alpha, beta, gamma)
        };
        if !r.matrix().iter().all(|x| x.is_finite()) {
            return Ok(Proposal::Singular);
        }
        let g = SE3::from_parts(r, ybar - r.act(&xbar));
        Ok(Proposal::Pose(if self.linearized {
            *c.pose * g
        } else {
            g
        }))
    }
}
