//! [`AnySurface`]: every surface type of the model format, as one enum (so that foot-point
//! solvers can dispatch to closed forms without dynamic casts).

use crate::analytic::{Cone, Cylinder, EvenAsphere, Helicoid, Paraboloid, Plane, Sphere, Torus};
use crate::nurbs::NurbsSurface;
use crate::surface::{Derivatives, Domain, Surface};
use crate::swept::{Extrusion, Revolution};
use lie::Subalgebra;
use nalgebra::Vector3;

/// Any surface of the model format.
#[derive(Debug, Clone, PartialEq)]
pub enum AnySurface {
    /// A plane.
    Plane(Plane),
    /// A sphere.
    Sphere(Sphere),
    /// A cylinder.
    Cylinder(Cylinder),
    /// A cone.
    Cone(Cone),
    /// A torus.
    Torus(Torus),
    /// A paraboloid x² + y² = 2pz.
    Paraboloid(Paraboloid),
    /// An even asphere.
    Asphere(EvenAsphere),
    /// A helicoid.
    Helicoid(Helicoid),
    /// An extrusion of a planar curve.
    Extrusion(Extrusion),
    /// A surface of revolution.
    Revolution(Revolution),
    /// A B-spline or NURBS surface.
    Nurbs(NurbsSurface),
}

macro_rules! dispatch {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            AnySurface::Plane($s) => $e,
            AnySurface::Sphere($s) => $e,
            AnySurface::Cylinder($s) => $e,
            AnySurface::Cone($s) => $e,
            AnySurface::Torus($s) => $e,
            AnySurface::Paraboloid($s) => $e,
            AnySurface::Asphere($s) => $e,
            AnySurface::Helicoid($s) => $e,
            AnySurface::Extrusion($s) => $e,
            AnySurface::Revolution($s) => $e,
            AnySurface::Nurbs($s) => $e,
        }
    };
}

impl AnySurface {
    /// The `type` name of the model format.
    pub fn type_name(&self) -> &'static str {
        match self {
            AnySurface::Plane(_) => "plane",
            AnySurface::Sphere(_) => "sphere",
            AnySurface::Cylinder(_) => "cylinder",
            AnySurface::Cone(_) => "cone",
            AnySurface::Torus(_) => "torus",
            AnySurface::Paraboloid(_) => "paraboloid",
            AnySurface::Asphere(_) => "asphere",
            AnySurface::Helicoid(_) => "helicoid",
            AnySurface::Extrusion(_) => "extrusion",
            AnySurface::Revolution(_) => "revolution",
            AnySurface::Nurbs(_) => "nurbs",
        }
    }
}

impl Surface for AnySurface {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        dispatch!(self, s => s.derivatives(u, v))
    }
    fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        dispatch!(self, s => s.point(u, v))
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        dispatch!(self, s => s.normal(u, v))
    }
    fn domain(&self) -> Domain {
        dispatch!(self, s => s.domain())
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        dispatch!(self, s => s.symmetry(l))
    }
    fn size(&self) -> f64 {
        dispatch!(self, s => s.size())
    }
}
