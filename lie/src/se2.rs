//! SE(2): planar rigid motions, used by 2.5D localization (thesis Chapter 5, Algorithm 13).
//! Twist order (v_x, v_y, ω), right perturbations g·exp(ξ̂), as for SE(3).

use crate::scalar::{lit, Real};
use crate::se3::SE3;
use crate::series::{half_cot, one_minus_cos_over_sq, sinc};
use crate::so2::SO2;
use crate::so3::SO3;
use nalgebra::{Matrix3, Vector2, Vector3};

/// A planar twist (v, ω) ∈ se(2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist2<T: Real> {
    /// Linear part.
    pub v: Vector2<T>,
    /// Angular part (about the plane normal, counter-clockwise positive).
    pub omega: T,
}

impl<T: Real> Twist2<T> {
    /// From the parts.
    pub fn new(v: Vector2<T>, omega: T) -> Self {
        Self { v, omega }
    }

    /// The coordinate vector (v_x, v_y, ω).
    pub fn to_vector(&self) -> Vector3<T> {
        Vector3::new(self.v.x, self.v.y, self.omega)
    }

    /// From the coordinate vector (v_x, v_y, ω).
    pub fn from_vector(x: &Vector3<T>) -> Self {
        Self {
            v: Vector2::new(x[0], x[1]),
            omega: x[2],
        }
    }

    /// The 3×3 hat [[0, −ω, v_x], [ω, 0, v_y], [0, 0, 0]].
    pub fn hat(&self) -> Matrix3<T> {
        let z = T::zero();
        Matrix3::new(z, -self.omega, self.v.x, self.omega, z, self.v.y, z, z, z)
    }
}

/// A planar rigid motion g = (R(θ), p): x ↦ R x + p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SE2<T: Real> {
    rotation: SO2<T>,
    translation: Vector2<T>,
}

impl<T: Real> Default for SE2<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> SE2<T> {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            rotation: SO2::identity(),
            translation: Vector2::zeros(),
        }
    }

    /// From the rotation angle and the translation.
    pub fn new(theta: T, p: Vector2<T>) -> Self {
        Self {
            rotation: SO2::from_angle(theta),
            translation: p,
        }
    }

    /// From parts.
    pub fn from_parts(rotation: SO2<T>, translation: Vector2<T>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The rotation.
    pub fn rotation(&self) -> &SO2<T> {
        &self.rotation
    }

    /// The translation.
    pub fn translation(&self) -> &Vector2<T> {
        &self.translation
    }

    /// The exponential: R = R(ω), p = V v with V = [[A, −B], [B, A]], A = sin ω/ω,
    /// B = (1 − cos ω)/ω.
    pub fn exp(xi: &Twist2<T>) -> Self {
        let a = sinc(xi.omega);
        let b = one_minus_cos_over_sq(xi.omega) * xi.omega;
        let p = Vector2::new(a * xi.v.x - b * xi.v.y, b * xi.v.x + a * xi.v.y);
        Self {
            rotation: SO2::from_angle(xi.omega),
            translation: p,
        }
    }

    /// The logarithm, ω ∈ (−π, π], v = V⁻¹ p with V⁻¹ = [[h, ω/2], [−ω/2, h]], h = (ω/2)cot(ω/2).
    pub fn log(&self) -> Twist2<T> {
        let w = self.rotation.angle();
        let h = half_cot(w);
        let hw = w * lit::<T>(0.5);
        let p = self.translation;
        Twist2 {
            v: Vector2::new(h * p.x + hw * p.y, -hw * p.x + h * p.y),
            omega: w,
        }
    }

    /// The inverse.
    pub fn inverse(&self) -> Self {
        let ri = self.rotation.inverse();
        Self {
            translation: -ri.act(&self.translation),
            rotation: ri,
        }
    }

    /// g·x.
    #[inline]
    pub fn act_point(&self, x: &Vector2<T>) -> Vector2<T> {
        self.rotation.act(x) + self.translation
    }

    /// R v.
    #[inline]
    pub fn act_vector(&self, v: &Vector2<T>) -> Vector2<T> {
        self.rotation.act(v)
    }

    /// Ad_g = [[R, (p_y, −p_x)ᵀ], [0, 1]] on (v, ω).
    pub fn adjoint(&self) -> Matrix3<T> {
        let r = self.rotation.matrix();
        let p = self.translation;
        Matrix3::new(
            r[(0, 0)],
            r[(0, 1)],
            p.y,
            r[(1, 0)],
            r[(1, 1)],
            -p.x,
            T::zero(),
            T::zero(),
            T::one(),
        )
    }

    /// The 3×3 homogeneous matrix.
    pub fn to_homogeneous(&self) -> Matrix3<T> {
        let r = self.rotation.matrix();
        let p = self.translation;
        Matrix3::new(
            r[(0, 0)],
            r[(0, 1)],
            p.x,
            r[(1, 0)],
            r[(1, 1)],
            p.y,
            T::zero(),
            T::zero(),
            T::one(),
        )
    }

    /// The planar motion as a motion of space: rotation about z and translation in the xy-plane
    /// (2.5D localization with sections at a probe height, thesis Chapter 5).
    pub fn to_se3(&self) -> SE3<T> {
        let (c, s) = (self.rotation.cos(), self.rotation.sin());
        let z = T::zero();
        let r = Matrix3::new(c, -s, z, s, c, z, z, z, T::one());
        SE3::from_parts(
            SO3::from_matrix_unchecked(r),
            Vector3::new(self.translation.x, self.translation.y, z),
        )
    }
}

impl<T: Real> core::ops::Mul for SE2<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self {
            rotation: self.rotation * o.rotation,
            translation: self.rotation.act(&o.translation) + self.translation,
        }
    }
}
