//! The [`Surface`] trait: a regular parametric surface ψ(u, v) in its local frame.

use lie::Subalgebra;
use nalgebra::Vector3;

/// ψ and its partial derivatives up to second order at (u, v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives {
    /// ψ(u, v).
    pub point: Vector3<f64>,
    /// ∂ψ/∂u.
    pub du: Vector3<f64>,
    /// ∂ψ/∂v.
    pub dv: Vector3<f64>,
    /// ∂²ψ/∂u².
    pub duu: Vector3<f64>,
    /// ∂²ψ/∂u∂v.
    pub duv: Vector3<f64>,
    /// ∂²ψ/∂v².
    pub dvv: Vector3<f64>,
}

/// A closed interval of a parameter; either end may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Interval {
    /// [min, max].
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// (−∞, ∞).
    pub const fn unbounded() -> Self {
        Self {
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
        }
    }

    /// True when both ends are finite.
    pub fn is_bounded(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// Clamps t into the interval.
    pub fn clamp(&self, t: f64) -> f64 {
        t.max(self.min).min(self.max)
    }

    /// True when t lies in the interval (with slack `eps`).
    pub fn contains(&self, t: f64, eps: f64) -> bool {
        t >= self.min - eps && t <= self.max + eps
    }

    /// The middle of a bounded interval, 0 (the origin of the parameter) of an unbounded one.
    pub fn middle(&self) -> f64 {
        if self.is_bounded() {
            0.5 * (self.min + self.max)
        } else {
            0.0
        }
    }

    /// max − min.
    pub fn length(&self) -> f64 {
        self.max - self.min
    }

    /// The intersection with another interval (None when empty).
    pub fn intersect(&self, other: &Interval) -> Option<Interval> {
        let r = Interval::new(self.min.max(other.min), self.max.min(other.max));
        (r.min <= r.max).then_some(r)
    }
}

/// The parameter domain of a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Range of u.
    pub u: Interval,
    /// Range of v.
    pub v: Interval,
    /// ψ(u + period, v) = ψ(u, v), period = u.length().
    pub periodic_u: bool,
    /// ψ(u, v + period) = ψ(u, v), period = v.length().
    pub periodic_v: bool,
}

impl Domain {
    /// The whole (u, v)-plane, not periodic.
    pub const fn unbounded() -> Self {
        Domain {
            u: Interval::unbounded(),
            v: Interval::unbounded(),
            periodic_u: false,
            periodic_v: false,
        }
    }
}

/// A regular parametric surface in its local frame.
///
/// Its natural unit normal (see [`Surface::normal`]) points out of the material of a face unless
/// the face is `reversed`.
pub trait Surface: core::fmt::Debug + Send + Sync {
    /// ψ and its derivatives at (u, v).
    fn derivatives(&self, u: f64, v: f64) -> Derivatives;

    /// ψ(u, v).
    fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        self.derivatives(u, v).point
    }

    /// The natural unit normal at (u, v): ψ_u × ψ_v normalized unless a surface says otherwise;
    /// `None` where the surface is singular (ψ_u × ψ_v = 0, e.g. a cone's apex).
    fn normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        let d = self.derivatives(u, v);
        let n = d.du.cross(&d.dv);
        let len = n.norm();
        let scale = d.du.norm() * d.dv.norm();
        (len > 1e-14 * scale && len > 0.0).then(|| n / len)
    }

    /// The parameter domain.
    fn domain(&self) -> Domain;

    /// The symmetry subalgebra in the local frame (thesis Fig. 4.1), with the metric's
    /// characteristic length `length_scale`.
    fn symmetry(&self, length_scale: f64) -> lie::Result<Subalgebra<f64>>;

    /// A characteristic size of the surface (radius, patch size), used to scale tolerances.
    fn size(&self) -> f64;
}
