use crate::linear::NormalEquations;
use crate::strategy::{Correspondences, Objective, Update, UpdateStrategy};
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
    fn objective(&self) -> Objective {
        Objective::PointToPlane
    }
    fn update(&self, c: &Correspondences<'_>) -> Update {
        Update::Pose(*c.pose * SE3::exp(&point_to_plane_step(c, None).twist))
    }
}

/// The rows ⟨d_i − v − ω × y_i, n_i⟩ of the linearized point-to-plane residuals (eq. 2.29).
pub(crate) fn point_to_plane_equations(c: &Correspondences<'_>) -> NormalEquations {
    let center = c.centroid(c.transformed);
    let mut ne = NormalEquations::new(center, c.length_scale);
    for (((y, x), n), w) in c
        .transformed
        .iter()
        .zip(c.feet)
        .zip(c.normals)
        .zip(c.weights)
    {
        ne.add(n, &(y - center).cross(n), n.dot(&(y - x)), *w);
    }
    ne
}

/// The minimum-norm point-to-plane step, in `subspace` when given (also the driver's fallback
/// for degenerate data).
pub(crate) fn point_to_plane_step(
    c: &Correspondences<'_>,
    subspace: Option<&[lie::Twist<f64>]>,
) -> crate::linear::Step {
    let ne = point_to_plane_equations(c);
    match subspace {
        Some(b) => ne.solve_in(b, crate::DEFAULT_RANK_TOLERANCE),
        None => ne.solve(crate::DEFAULT_RANK_TOLERANCE),
    }
}
