//! The result of a foot-point query.

use nalgebra::Vector3;

/// A side of the parameter box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Side {
    /// u = u_min.
    UMin,
    /// u = u_max.
    UMax,
    /// v = v_min.
    VMin,
    /// v = v_max.
    VMax,
}

/// Where on the face the foot point landed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Location {
    /// Inside the parameter box: q − x is normal to the surface.
    Interior,
    /// On one edge of the box (the minimum of the distance along that edge curve).
    Edge(Side),
    /// At a corner (a u side and a v side).
    Corner(Side, Side),
    /// On an edge of a face bounded by loops ([`surfaces::boundary`]).
    Boundary {
        /// The loop.
        loop_index: usize,
        /// The edge within the loop.
        edge: usize,
    },
}

/// Whether the nearest point is unique.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Status {
    /// A unique nearest point.
    Unique,
    /// Every point of a curve or of the surface is equally near (the query is at a center of
    /// curvature: a sphere's center, a cylinder's axis, …); one of them is returned.
    NonUnique,
}

/// The nearest point x of a face to a query point q (thesis §2.5, eq. 2.20-2.22: the home
/// surface point), in the model frame.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct FootPoint {
    /// The foot point x.
    pub point: Vector3<f64>,
    /// The outward unit normal at x (out of the material). At a singular point of the surface
    /// (a cone's apex) it is the unit vector from x to q, or the face's axis when q = x.
    pub normal: Vector3<f64>,
    /// Surface parameter u of x.
    pub u: f64,
    /// Surface parameter v of x.
    pub v: f64,
    /// ±‖q − x‖, positive when q is outside the material.
    pub signed_distance: f64,
    /// Where x lies on the parameter box.
    pub location: Location,
    /// Unique or not.
    pub status: Status,
    /// Newton iterations spent (0 for a closed form).
    pub iterations: u32,
}

impl FootPoint {
    /// A unique foot point x with outward normal n at parameters (u, v), signed distance d and
    /// location (e.g. for strategies tested on hand-made correspondences).
    pub fn new(
        point: Vector3<f64>,
        normal: Vector3<f64>,
        (u, v): (f64, f64),
        signed_distance: f64,
        location: Location,
    ) -> Self {
        Self {
            point,
            normal,
            u,
            v,
            signed_distance,
            location,
            status: Status::Unique,
            iterations: 0,
        }
    }
}
