//! [`AnySurface`]: every surface type of the model format, as one enum (so that foot-point
//! solvers can dispatch to closed forms without dynamic casts), and [`CustomSurface`]: a
//! surface type of the user's own, behind an `Arc<dyn Surface>`.

use crate::analytic::{Cone, Cylinder, EvenAsphere, Helicoid, Paraboloid, Plane, Sphere, Torus};
use crate::nurbs::NurbsSurface;
use crate::surface::{Derivatives, Domain, Surface};
use crate::swept::{Extrusion, Revolution};
use lie::Subalgebra;
use nalgebra::Vector3;
use std::sync::Arc;

/// A surface type defined outside this crate: any [`Surface`] implementation, shared. Foot
/// points on it are found by the seeded Newton iteration of `homing` (seeds from a sampled grid
/// of its domain, so give it a bounded domain or trim the face); its symmetry subalgebra is the
/// one it reports. It is written to the model JSON as `{"type": "custom", "name": …}`, which
/// cannot be read back: build models with custom surfaces in code.
#[derive(Clone)]
pub struct CustomSurface {
    name: String,
    surface: Arc<dyn Surface>,
}

impl CustomSurface {
    /// A custom surface with a descriptive name.
    pub fn new(name: impl Into<String>, surface: Arc<dyn Surface>) -> Self {
        Self {
            name: name.into(),
            surface,
        }
    }
    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The surface.
    pub fn surface(&self) -> &Arc<dyn Surface> {
        &self.surface
    }
}

impl core::fmt::Debug for CustomSurface {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("CustomSurface")
            .field("name", &self.name)
            .field("surface", &self.surface)
            .finish()
    }
}

/// Two custom surfaces are equal when they share the same surface object.
impl PartialEq for CustomSurface {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && Arc::ptr_eq(&self.surface, &other.surface)
    }
}

impl Surface for CustomSurface {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        self.surface.derivatives(u, v)
    }
    fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        self.surface.point(u, v)
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        self.surface.normal(u, v)
    }
    fn domain(&self) -> Domain {
        self.surface.domain()
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        self.surface.symmetry(l)
    }
    fn size(&self) -> f64 {
        self.surface.size()
    }
}

/// Any surface of the model format, or a [`CustomSurface`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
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
    /// A surface type of the user's own.
    Custom(CustomSurface),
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
            AnySurface::Custom($s) => $e,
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
            AnySurface::Custom(_) => "custom",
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
