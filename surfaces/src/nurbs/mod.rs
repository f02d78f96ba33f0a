//! B-spline and NURBS curves and surfaces of any degree (The NURBS Book, Piegl and Tiller):
//! basis functions with derivatives (A2.1, A2.2 and the derivative recurrence eq. 2.9), rational
//! derivatives by the quotient rule
//! (eq. 4.8, 4.20), knot-vector validation, and interpolation of point grids (A9.1, §9.2.5).

mod basis;
mod curve;
mod interpolate;
mod knots;
mod nearest;
mod surface;

pub use basis::{basis_functions_with_derivatives, find_span, BasisRow, MAX_DEGREE};
pub use curve::{CurvePoint, NurbsCurve};
pub use interpolate::{interpolate_curve, interpolate_grid, interpolate_grid_at};
pub use knots::{validate_knots, KNOT_MAX_RANGE, KNOT_MIN_RANGE, KNOT_MIN_SPAN};
pub(crate) use nearest::box_distance2;
pub use surface::NurbsSurface;

/// The diagonal of the bounding box of a curve's control polygon.
pub fn curve_size(curve: &NurbsCurve) -> f64 {
    curve::bounding_size(curve.control_points())
}
