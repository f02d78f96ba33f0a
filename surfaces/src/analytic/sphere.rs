use crate::error::Result;
use crate::limits::positive;
use crate::surface::{Derivatives, Domain, Interval, Surface};
use core::f64::consts::{FRAC_PI_2, TAU};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The sphere of radius r about the local origin: ψ(u, v) = r (cos v cos u, cos v sin u, sin v),
/// u ∈ [0, 2π) the longitude, v ∈ [−π/2, π/2] the latitude; natural normal outward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    radius: f64,
}

impl Sphere {
    /// A sphere of positive radius.
    pub fn new(radius: f64) -> Result<Self> {
        Ok(Self {
            radius: positive("sphere radius", radius)?,
        })
    }
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Surface for Sphere {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let r = self.radius;
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        Derivatives {
            point: Vector3::new(cv * cu, cv * su, sv) * r,
            du: Vector3::new(-cv * su, cv * cu, 0.0) * r,
            dv: Vector3::new(-sv * cu, -sv * su, cv) * r,
            duu: Vector3::new(-cv * cu, -cv * su, 0.0) * r,
            duv: Vector3::new(sv * su, -sv * cu, 0.0) * r,
            dvv: Vector3::new(-cv * cu, -cv * su, -sv) * r,
        }
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        Some(direction(u, v))
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, TAU),
            v: Interval::new(-FRAC_PI_2, FRAC_PI_2),
            periodic_u: true,
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::sphere(&Vector3::zeros(), l)
    }
    fn size(&self) -> f64 {
        self.radius
    }
}

/// The unit vector of longitude u and latitude v: (cos v cos u, cos v sin u, sin v) (a sphere's
/// normal, a torus's about its tube's center circle).
pub(crate) fn direction(u: f64, v: f64) -> Vector3<f64> {
    let (su, cu) = u.sin_cos();
    let (sv, cv) = v.sin_cos();
    Vector3::new(cv * cu, cv * su, sv)
}
