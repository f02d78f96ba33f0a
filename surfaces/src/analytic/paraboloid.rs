use crate::error::Result;
use crate::limits::positive;
use crate::surface::{Derivatives, Domain, Surface};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The paraboloid x² + y² = 2pz with vertex at the local origin and axis +z
/// (`symmetric-localization-convergence.txt`, Section 4): ψ(u, v) = (u, v, (u² + v²)/(2p));
/// natural normal on the convex side, (x/p, y/p, −1) normalized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paraboloid {
    p: f64,
}

impl Paraboloid {
    /// A paraboloid with positive parameter p (focal length p/2).
    pub fn new(p: f64) -> Result<Self> {
        Ok(Self {
            p: positive("paraboloid p", p)?,
        })
    }
    /// p.
    pub fn p(&self) -> f64 {
        self.p
    }
}

impl Surface for Paraboloid {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let p = self.p;
        let k = 1.0 / p;
        Derivatives {
            point: Vector3::new(u, v, (u * u + v * v) * 0.5 * k),
            du: Vector3::new(1.0, 0.0, u * k),
            dv: Vector3::new(0.0, 1.0, v * k),
            duu: Vector3::new(0.0, 0.0, k),
            duv: Vector3::zeros(),
            dvv: Vector3::new(0.0, 0.0, k),
        }
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        Some(Vector3::new(u / self.p, v / self.p, -1.0).normalize())
    }
    fn domain(&self) -> Domain {
        Domain::unbounded()
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::revolution(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        self.p
    }
}
