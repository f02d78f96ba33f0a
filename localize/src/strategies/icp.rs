use super::covariance::cross_covariance;
use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::{SE3, SO3};
use nalgebra::Matrix4;

/// The ICP update (thesis Algorithm 4, Besl-McKay with Horn's quaternion): q is the unit
/// eigenvector of the largest eigenvalue of Q(W) (eq. 2.19), R = R(q), p = ȳ − R x̄.
///
/// With W = Σ (y − ȳ)(x − x̄)ᵀ as in eq. (2.9), Q(W) is Horn's matrix N for the map x ↦ y, so
/// R(q) is the usual quaternion matrix (r12 = 2(q1q2 − q0q3)); the matrix printed in Algorithm 4
/// is its transpose. The tests check that ICP and the Variational update give the same rotation.
#[derive(Debug, Clone, Copy, Default)]
pub struct Icp;

impl UpdateStrategy for Icp {
    fn name(&self) -> &'static str {
        "icp"
    }
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        _state: &IterState<'_>,
    ) -> crate::error::Result<Proposal> {
        let (ybar, xbar, w) = cross_covariance(c);
        let tr = w.trace();
        let b = [
            w[(2, 1)] - w[(1, 2)],
            w[(0, 2)] - w[(2, 0)],
            w[(1, 0)] - w[(0, 1)],
        ];
        let s = w + w.transpose();
        let q = Matrix4::new(
            tr,
            b[0],
            b[1],
            b[2],
            b[0],
            s[(0, 0)] - tr,
            s[(0, 1)],
            s[(0, 2)],
            b[1],
            s[(1, 0)],
            s[(1, 1)] - tr,
            s[(1, 2)],
            b[2],
            s[(2, 0)],
            s[(2, 1)],
            s[(2, 2)] - tr,
        );
        let Some(eig) = q.try_symmetric_eigen(f64::EPSILON, crate::linear::MAX_SWEEPS) else {
            return Ok(Proposal::Singular);
        };
        let (mut best, mut lam) = (0, f64::NEG_INFINITY);
        for i in 0..4 {
            if eig.eigenvalues[i] > lam {
                (best, lam) = (i, eig.eigenvalues[i]);
            }
        }
        let e = eig.eigenvectors.column(best);
        let Ok(r) = SO3::from_quaternion_components([e[0], e[1], e[2], e[3]]) else {
            return Ok(Proposal::Singular);
        };
        Ok(Proposal::Pose(SE3::from_parts(r, ybar - r.act(&xbar))))
    }
}
