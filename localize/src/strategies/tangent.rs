use crate::error::Result;
use crate::linear::point_to_point_equations;
use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::SE3;

/// The Tangent update (thesis Algorithm 3, eq. 2.24-2.25): g^k = g^{k−1} exp(ξ̂) with ξ the
/// least-squares solution of the linearized point-to-point residuals
/// (g^k)⁻¹y_i − x_i ≈ d_i − v − ω × y_i, d_i = y_i^{k−1} − x_i. Eq. (2.25) is the normal
/// equation of these 3n rows; they are solved here in centered and scaled coordinates
/// ([`crate::linear`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct Tangent;

impl UpdateStrategy for Tangent {
    fn name(&self) -> &'static str {
        "tangent"
    }
    fn propose(&mut self, c: &Correspondences<'_>, state: &IterState<'_>) -> Result<Proposal> {
        let ne = point_to_point_equations(c);
        let step = match state.subspace {
            Some(b) => ne.solve_in(b, crate::linear::DEFAULT_RANK_TOLERANCE),
            None => ne.solve(crate::linear::DEFAULT_RANK_TOLERANCE),
        };
        Ok(Proposal::Pose(*c.pose * SE3::exp(&step.twist)))
    }
    fn honours_subspace(&self) -> bool {
        true
    }
}
