//! Swept surfaces built on a curve: the extrusion (tabulated surface) of a planar curve and the
//! surface of revolution of a planar profile (thesis Fig. 4.1, rows 5 and 6).

use crate::error::{Error, Result};
use crate::nurbs::NurbsCurve;
use crate::surface::{Derivatives, Domain, Interval, Surface};
use core::f64::consts::TAU;
use lie::Subalgebra;
use nalgebra::Vector3;

/// The extrusion of a curve c(u) of the local xy-plane along +z: ψ(u, v) = c(u) + v e_z;
/// natural normal c'(u) × e_z (to the right of the curve's direction).
#[derive(Debug, Clone, PartialEq)]
pub struct Extrusion {
    curve: NurbsCurve,
}

impl Extrusion {
    /// Extrudes a curve that lies in the local xy-plane (z = 0).
    pub fn new(curve: NurbsCurve) -> Result<Self> {
        if curve.control_points().iter().any(|p| p.z != 0.0) {
            return Err(Error::Invalid {
                what: "extrusion curve",
                message: "must lie in the local xy-plane (z = 0)".into(),
            });
        }
        Ok(Self { curve })
    }
    /// The swept curve.
    pub fn curve(&self) -> &NurbsCurve {
        &self.curve
    }
}

impl Surface for Extrusion {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let c = self.curve.eval(u);
        let z = Vector3::zeros();
        Derivatives {
            point: c.point + Vector3::z() * v,
            du: c.d1,
            dv: Vector3::z(),
            duu: c.d2,
            duv: z,
            dvv: z,
        }
    }
    fn domain(&self) -> Domain {
        Domain {
            u: self.curve.domain(),
            v: Interval::unbounded(),
            periodic_u: self.curve.is_closed(),
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::extrusion(&Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        crate::nurbs::curve_size(&self.curve)
    }
}

/// The surface of revolution about the local z-axis of a profile (x(v), 0, z(v)) in the local
/// xz-plane with x ≥ 0: ψ(u, v) = (x(v) cos u, x(v) sin u, z(v)), u ∈ [0, 2π) the angle;
/// natural normal ψ_u × ψ_v, away from the axis where the profile rises (z' > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    profile: NurbsCurve,
}

impl Revolution {
    /// Revolves a profile of the local xz-plane (y = 0, x ≥ 0).
    pub fn new(profile: NurbsCurve) -> Result<Self> {
        if profile
            .control_points()
            .iter()
            .any(|p| p.y != 0.0 || p.x < 0.0)
        {
            return Err(Error::Invalid {
                what: "revolution profile",
                message: "must lie in the local xz-plane with x ≥ 0".into(),
            });
        }
        Ok(Self { profile })
    }
    /// The profile.
    pub fn profile(&self) -> &NurbsCurve {
        &self.profile
    }
}

impl Surface for Revolution {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let c = self.profile.eval(v);
        let (s, co) = u.sin_cos();
        let (x, z) = (c.point.x, c.point.z);
        let (x1, z1) = (c.d1.x, c.d1.z);
        let (x2, z2) = (c.d2.x, c.d2.z);
        Derivatives {
            point: Vector3::new(x * co, x * s, z),
            du: Vector3::new(-x * s, x * co, 0.0),
            dv: Vector3::new(x1 * co, x1 * s, z1),
            duu: Vector3::new(-x * co, -x * s, 0.0),
            duv: Vector3::new(-x1 * s, x1 * co, 0.0),
            dvv: Vector3::new(x2 * co, x2 * s, z2),
        }
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, TAU),
            v: self.profile.domain(),
            periodic_u: true,
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::revolution(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        crate::nurbs::curve_size(&self.profile)
    }
}
