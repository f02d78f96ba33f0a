use crate::error::{Error, Result};
use crate::surface::{Derivatives, Domain, Interval, Surface};
use lie::Subalgebra;
use nalgebra::Vector3;

/// The even asphere of optics (the aspheric surfaces of `symmetric-localization-convergence.txt`):
/// z(r) = c r² / (1 + √(1 − (1 + k) c² r²)) + Σ_j A_{2j} r^{2j} (j ≥ 2), with vertex curvature
/// c = 1/R, conic constant k and coefficients A4, A6, …; ψ(u, v) = (u, v, z(√(u² + v²))) on the
/// square |u|, |v| ≤ a (semi-aperture a). Natural normal on the convex side of a surface with
/// c > 0: (z_x, z_y, −1) normalized. k = −1 with no coefficients is the paraboloid p = R.
#[derive(Debug, Clone, PartialEq)]
pub struct EvenAsphere {
    vertex_radius: f64,
    curvature: f64,
    conic: f64,
    coefficients: Vec<f64>,
    semi_aperture: f64,
}

impl EvenAsphere {
    /// An asphere with vertex radius R (≠ 0, sign gives the side), conic constant k, the
    /// coefficients of r⁴, r⁶, … and the half width a of the square parameter domain.
    pub fn new(
        vertex_radius: f64,
        conic: f64,
        coefficients: Vec<f64>,
        semi_aperture: f64,
    ) -> Result<Self> {
        let bad = |what: &'static str, message: String| Err(Error::Invalid { what, message });
        if !(vertex_radius.is_finite() && vertex_radius != 0.0) {
            return bad(
                "asphere vertex radius",
                format!("must be finite and non-zero, got {vertex_radius}"),
            );
        }
        if !conic.is_finite() || coefficients.iter().any(|a| !a.is_finite()) {
            return bad("asphere coefficients", "must be finite".into());
        }
        if !(semi_aperture.is_finite() && semi_aperture > 0.0) {
            return bad(
                "asphere semi-aperture",
                format!("must be positive, got {semi_aperture}"),
            );
        }
        let c = 1.0 / vertex_radius;
        let kk = (1.0 + conic) * c * c;
        let s_max = 2.0 * semi_aperture * semi_aperture;
        if kk > 0.0 && kk * s_max >= 1.0 {
            return bad(
                "asphere semi-aperture",
                format!(
                    "the conic is undefined beyond r = {:.6}; reduce the aperture below {:.6}",
                    1.0 / kk.sqrt(),
                    1.0 / (2.0 * kk).sqrt()
                ),
            );
        }
        Ok(Self {
            vertex_radius,
            curvature: c,
            conic,
            coefficients,
            semi_aperture,
        })
    }

    /// The sag z as a function of s = r², with dz/ds and d²z/ds².
    pub fn sag(&self, s: f64) -> (f64, f64, f64) {
        let c = self.curvature;
        let kk = (1.0 + self.conic) * c * c;
        let w = (1.0 - kk * s).max(f64::MIN_POSITIVE).sqrt();
        let mut z = c * s / (1.0 + w);
        let mut dz = c / (2.0 * w);
        let mut ddz = c * kk / (4.0 * w * w * w);
        // Σ A_{2j} s^j for j = 2, 3, … (pw = s^(j−2)).
        let mut pw = 1.0;
        for (i, a) in self.coefficients.iter().enumerate() {
            let j = (i + 2) as f64;
            ddz += a * j * (j - 1.0) * pw;
            dz += a * j * pw * s;
            z += a * pw * s * s;
            pw *= s;
        }
        (z, dz, ddz)
    }

    /// The vertex curvature c = 1/R.
    pub fn curvature(&self) -> f64 {
        self.curvature
    }

    /// The vertex radius R = 1/c.
    pub fn vertex_radius(&self) -> f64 {
        self.vertex_radius
    }

    /// The semi-aperture a.
    pub fn semi_aperture(&self) -> f64 {
        self.semi_aperture
    }

    /// The conic constant k.
    pub fn conic(&self) -> f64 {
        self.conic
    }

    /// The polynomial coefficients A4, A6, ….
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }
}

impl Surface for EvenAsphere {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let s = u * u + v * v;
        let (z, d1, d2) = self.sag(s);
        Derivatives {
            point: Vector3::new(u, v, z),
            du: Vector3::new(1.0, 0.0, 2.0 * u * d1),
            dv: Vector3::new(0.0, 1.0, 2.0 * v * d1),
            duu: Vector3::new(0.0, 0.0, 2.0 * d1 + 4.0 * u * u * d2),
            duv: Vector3::new(0.0, 0.0, 4.0 * u * v * d2),
            dvv: Vector3::new(0.0, 0.0, 2.0 * d1 + 4.0 * v * v * d2),
        }
    }
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        let (_, d1, _) = self.sag(u * u + v * v);
        Some(Vector3::new(2.0 * u * d1, 2.0 * v * d1, -1.0).normalize())
    }
    fn domain(&self) -> Domain {
        let a = self.semi_aperture;
        Domain {
            u: Interval::new(-a, a),
            v: Interval::new(-a, a),
            periodic_u: false,
            periodic_v: false,
        }
    }
    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::revolution(&Vector3::zeros(), &Vector3::z(), l)
    }
    fn size(&self) -> f64 {
        self.semi_aperture
    }
}
