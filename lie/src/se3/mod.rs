//! SE(3): rigid motions g = (R, p), the pose of the model frame in the machine frame
//! (thesis §2.2, eq. 2.3-2.6). Split by aspect: [`construction`] (constructors, exp),
//! [`ops`] (composition, action, log, adjoint, errors), [`conversion`] (nalgebra and matrices).

pub mod construction;
pub mod conversion;
pub mod ops;

use crate::scalar::Real;
use crate::so3::SO3;
use nalgebra::Vector3;

/// A rigid motion g = (R, p): a model point x appears at y = R x + p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SE3<T: Real> {
    pub(crate) rotation: SO3<T>,
    pub(crate) translation: Vector3<T>,
}

/// The rotational and translational errors of thesis §2.8 between an actual pose g_a and an
/// estimated pose g_e: E_R = |θ| with exp(ω̂θ) = R_eᵀR_a, and E_p = ‖p_e − p_a‖.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseError<T: Real> {
    /// E_R, radians.
    pub rotation: T,
    /// E_p, length units of the model.
    pub translation: T,
}
