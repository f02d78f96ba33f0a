//! A STEP surface as a surface of this crate: the surface in its local frame, its placement,
//! its normal's sense against the file's, and the map of the file's (u, v) to this crate's.

use crate::any::AnySurface;
use lie::SE3;
use nalgebra::Vector2;

/// A surface of this crate for a STEP surface: the surface in its local frame, the placement
/// local → model, and whether its natural normal is opposite to the file's ψ_u × ψ_v (a swept
/// surface recognized as analytic may be).
pub(crate) struct Placed {
    /// The surface, local frame.
    pub(crate) surface: AnySurface,
    /// Local → model.
    pub(crate) placement: SE3<f64>,
    /// The surface's normal is −(ψ_u × ψ_v) of the file's surface.
    pub(crate) reversed: bool,
    /// The map from the file's parameters of the surface to this crate's, when it has one
    /// here (the pcurves of its edges are read then).
    pub(crate) uv: Option<UvMap>,
}

impl Placed {
    /// A surface whose normal is the file's, with the file's parameters mapped by `uv`.
    pub(crate) fn same(surface: AnySurface, placement: SE3<f64>, uv: UvMap) -> Self {
        Self {
            surface,
            placement,
            reversed: false,
            uv: Some(uv),
        }
    }
}

/// This crate's (u, v) from the file's: (s_u u, s_v v + o_v), each up to a whole turn where it
/// is an angle (a file may give a seam at u = 2π, or a sphere's latitude 2π below ours).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UvMap {
    /// Scale of u.
    pub(crate) su: f64,
    /// Scale of v.
    pub(crate) sv: f64,
    /// Offset of v.
    pub(crate) ov: f64,
    /// Which of u and v are angles (the surface repeats itself every 2π in them).
    pub(crate) turns: [bool; 2],
}

impl UvMap {
    /// The map of a surface parametrized as the file's, without angles.
    pub(crate) const IDENTITY: Self = Self {
        su: 1.0,
        sv: 1.0,
        ov: 0.0,
        turns: [false, false],
    };
    pub(crate) fn apply(&self, p: Vector2<f64>) -> [f64; 2] {
        [self.su * p.x, self.sv * p.y + self.ov]
    }
}
