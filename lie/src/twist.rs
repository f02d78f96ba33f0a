//! Twists ξ = (v, ω) ∈ se(3) ≅ R⁶, translation first (thesis eq. 2.3).

use crate::scalar::Real;
use crate::so3::hat;
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

/// A twist ξ = (v, ω): `v` the linear (translation) part, `omega` the angular part.
/// The thesis's ξ1..ξ3 are `v`, ξ4..ξ6 are `omega`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist<T: Real> {
    /// Linear part v.
    pub v: Vector3<T>,
    /// Angular part ω.
    pub omega: Vector3<T>,
}

impl<T: Real> Default for Twist<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> Twist<T> {
    /// A twist from its two parts.
    pub fn new(v: Vector3<T>, omega: Vector3<T>) -> Self {
        Self { v, omega }
    }

    /// The zero twist.
    pub fn zero() -> Self {
        Self {
            v: Vector3::zeros(),
            omega: Vector3::zeros(),
        }
    }

    /// The i-th canonical basis twist ξ_{i+1} of the thesis (0..3 translations, 3..6 rotations).
    /// Indices above 5 give the zero twist.
    pub fn basis(i: usize) -> Self {
        let mut x = Vector6::zeros();
        if i < 6 {
            x[i] = T::one();
        }
        Self::from_vector(&x)
    }

    /// From the coordinate vector (v1, v2, v3, ω1, ω2, ω3).
    pub fn from_vector(x: &Vector6<T>) -> Self {
        Self {
            v: Vector3::new(x[0], x[1], x[2]),
            omega: Vector3::new(x[3], x[4], x[5]),
        }
    }

    /// The coordinate vector (v1, v2, v3, ω1, ω2, ω3).
    pub fn to_vector(&self) -> Vector6<T> {
        Vector6::new(
            self.v.x,
            self.v.y,
            self.v.z,
            self.omega.x,
            self.omega.y,
            self.omega.z,
        )
    }

    /// The hat ξ̂ = [[ω̂, v], [0, 0]] ∈ se(3) (4×4).
    pub fn hat(&self) -> Matrix4<T> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat(&self.omega));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.v);
        m
    }

    /// The vee of a 4×4 matrix of se(3) (uses its skew rotational block and last column).
    pub fn vee(m: &Matrix4<T>) -> Self {
        let r = m.fixed_view::<3, 3>(0, 0).into_owned();
        Self {
            v: m.fixed_view::<3, 1>(0, 3).into_owned(),
            omega: crate::so3::vee(&r),
        }
    }

    /// ad_ξ = [[ω̂, v̂], [0, ω̂]]: the Lie bracket as a matrix, ad_ξ η = [ξ, η].
    pub fn ad(&self) -> Matrix6<T> {
        let w = hat(&self.omega);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hat(&self.v));
        m
    }

    /// The Lie bracket [ξ, η] = (ω × v' − ω' × v, ω × ω').
    pub fn bracket(&self, other: &Self) -> Self {
        Self {
            v: self.omega.cross(&other.v) - other.omega.cross(&self.v),
            omega: self.omega.cross(&other.omega),
        }
    }

    /// Scales the twist.
    pub fn scale(&self, s: T) -> Self {
        Self {
            v: self.v * s,
            omega: self.omega * s,
        }
    }

    /// The norm under the metric ‖ξ‖² = ‖v‖² + L²‖ω‖² with characteristic length L.
    pub fn norm_with_length(&self, length_scale: T) -> T {
        (self.v.norm_squared() + length_scale * length_scale * self.omega.norm_squared()).sqrt()
    }

    /// The pitch h = (ω·v)/‖ω‖² of the screw (None for a pure translation).
    pub fn pitch(&self) -> Option<T> {
        let w2 = self.omega.norm_squared();
        (w2 > T::zero()).then(|| self.omega.dot(&self.v) / w2)
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.v
            .iter()
            .chain(self.omega.iter())
            .all(|x| x.is_finite())
    }
}

impl<T: Real> core::ops::Add for Twist<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            omega: self.omega + o.omega,
        }
    }
}

impl<T: Real> core::ops::Sub for Twist<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            omega: self.omega - o.omega,
        }
    }
}

impl<T: Real> core::ops::Neg for Twist<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            omega: -self.omega,
        }
    }
}

impl<T: Real> core::ops::Mul<T> for Twist<T> {
    type Output = Self;
    fn mul(self, s: T) -> Self {
        self.scale(s)
    }
}
