#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! A pose from `localize` or `symmetric` is only usable on a shop floor with a statement of its
//! accuracy (thesis Chapter 3, §6.4.3). [`reliability()`] gives two upper bounds of the
//! translation error (‖p̂ − p‖, the position of the model origin) and of the rotation error (the
//! angle of R̂ᵀR) at a confidence 1 − ε, with the worst directions:
//!
//! 1. **The thesis's F-test bounds** (§3.3, Prop. 3.3.1 and 3.3.2), exactly as stated: with E*
//!    the weighted sum of squared signed distances at the pose, J_p = Σ w n nᵀ,
//!    J_r = Σ w (n × q)(n × q)ᵀ (q = g⁻¹y), l = n − r and F = F_ε(l, l),
//!    d ≤ ((F − 1)E*/λ_min(J_p))^½ and θ ≤ ((F − 1)E*/λ_min(J_r))^½.
//!    (Printed q_i = R_aᵀy_i omits the translation; the rotation acts on the model-frame points,
//!    which is what is used.)
//! 2. **The linearized covariance region**: J the n × r Jacobian of the signed distances with
//!    respect to the coordinates of 𝓜0 (about the centroid, where translation and rotation
//!    decouple best), σ̂² = E*/(n − r), Cov = σ̂²(JᵀJ)⁻¹, and for the origin displacement A m and
//!    the rotation vector B m (each of rank k ≤ 3) the bound (k F_ε(k, n − r) λ_max(A Cov Aᵀ))^½.
//!
//! For symmetric problems (G0 ≠ {I}) both cover the determined directions only
//! ([`Reliability::determined_only`]).
//!
//! ## Which bound is calibrated
//!
//! Measured by `cargo xtask reproduce reliability` (2,000 trials per case, 70 points, ε = 0.01;
//! docs/reliability):
//!
//! - **With unbiased noise the covariance bounds are calibrated and tight**: exceeded in 0.10%
//!   (translation) and 0.10% (rotation) of the trials on the bracket, 0.20% and 0.05% on the
//!   turbine blade, at 1.12-1.32 times the empirical 99th percentile of the true error (they are
//!   a little conservative, because one bound covers the worst direction of an anisotropic
//!   region).
//! - **The F-test bounds are not calibrated**: their (F_ε(l, l) − 1) factor is not the
//!   distribution of E_a/E* − 1, and J_p, J_r ignore the coupling of translation and rotation.
//!   On these parts they are conservative: exceeded in 0.60% / 0.00% (bracket) and 0.00% /
//!   0.00% (blade) of the trials, at 1.1-1.7 (bracket) and 2.2-2.4 (blade) times the 99th
//!   percentile.
//! - **With biased noise (the thesis's μ = 0.02 along the normals) no residual-based bound is
//!   honest**: a uniform outward offset of the surface is partly absorbed into the pose as a
//!   systematic error that the residuals do not show. On the blade with σ = 0.01 the covariance
//!   translation bound is then exceeded in 51% of the trials (0.74 of the 99th percentile); the
//!   F-test bound, being conservative, held in every trial. On the bracket, whose opposite faces
//!   cancel the offset, both stayed honest. Calibrate the probe (or the stylus compensation)
//!   against bias; the bounds account for random error only.
//!
//! [`tolerance_zones`] gives the least-squares tolerance zones of the finished faces (min and
//! max signed deviation, form zone max − min, profile zone 2·max |d|, thesis §4.5 LS columns),
//! and [`tolerance_weighted`] weights the points by their faces' tolerances for the fit.
//!
//! [`elements`] fits geometric elements with free size (line, plane, circle, sphere, cylinder,
//! cone, torus; Gaussian, Chebyshev, maximum inscribed and minimum circumscribed), in the
//! conventions of NIST ATS, with standard uncertainties; its module docs give the maths and the
//! solver policy (the README shows a bore fitted).
//!
#![deny(missing_docs)]

pub mod elements;
pub mod error;
pub mod gdt;
pub mod quantiles;
pub mod reliability;
#[cfg(feature = "serde")]
mod serde_degrees;
pub mod zones;

pub use error::{Error, Result};
pub use reliability::{reliability, reliability_in, Bounds, CovarianceRegion, Reliability};
pub use zones::{
    face_zone, minimum_zone_fit, minimum_zones, tolerance_weighted, tolerance_zones, FaceZone,
};
