#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! Castings, forgings and re-clamped parts have *finished* faces that fix only part of the pose
//! and *unfinished* faces that must keep enough stock to be cut (thesis Chapter 4, §4.3-4.5).
//! Everything here runs on the one executor of `localize` ([`engine::Slp`], a strategy with the
//! trust radius as its state, run with trust-region acceptance by [`engine::slp`]): linearize
//! the signed distances
//! d_i(g·exp(m̂)) ≈ d_i + J_i m at g_k over a chosen subspace of se(3) (𝒢0 for envelopment and
//! machinability, 𝓜0 for minimum zone, all of se(3) when the finished faces fix the pose),
//! add extra scalar variables (zone half-widths, a clearance, a slack) and a trust-region box
//! on the step (the thesis's "appropriately chosen limits" m⁺, λ⁺ of eq. 4.34 and 4.37, here
//! halved when a step does not lower the true merit and doubled when a step that reached the box
//! does), solve the LP or QP with clarabel, update g_{k+1} = g_k·exp(ξ̂), recompute the foot
//! points, repeat. The problems are strategies ([`strategies`]):
//!
//! - [`strategies::MinimumZone`] (SMZL, Algorithm 10, eq. 4.24-4.25, 4.33-4.34):
//!   min Σ w_j t_j subject to −t_j ≤ d_ji ≤ t_j — the Chebyshev fit of ISO 1101 profile and form
//!   tolerances ([`zones::minimum_zone`], used by `tolerance::minimum_zones`);
//! - [`strategies::Machinability`] (Algorithm 11, eq. 4.27-4.28, 4.35-4.37): max δ subject to
//!   δ ≤ d_i − δ_i along G0;
//! - [`strategies::Envelopment`] (Algorithm 9, eq. 4.12-4.13, 4.21-4.22): subject to d_i ≥ δ_i
//!   along G0, min of the balanced stock Σ w(d_i − δ_i − s̄)² (the default, which does not
//!   depend on where the points were probed), the printed Σ d_i², or Σ (d_i − δ_i)² — solved as
//!   an Sℓ1QP (Gauss-Newton objective, soft linearized
//!   constraints with an exact penalty, a second-order correction for the rotation's
//!   curvature): the printed gradient LP of eq. 4.21 creeps, and with every allowance active at
//!   once a hard-constrained QP stalls (the Maratos effect), both seen while building this;
//! - [`strategies::Satisfactory`] (Example 4.3.3, Problem 4.4.2): the largest slack in every
//!   tolerance and allowance over all of se(3).
//!
//! [`hybrid::hybrid`] chains them (thesis Fig. 4.3 and Algorithm 12): fit the finished faces
//! (SFSL for least squares, then SMZL for minimax) → representative g0 and G0 → tolerance check
//! → machinability along G0 (no pose keeps the allowances: `insufficient_allowance`) → for least
//! squares the envelopment, for minimax the envelopment with the allowances raised by the best
//! clearance (ties of the max-min problem broken by the least excess stock) → `satisfactory`;
//! with G0 = {I} the satisfactory transformation (`satisfactory` or `infeasible`). Infeasibility
//! is a result with the violated faces, never an error.
//!
//! Beyond the printed text: the minimax method's machinability optimum is often not unique (the
//! smallest clearance belongs to a face that G0 cannot move), so ties are broken by the least
//! stock beyond the allowances raised by the best clearance (docs/envelope).
//!
#![deny(missing_docs)]

pub mod engine;
pub mod error;
pub mod hybrid;
pub mod lp;
#[cfg(feature = "fixtures")]
pub mod simulate;
pub mod strategies;
#[cfg(feature = "fixtures")]
pub mod thesis;
pub mod trust;
pub mod zones;

pub use error::{Error, Result};
