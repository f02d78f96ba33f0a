//! Constructors of [`SE3`] and the exponential map (thesis eq. 2.4-2.5).

use super::SE3;
use crate::error::{check_finite, Result};
use crate::scalar::Real;
use crate::series::{one_minus_cos_over_sq, theta_minus_sin_over_cube};
use crate::so3::{hat, SO3};
use crate::twist::Twist;
use nalgebra::{Matrix3, Vector3};

/// V(ω) = I + ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂²: maps v to the translation of exp(ξ̂).
/// It equals the left Jacobian of SO(3).
pub(crate) fn v_matrix<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    let theta = w.norm();
    let wh = hat(w);
    Matrix3::identity()
        + wh * one_minus_cos_over_sq(theta)
        + wh * wh * theta_minus_sin_over_cube(theta)
}

impl<T: Real> Default for SE3<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> SE3<T> {
    /// The identity motion.
    pub fn identity() -> Self {
        Self {
            rotation: SO3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// From a rotation and a translation.
    pub fn from_parts(rotation: SO3<T>, translation: Vector3<T>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation.
    pub fn from_translation(p: Vector3<T>) -> Self {
        Self {
            rotation: SO3::identity(),
            translation: p,
        }
    }

    /// A pure rotation about the origin.
    pub fn from_rotation(r: SO3<T>) -> Self {
        Self {
            rotation: r,
            translation: Vector3::zeros(),
        }
    }

    /// Rotation by `angle` about the direction `axis` (through the origin), then translation `p`.
    pub fn from_axis_angle(axis: &Vector3<T>, angle: T, p: Vector3<T>) -> Result<Self> {
        check_finite("translation", p.as_slice())?;
        Ok(Self {
            rotation: SO3::from_axis_angle(axis, angle)?,
            translation: p,
        })
    }

    /// Yaw-pitch-roll (R = R_z(yaw) R_y(pitch) R_x(roll), thesis Table 2.1) and translation.
    pub fn from_yaw_pitch_roll(yaw: T, pitch: T, roll: T, p: Vector3<T>) -> Self {
        Self {
            rotation: SO3::from_yaw_pitch_roll(yaw, pitch, roll),
            translation: p,
        }
    }

    /// The exponential map se(3) → SE(3) (thesis eq. 2.4-2.5):
    /// exp(ξ̂) = (exp(ω̂), V(ω) v) with V = I + ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂².
    pub fn exp(xi: &Twist<T>) -> Self {
        Self {
            rotation: SO3::exp(&xi.omega),
            translation: v_matrix(&xi.omega) * xi.v,
        }
    }
}
