use crate::error::Result;
use crate::limits::positive;
use crate::surface::{Derivatives, Domain, Interval, Surface};
use core::f64::consts::TAU;
use lie::Subalgebra;
use nalgebra::Vector3;

/// The cylinder of radius r about the local z-axis: ψ(u, v) = (r cos u, r sin u, v);
/// natural normal away from the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    radius: f64,
}

impl Cylinder {
    /// A cylinder of positive radius.
    pub fn new(radius: f64) -> Result<Self> {
        Ok(Self {
            radius: positive("cylinder radius", radius)?,
        })
    }
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Surface for Cylinder {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let r = self.radius;
        let (s, c) = u.sin_cos();
        let z = Vector3::zeros();
        Derivatives {
            point: Vector3::new(r * c, r * s, v),
            du: Vector3::new(-r * s, r * c, 0.0),
            dv: Vector3::z(),
            duu: Vector3::new(-r * c, -r * s, 0.0),
            duv: z,
            dvv: z,
        }
    }
    fn normal(&self, u: f64, _v: f64) -> Option<Vector3<f64>> {
        let (s, c) = u.sin_cos();
        Some(Vector3::new(c, s, 0.0))
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, TAU),
            v: Interval::unbounded(),
            periodic_u: true,
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::cylinder(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        self.radius
    }
}
