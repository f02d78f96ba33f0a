#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! Given points y_i measured in the machine frame, each on a known home face S_i of the CAD
//! model, find the pose g = (R, p) ∈ SE(3) of the model in the machine frame minimizing
//! Σ w_i ‖g⁻¹y_i − x_i‖² over g and the home surface points x_i ∈ S_i (thesis eq. 2.7-2.8), or
//! the point-to-tangent-plane objective Σ w_i ⟨g⁻¹y_i − x_i, n_i⟩² (eq. 2.28).
//!
//! **One executor, many strategies** ([`localize`], thesis Algorithm 1 generalized after argmin's
//! `Solver`/`Executor`): each iteration computes the foot points with g fixed (the `homing`
//! crate, warm-started) and asks an [`UpdateStrategy`] for a [`Proposal`] with the foot points
//! fixed. A strategy keeps state between iterations (`&mut self`: a trust radius, a damping, the
//! variables of its last subproblem) and is told what became of its proposal ([`Feedback`]).
//! The executor owns everything else: acceptance ([`Acceptance`]: none, backtracking along the
//! geodesic, or a trust region with a second-order correction), the stopping tests (δ1, δ2, step
//! size, iteration limit, divergence), observers, the degenerate-data policy ([`degeneracy`]) and
//! the termination reason ([`Status`], [`ConvergedBy`]; a search that finds no descent ends
//! [`Status::NoDescent`], never converged). Every iterative algorithm of the workspace runs on it:
//! the five updates of thesis §2.6 here — [`Variational`] (SVD, eq. 2.23), [`Tangent`]
//! (eq. 2.24-2.25), [`Icp`] (Horn's quaternion, eq. 2.19), [`Menq`] (generalized inverse plus
//! Euler angles, eq. 2.26) and [`HongTan`] (eq. 2.27-2.29) — 2.5D localization ([`planar`]), the
//! symmetric algorithms of `symmetric` and the sequential convex programs of `envelope`.
//! Updates are right perturbations g_k = g_{k−1} exp(ξ̂). Backtracking makes any strategy
//! monotone (eq. 2.30). Points that cannot determine some motions are reported as
//! [`Status::Degenerate`] with the undetermined twists. A measurement may lie at an offset from
//! its face (a stylus center at radius r): it is then fitted to the offset face.
//!
//! A strategy of one's own needs only the public items: [`linear`] has the point-to-plane and
//! point-to-point normal equations and the centered bases the built-in strategies use
//! (`examples/custom_strategy.rs`: a Levenberg–Marquardt update with trust-region acceptance).
//! [`global`] runs the driver from the 16 orientations of thesis Table 2.1 (Algorithm 7) and a
//! deterministic cover of SO(3), so that any initial orientation works. [`planar`] is 2.5D
//! localization on SE(2) (thesis Chapter 5), by the same driver.
//!
//! Where the printed equations and their derivations disagree, this crate follows the
//! derivation and says so in the strategy's docs (the reflection guard of eq. 2.10, the
//! transposed rotation matrix printed in Algorithm 4).
//!
#![deny(missing_docs)]

pub mod degeneracy;
mod driver;
pub mod error;
pub mod global;
pub mod linear;
pub mod options;
pub mod planar;
pub mod problem;
pub mod result;
pub mod robust;
#[cfg(feature = "fixtures")]
pub mod simulate;
pub mod strategies;
pub mod strategy;
pub mod unlabelled;
pub mod weighting;

pub use degeneracy::undetermined_twists;
pub use driver::{localize, localize_warm};
pub use error::{Error, Result};
pub use options::{
    Acceptance, LocalizeOptions, Lock, LockFrame, Motion, RelativeTest, DEFAULT_RANK_TOLERANCE,
};
pub use problem::{measured_symmetry, Measurement, Problem, MAX_WEIGHT};
pub use result::{
    ConvergedBy, Iteration, LocalizeResult, Observer, ResidualSpread, Status, StopWhen, Timings,
};
pub use robust::{robust_localize, RobustOptions, RobustResult};
pub use strategies::{HongTan, Icp, Menq, Regular, Tangent, Variational};
pub use strategy::{Correspondences, Feedback, IterState, MeritKind, Proposal, UpdateStrategy};
pub use unlabelled::{
    localize_scan_global, localize_unlabelled, robust_localize_unlabelled, GlobalScanResult,
    RobustScanResult, UnlabelledResult,
};
pub use weighting::{Kernel, Weighting};
