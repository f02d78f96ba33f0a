use crate::error::Result;
use crate::limits::positive;
use crate::surface::{Derivatives, Domain, Interval, Surface};
use core::f64::consts::TAU;
use lie::Subalgebra;
use nalgebra::Vector3;

/// The torus about the local z-axis with major radius R and minor radius r:
/// ψ(u, v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v); natural normal outward.
/// A ring torus has r < R; a horn or spindle torus (r ≥ R, as STEP's TOROIDAL_SURFACE and
/// DEGENERATE_TOROIDAL_SURFACE allow) crosses its axis where R + r cos v = 0: its outer
/// "apple" is R + r cos v ≥ 0, the inner "lemon" the rest (there `normal` is the direction
/// away from the tube's centre circle, the opposite of ψ_u × ψ_v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torus {
    major: f64,
    minor: f64,
}

impl Torus {
    /// A torus of positive radii: a ring torus when minor < major, else a horn or spindle
    /// torus.
    pub fn new(major: f64, minor: f64) -> Result<Self> {
        let major = positive("torus major radius", major)?;
        let minor = positive("torus minor radius", minor)?;
        Ok(Self { major, minor })
    }

    /// Whether the torus crosses its axis (minor ≥ major: a horn or spindle torus).
    pub fn is_spindle(&self) -> bool {
        self.minor >= self.major
    }
    /// R.
    pub fn major_radius(&self) -> f64 {
        self.major
    }
    /// r.
    pub fn minor_radius(&self) -> f64 {
        self.minor
    }
}

impl Surface for Torus {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let (r0, r) = (self.major, self.minor);
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        let rho = r0 + r * cv;
        Derivatives {
            point: Vector3::new(rho * cu, rho * su, r * sv),
            du: Vector3::new(-rho * su, rho * cu, 0.0),
            dv: Vector3::new(-r * sv * cu, -r * sv * su, r * cv),
            duu: Vector3::new(-rho * cu, -rho * su, 0.0),
            duv: Vector3::new(r * sv * su, -r * sv * cu, 0.0),
            dvv: Vector3::new(-r * cv * cu, -r * cv * su, -r * sv),
        }
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        Some(super::sphere::direction(u, v))
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, TAU),
            v: Interval::new(0.0, TAU),
            periodic_u: true,
            periodic_v: true,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::revolution(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        self.major + self.minor
    }
}
