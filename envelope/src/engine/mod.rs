//! Sequential convex programming as a strategy of the one executor of `localize`: linearize the
//! signed distances at g_k over a subspace of se(3), solve one LP (or QP) with a trust-region
//! box on the step, propose g_{k+1} = g_k·exp(ξ̂) (thesis Algorithms 9-11, eq. 4.21, 4.33-4.34,
//! 4.36-4.37). The "appropriately chosen limits" m⁺, λ⁺ of the thesis are a trust region, the
//! strategy's own state: halved when the executor rejects a step (it did not lower the true
//! merit), doubled when an accepted step reached the box. The executor
//! ([`localize::localize`] with [`Acceptance::TrustRegion`](localize::Acceptance::TrustRegion)) computes the foot points, decides
//! acceptance (with the problem's second-order correction of a rejected trial), stops and reports
//! the termination reason.

mod options;
mod problem;
mod restoration;
mod slp;

pub use options::SlpOptions;
pub use problem::{Linearization, SlpProblem, StepBasis};
pub use restoration::{restore, Restoration};
pub use slp::{slp, Slp, SlpResult};
