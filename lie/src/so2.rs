//! SO(2): planar rotations, stored as (cos θ, sin θ) (thesis Chapter 5).

use crate::error::{check_finite, Error, Result};
use crate::scalar::Real;
use nalgebra::{Matrix2, Vector2};

/// A planar rotation by θ, stored as the unit complex number (cos θ, sin θ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SO2<T: Real> {
    c: T,
    s: T,
}

impl<T: Real> Default for SO2<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> SO2<T> {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            c: T::one(),
            s: T::zero(),
        }
    }

    /// The rotation by `theta` radians (= exp(θ)).
    pub fn from_angle(theta: T) -> Self {
        let (s, c) = theta.sin_cos();
        Self { c, s }
    }

    /// From (cos, sin), normalized; errors for a zero or non-finite pair.
    pub fn from_cos_sin(c: T, s: T) -> Result<Self> {
        check_finite("rotation (cos, sin)", &[c, s])?;
        let n = (c * c + s * s).sqrt();
        if n == T::zero() {
            return Err(Error::ZeroDirection {
                what: "rotation (cos, sin)",
            });
        }
        Ok(Self { c: c / n, s: s / n })
    }

    /// The angle θ ∈ (−π, π] (= log).
    pub fn angle(&self) -> T {
        self.s.atan2(self.c)
    }

    /// cos θ.
    pub fn cos(&self) -> T {
        self.c
    }

    /// sin θ.
    pub fn sin(&self) -> T {
        self.s
    }

    /// The 2×2 matrix.
    pub fn matrix(&self) -> Matrix2<T> {
        Matrix2::new(self.c, -self.s, self.s, self.c)
    }

    /// The inverse rotation.
    pub fn inverse(&self) -> Self {
        Self {
            c: self.c,
            s: -self.s,
        }
    }

    /// Rotates a vector.
    #[inline]
    pub fn act(&self, x: &Vector2<T>) -> Vector2<T> {
        Vector2::new(self.c * x.x - self.s * x.y, self.s * x.x + self.c * x.y)
    }
}

impl<T: Real> core::ops::Mul for SO2<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self {
            c: self.c * o.c - self.s * o.s,
            s: self.s * o.c + self.c * o.s,
        }
    }
}
