#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! When the probed faces are symmetric (a plane, a cylinder, a paraboloid, two intersecting
//! planes) the motions of their symmetry subgroup G0 leave every face on itself, so no set of
//! points can determine them: the pose lives in the homogeneous space SE(3)/G0 (thesis §4.2,
//! Fig. 4.1). This crate localizes on SE(3)/G0 by the same alternating driver as `localize`
//! (foot points with g fixed, then an update with the foot points fixed), with updates that move
//! only along the complement 𝓜0 of 𝒢0 (thesis §4.3, Algorithm 8;
//! `symmetric-localization-convergence.txt`):
//!
//! g^{k+1} = g^k exp(λ^k m̂^k),  m̂ = Σ_j m_j η̂_j ∈ 𝓜0  (paper eq. 3-4),
//!
//! where m^k solves a linear least-squares problem with the foot points fixed:
//! - **TSL** (eq. 5-7): min_m Σ w_i ‖g⁻¹y_i − (I + m̂) x_i‖², λ = 1;
//! - **FSL** (eq. 8-10): min_m Σ w_i ⟨(I − m̂) g⁻¹y_i − x_i, n_i⟩², λ = 1;
//! - **STSL**: TSL with λ from the line search of eq. 12, min over λ ∈ (0, 1] of
//!   Σ w_i ‖g⁻¹y_i − e^{λm̂} x_i‖² (a sufficient-decrease search, [`LineSearch`]);
//! - **SFSL**: the ball-constrained FSL of eq. 15 (‖m‖ ≤ α, through the SVD and the secular
//!   equation) with a line search; FSL with a ball radius and no line search is the
//!   paper's "FSL with bound constraints".
//!
//! SFSL's line search: eq. 13 as printed (the tangent-plane objective along e^{−λm̂} with the
//! foot points and normals fixed) is available ([`LineSearch::Armijo`], [`LineSearch::Wolfe`],
//! [`LineSearch::Exact`]), but it is not the default, because on the paper's own example it
//! hurts: along the weakly determined motion of the paraboloid (a rotation about its center of
//! curvature) the second-order term of e^{−λm̂} is as large as the residuals, so eq. 13 rejects
//! steps that the true objective accepts, and SFSL with an Armijo search on eq. 13 stalls (200
//! iterations, 3e-3 rad from the truth). The paper's Table 1 shows SFSL and FSL with bound
//! constraints giving the same configuration in the same 4 iterations, i.e. a search that
//! accepted every full step. SFSL here therefore guards the ball-constrained step with the
//! *true* objective (foot points recomputed, [`LineSearch::Safeguard`]), which makes it monotone
//! in the sense of eq. 11 and, on the paper's example, identical to FSL with bound constraints.
//! The measurements are in `docs/symmetric/README.md`.
//!
//! Where 𝓜0 holds translations only (a sphere: SE(3)/G0 = T(3)) the line search is skipped,
//! since e^{m̂} = I + m̂ there (paper Remark 3). 𝒢0 is derived from the measured faces (the
//! intersection of their symmetry subalgebras, [`localize::Problem::symmetry`]) unless the caller
//! overrides it; 𝒢0 = {0} is regular localization. The result is a coset: a representative pose,
//! 𝒢0 in the model frame (the free twists) and a coset distance ([`SymmetricResult`]). The run
//! stops by the paper's test |1 − ε_{k+1}/ε_k| ≤ δ (Algorithm 2 step 6) or when the objective
//! reaches the floor of `localize` (with exact data it falls to ~1e-25 and the relative test
//! alone never stops).
//!
//! Equations used where the printed ones are ambiguous: eq. 7 prints η̂_iᵀη̂_j for the normal
//! matrix; it is G_jl = Σ_i (η̂_j x_i)ᵀ(η̂_l x_i), the normal matrix of eq. 5, which is solved
//! here by QR and SVD instead. Eq. 10 prints two levers for S, x_i and g⁻¹y_i; the linearization
//! of eq. 8 has g⁻¹y_i, which is used.
//!
#![deny(missing_docs)]

mod coset_localization;
pub mod error;
#[cfg(feature = "fixtures")]
pub mod features;
pub mod line_search;
pub(crate) mod lsp;
#[cfg(feature = "fixtures")]
pub mod nist;
#[cfg(feature = "fixtures")]
pub mod paper;
pub mod registry;
mod update;

pub use coset_localization::{symmetric_localize, SymmetricOptions, SymmetricResult, Symmetry};
pub use error::{Error, Result};
pub use line_search::LineSearch;
pub use registry::Localizer;
pub use update::{Algorithm, SymmetricUpdate, DEFAULT_BALL_FRACTION};
