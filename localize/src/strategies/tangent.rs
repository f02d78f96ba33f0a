use crate::linear::NormalEquations;
use crate::strategy::{Correspondences, Objective, Update, UpdateStrategy};
use lie::SE3;
use nalgebra::Vector3;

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
    fn objective(&self) -> Objective {
        Objective::PointToPoint
    }
    fn update(&self, c: &Correspondences<'_>) -> Update {
        let step = point_to_point_equations(c).solve(crate::DEFAULT_RANK_TOLERANCE);
        Update::Pose(*c.pose * SE3::exp(&step.twist))
    }
}

/// The 3n rows d_i − v − ω × y_i of the linearized point-to-point residuals (eq. 2.25).
pub(crate) fn point_to_point_equations(c: &Correspondences<'_>) -> NormalEquations {
    let center = c.centroid(c.transformed);
    let mut ne = NormalEquations::new(center, c.length_scale);
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    for ((y, x), w) in c.transformed.iter().zip(c.feet).zip(c.weights) {
        let d = y - x;
        let yc = y - center;
        for ek in &e {
            ne.add(ek, &yc.cross(ek), ek.dot(&d), *w);
        }
    }
    ne
}
