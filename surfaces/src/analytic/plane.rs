use crate::surface::{Derivatives, Domain, Surface};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The plane z = 0 of its local frame, ψ(u, v) = (u, v, 0), natural normal +z.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Plane;

impl Surface for Plane {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let z = Vector3::zeros();
        Derivatives {
            point: Vector3::new(u, v, 0.0),
            du: Vector3::x(),
            dv: Vector3::y(),
            duu: z,
            duv: z,
            dvv: z,
        }
    }
    fn normal(&self, _u: f64, _v: f64) -> Option<Vector3<f64>> {
        Some(Vector3::z())
    }
    fn domain(&self) -> Domain {
        Domain::unbounded()
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        1.0
    }
}
