//! The elements and their residuals: signed distances, positive outside (away from the axis
//! or center), except for the 3-D line, whose distance is unsigned.

use super::kind::ElementKind;
use nalgebra::Vector3;

pub(crate) use lie::subalgebra::tangents;

/// A geometric element with its size (ISO 10360-6 / NIST ATS conventions: a point of an axis
/// is the projection of the data centroid onto it; a cone's direction points to its wider end).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case", tag = "element"))]
#[non_exhaustive]
pub enum Element {
    /// A line in the xy-plane: a point and a unit direction (z = 0).
    Line2 {
        /// The point (the centroid for a least-squares line).
        point: Vector3<f64>,
        /// Unit direction.
        direction: Vector3<f64>,
    },
    /// A line: a point and a unit direction.
    Line3 {
        /// The point (the centroid for a least-squares line).
        point: Vector3<f64>,
        /// Unit direction.
        direction: Vector3<f64>,
    },
    /// A plane: a point and the unit normal.
    Plane {
        /// The point (the centroid for a least-squares plane).
        point: Vector3<f64>,
        /// Unit normal.
        normal: Vector3<f64>,
    },
    /// A circle: center, unit normal of its plane (z for a 2-D circle), radius.
    Circle {
        /// Center.
        center: Vector3<f64>,
        /// Unit normal of the circle's plane.
        normal: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A sphere.
    Sphere {
        /// Center.
        center: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A cylinder: a point of the axis, the unit axis direction, the radius.
    Cylinder {
        /// A point of the axis.
        point: Vector3<f64>,
        /// Unit axis direction.
        direction: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A cone: a point of the axis, the unit axis direction (toward the wider end), the
    /// half-angle φ and s, the orthogonal distance from the point to the surface (the radius at
    /// the point is s / cos φ; NIST ATS's fit files give s and the full apex angle 2φ).
    Cone {
        /// A point of the axis.
        point: Vector3<f64>,
        /// Unit axis direction, toward the wider end.
        direction: Vector3<f64>,
        /// Half-angle φ (radians).
        half_angle: f64,
        /// Orthogonal distance from the point to the cone.
        distance: f64,
    },
    /// A torus: center, unit axis, major radius R (to the tube's center circle), minor radius r.
    Torus {
        /// Center.
        center: Vector3<f64>,
        /// Unit axis.
        normal: Vector3<f64>,
        /// Major radius R.
        major_radius: f64,
        /// Minor radius r.
        minor_radius: f64,
    },
}

/// The component of x̃ orthogonal to a, its length and its direction (any unit vector ⊥ a at
/// the axis).
pub(crate) fn radial(x: &Vector3<f64>, a: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let perp = x - a * a.dot(x);
    let rho = perp.norm();
    if rho > 0.0 {
        (rho, perp / rho)
    } else {
        (0.0, tangents(a).0)
    }
}

impl Element {
    /// A plane's (point, outward normal).
    pub fn as_plane(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        match *self {
            Element::Plane { point, normal } => Some((point, normal)),
            _ => None,
        }
    }
    /// A line's (point, unit direction), 2-D or 3-D.
    pub fn as_line(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        match *self {
            Element::Line2 { point, direction } | Element::Line3 { point, direction } => {
                Some((point, direction))
            }
            _ => None,
        }
    }
    /// A circle's (center, normal, radius).
    pub fn as_circle(&self) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
        match *self {
            Element::Circle {
                center,
                normal,
                radius,
            } => Some((center, normal, radius)),
            _ => None,
        }
    }
    /// A sphere's (center, radius).
    pub fn as_sphere(&self) -> Option<(Vector3<f64>, f64)> {
        match *self {
            Element::Sphere { center, radius } => Some((center, radius)),
            _ => None,
        }
    }
    /// A cylinder's (point of the axis, unit direction, radius).
    pub fn as_cylinder(&self) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
        match *self {
            Element::Cylinder {
                point,
                direction,
                radius,
            } => Some((point, direction, radius)),
            _ => None,
        }
    }
}

impl Element {
    /// Its kind (a circle is [`ElementKind::Circle3`]; a 2-D line [`ElementKind::Line2`]).
    pub fn kind(&self) -> ElementKind {
        match self {
            Element::Line2 { .. } => ElementKind::Line2,
            Element::Line3 { .. } => ElementKind::Line3,
            Element::Plane { .. } => ElementKind::Plane,
            Element::Circle { .. } => ElementKind::Circle3,
            Element::Sphere { .. } => ElementKind::Sphere,
            Element::Cylinder { .. } => ElementKind::Cylinder,
            Element::Cone { .. } => ElementKind::Cone,
            Element::Torus { .. } => ElementKind::Torus,
        }
    }

