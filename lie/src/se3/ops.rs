//! Group operations of [`SE3`]: composition, inverse, action on points, log, adjoint, errors.

use super::{PoseError, SE3};
use crate::scalar::{lit, Real};
use crate::series::inverse_jacobian_coefficient;
use crate::so3::{hat, SO3};
use crate::twist::Twist;
use nalgebra::{Matrix3, Matrix6, Point3, Vector3};

/// V(ω)⁻¹ = I − ½ ω̂ + ((1 − (θ/2)cot(θ/2))/θ²) ω̂² (inverse of the SE(3) exp's V, and the
/// inverse SO(3) left Jacobian).
pub(crate) fn v_inverse<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    let theta = w.norm();
    let wh = hat(w);
    Matrix3::identity() - wh * lit::<T>(0.5) + wh * wh * inverse_jacobian_coefficient(theta)
}

impl<T: Real> SE3<T> {
    /// The rotation R.
    #[inline]
    pub fn rotation(&self) -> &SO3<T> {
        &self.rotation
    }

    /// The translation p.
    #[inline]
    pub fn translation(&self) -> &Vector3<T> {
        &self.translation
    }

    /// g⁻¹ = (Rᵀ, −Rᵀp).
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.inverse();
        Self {
            translation: -(rt.act(&self.translation)),
            rotation: rt,
        }
    }

    /// g·x = R x + p for a point (given as a vector of coordinates).
    #[inline]
    pub fn act_point(&self, x: &Vector3<T>) -> Vector3<T> {
        self.rotation.act(x) + self.translation
    }

    /// g·x for a nalgebra point.
    #[inline]
    pub fn transform_point(&self, x: &Point3<T>) -> Point3<T> {
        Point3::from(self.act_point(&x.coords))
    }

    /// R v for a free vector (normals, directions): translation does not act.
    #[inline]
    pub fn act_vector(&self, v: &Vector3<T>) -> Vector3<T> {
        self.rotation.act(v)
    }

    /// g⁻¹·y = Rᵀ(y − p), without forming the inverse.
    #[inline]
    pub fn inverse_act_point(&self, y: &Vector3<T>) -> Vector3<T> {
        self.rotation.matrix().tr_mul(&(y - self.translation))
    }

    /// Transforms a slice of points into `out` (cleared first).
    pub fn act_points_into(&self, xs: &[Vector3<T>], out: &mut Vec<Vector3<T>>) {
        out.clear();
        out.extend(xs.iter().map(|x| self.act_point(x)));
    }

    /// The logarithm SE(3) → se(3): ω = log R, v = V(ω)⁻¹ p, with θ ∈ [0, π].
    pub fn log(&self) -> Twist<T> {
        let omega = self.rotation.log();
        Twist {
            v: v_inverse(&omega) * self.translation,
            omega,
        }
    }

    /// The adjoint Ad_g = [[R, p̂R], [0, R]] on twists (v, ω): g exp(ξ̂) g⁻¹ = exp((Ad_g ξ)^).
    pub fn adjoint(&self) -> Matrix6<T> {
        let r = self.rotation.matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(hat(&self.translation) * r));
        m
    }

    /// Ad_g ξ without forming the 6×6 matrix: (R v + p × R ω, R ω).
    pub fn adjoint_act(&self, xi: &Twist<T>) -> Twist<T> {
        let rw = self.rotation.act(&xi.omega);
        Twist {
            v: self.rotation.act(&xi.v) + self.translation.cross(&rw),
            omega: rw,
        }
    }

    /// The errors of thesis §2.8 with `self` the actual pose g_a and `estimate` the estimate g_e.
    pub fn error_to(&self, estimate: &Self) -> PoseError<T> {
        PoseError {
            rotation: estimate.rotation.angle_to(&self.rotation),
            translation: (estimate.translation - self.translation).norm(),
        }
    }

    /// Re-orthonormalizes the rotation part (after many compositions in low precision).
    pub fn renormalized(&self) -> Self {
        Self {
            rotation: SO3::from_matrix_nearest(self.rotation.matrix()).unwrap_or(self.rotation),
            translation: self.translation,
        }
    }

    /// Interpolates along the geodesic of the body-frame log: self·exp(t·log(self⁻¹·other)).
    pub fn interpolate(&self, other: &Self, t: T) -> Self {
        *self * Self::exp(&(self.inverse() * *other).log().scale(t))
    }
}

impl<T: Real> core::ops::Mul for SE3<T> {
    type Output = SE3<T>;
    /// g1·g2 = (R1 R2, R1 p2 + p1).
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        Self {
            rotation: self.rotation * rhs.rotation,
            translation: self.rotation.act(&rhs.translation) + self.translation,
        }
    }
}

impl<T: Real> core::ops::Mul<Point3<T>> for SE3<T> {
    type Output = Point3<T>;
    #[inline]
    fn mul(self, rhs: Point3<T>) -> Point3<T> {
        self.transform_point(&rhs)
    }
}
