use crate::error::{Error, Result};
use crate::surface::{Derivatives, Domain, Interval, Surface};
use core::f64::consts::{FRAC_PI_2, TAU};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The cone with apex at the local origin, axis +z into the cone and half angle α:
/// ψ(u, v) = v (sin α cos u, sin α sin u, cos α), v ≥ 0 the distance from the apex along a
/// generator; natural normal away from the axis, (cos α cos u, cos α sin u, −sin α).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    half_angle: f64,
    sin: f64,
    cos: f64,
}

impl Cone {
    /// A cone of half angle α ∈ (0, π/2) radians.
    pub fn new(half_angle: f64) -> Result<Self> {
        if !(half_angle.is_finite() && half_angle > 0.0 && half_angle < FRAC_PI_2) {
            return Err(Error::Invalid {
                what: "cone half angle",
                message: format!(
                    "must lie strictly between 0° and 90°, got {}°",
                    half_angle.to_degrees()
                ),
            });
        }
        let (sin, cos) = half_angle.sin_cos();
        Ok(Self {
            half_angle,
            sin,
            cos,
        })
    }
    /// The half angle α in radians.
    pub fn half_angle(&self) -> f64 {
        self.half_angle
    }
}

impl Surface for Cone {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let (s, c) = u.sin_cos();
        let (sa, ca) = (self.sin, self.cos);
        Derivatives {
            point: Vector3::new(sa * c, sa * s, ca) * v,
            du: Vector3::new(-sa * s, sa * c, 0.0) * v,
            dv: Vector3::new(sa * c, sa * s, ca),
            duu: Vector3::new(-sa * c, -sa * s, 0.0) * v,
            duv: Vector3::new(-sa * s, sa * c, 0.0),
            dvv: Vector3::zeros(),
        }
    }
    fn normal(&self, u: f64, _v: f64) -> Option<Vector3<f64>> {
        let (s, c) = u.sin_cos();
        Some(Vector3::new(self.cos * c, self.cos * s, -self.sin))
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, TAU),
            v: Interval::new(0.0, f64::INFINITY),
            periodic_u: true,
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::revolution(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        1.0
    }
}
