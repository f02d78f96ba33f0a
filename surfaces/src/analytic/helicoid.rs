use crate::error::{Error, Result};
use crate::surface::{Derivatives, Domain, Surface};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The helicoid about the local z-axis with pitch h (advance per radian):
/// ψ(u, v) = (v cos u, v sin u, h u), u the turning angle, v the signed distance from the axis.
/// Its symmetry is the screw (h e_z, e_z) (thesis Example 4.2.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helicoid {
    pitch: f64,
}

impl Helicoid {
    /// A helicoid with non-zero finite pitch.
    pub fn new(pitch: f64) -> Result<Self> {
        if !(pitch.is_finite() && pitch != 0.0) {
            return Err(Error::Invalid {
                what: "helicoid pitch",
                message: format!("must be finite and non-zero, got {pitch}"),
            });
        }
        Ok(Self { pitch })
    }
    /// h.
    pub fn pitch(&self) -> f64 {
        self.pitch
    }
}

impl Surface for Helicoid {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let (s, c) = u.sin_cos();
        Derivatives {
            point: Vector3::new(v * c, v * s, self.pitch * u),
            du: Vector3::new(-v * s, v * c, self.pitch),
            dv: Vector3::new(c, s, 0.0),
            duu: Vector3::new(-v * c, -v * s, 0.0),
            duv: Vector3::new(-s, c, 0.0),
            dvv: Vector3::zeros(),
        }
    }
    fn domain(&self) -> Domain {
        Domain::unbounded()
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::helicoid(&Vector3::zeros(), &Vector3::z(), self.pitch, l)
    }
    fn size(&self) -> f64 {
        self.pitch.abs()
    }
}
