#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! Every algorithm of the localization papers is written on the Euclidean group SE(3) and its
//! homogeneous spaces SE(3)/G0 (thesis §2.2, §4.2). This crate provides them, generic over the
//! scalar ([`Real`]: any `nalgebra::RealField` that is `Copy`, with `f64` the default and `f32`
//! supported).
//!
//! ## Conventions (shared by every crate of the workspace)
//! - A pose g = (R, p) ∈ SE(3) ([`SE3`]) is the pose of the CAD model frame C_M in the machine
//!   frame C_W: a model point x appears at y = R x + p.
//! - A twist ξ = (v, ω) ∈ R⁶ ([`Twist`]) lists the **translation first**: the thesis's ξ1..ξ3 are
//!   translations and ξ4..ξ6 rotations. Its hat is the 4×4 matrix ξ̂ = [[ω̂, v], [0, 0]]
//!   (thesis eq. 2.2-2.3), and exp(ξ̂) is the screw motion of eq. 2.4-2.5.
//! - Updates are **right (body-frame) perturbations**, g_{k+1} = g_k · exp(ξ̂), as in thesis
//!   eq. (2.24) and (4.14). The right Jacobian J_r relates them to a change of exponential
//!   coordinates: exp(ξ + δ) = exp(ξ) · exp(J_r(ξ) δ) + O(δ²); the left Jacobian J_l does the same
//!   on the left.
//! - The adjoint Ad_g = [[R, p̂R], [0, R]] acts on twists so that g·exp(ξ̂)·g⁻¹ = exp((Ad_g ξ)^).
//! - Symmetry subalgebras (the Lie algebra 𝒢0 of the symmetry subgroup G0 of a feature, thesis
//!   Fig. 4.1) are expressed in the model frame; a feature placed by g0 has the subalgebra
//!   Ad_{g0}(𝒢0) (thesis §4.2: G_{P'} = g0 G_P g0⁻¹).
//! - Angles are radians; the rotation error E_R and translation error E_p of thesis §2.8 are
//!   [`PoseError`].
//!
//! ## Accuracy
//! exp and log stay accurate for θ → 0 and θ → π: the SO(3) log goes through a quaternion obtained
//! by Shepperd's method and θ = 2·atan2(|q_v|, |q_w|) with the sign flip for q_w < 0; each series
//! coefficient has its own switch-over angle ([`series`]). Tests check ‖exp(log R) − R‖_F ≤ 1e-14
//! for 10⁵ rotations including angles within 1e-6 of π and below 1e-8, and the Jacobians against
//! finite differences and a 256-bit evaluation of their closed forms to 1e-12 relative.
//!
//! ## Homogeneous spaces SE(3)/G0
//! [`Subalgebra`] is a subspace of se(3) with an orthonormal basis under the metric
//! ⟨ξ1, ξ2⟩ = v1·v2 + L² ω1·ω2 (L a characteristic length, so that millimetres and radians are
//! commensurate). It supports conjugation by Ad_g, intersection (the symmetry of several features
//! together), the complement 𝓜0 with 𝓜0 ⊕ 𝒢0 = se(3) (thesis eq. 4.6) and projection.
//! [`CosetSpace`] gives the coordinates of thesis eq. (4.8)-(4.9), g = exp(m̂)·exp(λ̂), an
//! equivalence test g1 ~ g2 ⇔ g1⁻¹g2 ∈ G0 and a distance between cosets.
//!
#![deny(missing_docs)]

pub mod coset;
pub mod error;
pub mod jacobian;
#[cfg(feature = "fixtures")]
pub mod random;
pub mod scalar;
pub mod screw;
pub mod se2;
pub mod se3;
#[cfg(feature = "serde")]
mod serde_impls;
pub mod series;
pub mod so2;
pub mod so3;
pub mod subalgebra;
pub mod symmetry;
#[cfg(feature = "test-utils")]
pub mod test_utils;
pub mod twist;

pub use coset::{CosetDistance, CosetSpace};
pub use error::{Error, Result};
pub use screw::OneParameterSubgroup;
pub use se2::{Twist2, SE2};
pub use se3::{PoseError, SE3};
pub use so2::SO2;
pub use so3::SO3;
pub use subalgebra::Subalgebra;
pub use twist::Twist;

pub use scalar::{Real, MAX_SWEEPS};