    /// The deviation of x that form is judged by: [`Element::residual`], except for a circle in
    /// space, whose roundness (ISO 12181) is judged in its plane: the in-plane deviation e,
    /// the height over the plane left out.
    pub fn form_deviation(&self, x: &Vector3<f64>) -> f64 {
        match *self {
            Element::Circle {
                center,
                normal,
                radius,
            } => radial(&(x - center), &normal).0 - radius,
            _ => self.residual(x),
        }
    }

    /// The residual of x: its signed distance to the element (positive away from the axis or
    /// center, along the normal of a plane or 2-D line; unsigned for a 3-D line; for a circle
    /// in space √(h² + e²) signed by e, with h the height over its plane and e the in-plane
    /// distance).
    pub fn residual(&self, x: &Vector3<f64>) -> f64 {
        match *self {
            Element::Line2 { point, direction } => {
                let n = Vector3::new(-direction.y, direction.x, 0.0);
                (x - point).xy().dot(&n.xy())
            }
            Element::Line3 { point, direction } => radial(&(x - point), &direction).0,
            Element::Plane { point, normal } => (x - point).dot(&normal),
            Element::Circle {
                center,
                normal,
                radius,
            } => {
                let xt = x - center;
                let h = xt.dot(&normal);
                let e = radial(&xt, &normal).0 - radius;
                e.signum() * (e * e + h * h).sqrt()
            }
            Element::Sphere { center, radius } => (x - center).norm() - radius,
            Element::Cylinder {
                point,
                direction,
                radius,
            } => radial(&(x - point), &direction).0 - radius,
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                let xt = x - point;
                let t = xt.dot(&direction);
                let rho = radial(&xt, &direction).0;
                rho * half_angle.cos() - t * half_angle.sin() - distance
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => {
                let xt = x - center;
                let h = xt.dot(&normal);
                let e = radial(&xt, &normal).0 - major_radius;
                (e * e + h * h).sqrt() - minor_radius
            }
        }
    }

    /// The parameters as one vector (point or center, direction or normal, sizes), for
    /// uncertainty propagation and comparisons.
    pub fn parameters(&self) -> Vec<f64> {
        let v = |x: &Vector3<f64>| [x.x, x.y, x.z];
        match self {
            Element::Line2 { point, direction } | Element::Line3 { point, direction } => {
                [v(point), v(direction)].concat()
            }
            Element::Plane { point, normal } => [v(point), v(normal)].concat(),
            Element::Circle {
                center,
                normal,
                radius,
            } => [&v(center)[..], &v(normal)[..], &[2.0 * radius]].concat(),
            Element::Sphere { center, radius } => [&v(center)[..], &[2.0 * radius]].concat(),
            Element::Cylinder {
                point,
                direction,
                radius,
            } => [&v(point)[..], &v(direction)[..], &[2.0 * radius]].concat(),
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => [
                &v(point)[..],
                &v(direction)[..],
                &[distance / half_angle.cos(), *half_angle],
            ]
            .concat(),
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => [
                &v(center)[..],
                &v(normal)[..],
                &[*major_radius, *minor_radius],
            ]
            .concat(),
        }
    }

    /// True when every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.parameters().iter().all(|x| x.is_finite())
    }
}
