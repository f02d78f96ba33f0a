use super::covariance::cross_covariance;
use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::{SE3, SO3};
use nalgebra::Matrix3;

/// The Variational update (thesis Algorithm 2, eq. 2.23, Theorem 2.4.1): with W = UΣVᵀ,
/// R = U diag(1, 1, det(UVᵀ)) Vᵀ and p = ȳ − R x̄. The determinant factor, missing from the
/// printed eq. (2.10), keeps R a rotation when UVᵀ would be a reflection (nearly planar or noisy
/// data); it does not change R when rank(W) = 3 and UVᵀ is already proper.
#[derive(Debug, Clone, Copy, Default)]
pub struct Variational;

impl UpdateStrategy for Variational {
    fn name(&self) -> &'static str {
        "variational"
    }
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        _state: &IterState<'_>,
    ) -> crate::error::Result<Proposal> {
        let (ybar, xbar, w) = cross_covariance(c);
        let Some(svd) = w.try_svd(true, true, 5.0 * f64::EPSILON, crate::linear::MAX_SWEEPS) else {
            return Ok(Proposal::Singular);
        };
        let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
            return Ok(Proposal::Singular);
        };
        let mut d = Matrix3::identity();
        if (u * vt).determinant() < 0.0 {
            d[(2, 2)] = -1.0;
        }
        let r = SO3::from_matrix_unchecked(u * d * vt);
        Ok(Proposal::Pose(SE3::from_parts(r, ybar - r.act(&xbar))))
    }
}
