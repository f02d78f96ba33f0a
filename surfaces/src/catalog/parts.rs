//! The pieces the sample workpieces are built of: rectangular plane patches, finished and
//! unfinished faces.

use crate::analytic::Plane;
use crate::any::AnySurface;
use crate::error::Result;
use crate::face::{Face, Role};
use crate::surface::Interval;
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};

/// A rectangular plane patch with a corner at `corner` and edges `edge_u`, `edge_v`
/// (perpendicular); its outward normal is edge_u × edge_v.
pub(crate) fn plane_patch(
    id: &str,
    corner: [f64; 3],
    edge_u: [f64; 3],
    edge_v: [f64; 3],
) -> Result<Face> {
    let (eu, ev) = (Vector3::from(edge_u), Vector3::from(edge_v));
    let x = eu.normalize();
    let n = eu.cross(&ev).normalize();
    let y = n.cross(&x);
    let g = SE3::from_parts(
        SO3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, n])),
        Vector3::from(corner),
    );
    Face::new(id, AnySurface::Plane(Plane), g)
        .trimmed(Interval::new(0.0, eu.norm()), Interval::new(0.0, ev.norm()))
}

/// Marks a face finished with a tolerance.
pub(crate) fn finished(face: Face, tolerance: f64) -> Result<Face> {
    face.with_role(Role::Finished).with_tolerance(tolerance)
}

/// Marks a face unfinished with an allowance.
pub(crate) fn unfinished(face: Face, allowance: f64) -> Result<Face> {
    face.with_role(Role::Unfinished).with_allowance(allowance)
}
