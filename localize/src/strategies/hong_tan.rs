use crate::degeneracy::point_to_plane_step;
use crate::error::Result;
use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::SE3;

/// The Hong-Tan update (thesis Algorithm 6, eq. 2.27-2.29): g^k = g^{k−1} exp(ξ̂) with ξ
/// minimizing the linearized point-to-tangent-plane distances Σ w ⟨d_i − v − ω × y_i, n_i⟩²,
/// d_i = y_i^{k−1} − x_i; eq. (2.29) is the normal equation of these n rows. Solved in centered
/// and scaled coordinates ([`crate::linear`]); undetermined motions get no step.
#[derive(Debug, Clone, Copy, Default)]
pub struct HongTan;

impl UpdateStrategy for HongTan {
    fn name(&self) -> &'static str {
        "hong-tan"
    }
    fn propose(&mut self, c: &Correspondences<'_>, state: &IterState<'_>) -> Result<Proposal> {
        Ok(Proposal::Pose(
            *c.pose * SE3::exp(&point_to_plane_step(c, state.subspace).twist),
        ))
    }
    fn honours_subspace(&self) -> bool {
        true
    }
}
