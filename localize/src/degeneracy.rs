//! The degenerate-data policy, in one place.
//!
//! Points that cannot determine every motion (all on one plane, on one cylinder, on two parallel
//! planes) leave the point-to-plane Jacobian rank deficient. The executor then
//! 1. detects it from the foot points: the null space of the rows (n_i, x_i × n_i) in centered
//!    and scaled coordinates ([`undetermined_twists`]), inside the strategy's subspace if it has
//!    one;
//! 2. re-tests it at every iteration while it lasts (far from the optimum the foot points may
//!    all lie on one curve, a transient degeneracy) and every eighth iteration otherwise;
//! 3. while it lasts, replaces the update of a strategy that does not handle rank deficiency
//!    itself ([`crate::UpdateStrategy::handles_degeneracy`]) by the minimum-norm point-to-plane
//!    step, which does not move along the undetermined twists (so does a
//!    [`crate::Proposal::Singular`] proposal);
//! 4. ends a run whose final foot points are degenerate with [`crate::Status::Degenerate`] and
//!    the undetermined twists, unless it diverged.
//!
//! Before any of this, [`crate::Problem::new`] refuses fewer points than the motions the
//! measured faces can determine.

use crate::linear::{NormalEquations, Step};
use crate::strategy::Correspondences;
use homing::FootPoint;
use lie::Twist;
use nalgebra::Vector3;

/// The twists that points with these feet cannot determine: the null space of the rows
/// (n_i, x_i × n_i) of the point-to-plane Jacobian, in centered and scaled coordinates, inside
/// `subspace` when given.
pub fn undetermined_twists(
    feet: &[FootPoint],
    weights: &[f64],
    length_scale: f64,
    rank_tolerance: f64,
    subspace: Option<&[Twist<f64>]>,
) -> Vec<Twist<f64>> {
    let w: f64 = weights.iter().sum();
    let center = feet
        .iter()
        .zip(weights)
        .fold(Vector3::zeros(), |a, (f, wi)| a + f.point * *wi)
        / w;
    let mut ne = NormalEquations::new(center, length_scale);
    for (f, wi) in feet.iter().zip(weights) {
        ne.add(&f.normal, &(f.point - center).cross(&f.normal), 0.0, *wi);
    }
    match subspace {
        Some(b) => ne.solve_in(b, rank_tolerance).free,
        None => ne.solve(rank_tolerance).free,
    }
}

/// The minimum-norm point-to-plane step (thesis eq. 2.29) from these correspondences, inside
/// `subspace` when given: the Hong-Tan update, and the executor's step on degenerate data.
pub fn point_to_plane_step(c: &Correspondences<'_>, subspace: Option<&[Twist<f64>]>) -> Step {
    let ne = crate::linear::point_to_plane_equations(c);
    match subspace {
        Some(b) => ne.solve_in(b, crate::linear::DEFAULT_RANK_TOLERANCE),
        None => ne.solve(crate::linear::DEFAULT_RANK_TOLERANCE),
    }
}
