//! What the stages of a setup share, and the test of the requirement.

use super::options::{Requirement, SetupOptions};
use homing::{HomeSurface, ModelHoming};
use surfaces::Model;
use tolerance::Reliability;

/// Whether the bounds of `rel` meet the requirement `req` (`None` without one).
pub(crate) fn requirement_met(rel: &Reliability, req: Option<Requirement>) -> Option<bool> {
    req.map(|req| {
        rel.f_test
            .translation_bound
            .max(rel.covariance.bounds.translation_bound)
            <= req.translation
            && rel
                .f_test
                .rotation_bound
                .max(rel.covariance.bounds.rotation_bound)
                <= req.rotation
    })
}

/// What the stages share.
pub(crate) struct Context<'a> {
    pub(crate) model: &'a Model,
    pub(crate) solvers: &'a [HomeSurface],
    pub(crate) homing: &'a ModelHoming,
    pub(crate) radius: f64,
    pub(crate) options: &'a SetupOptions,
}
