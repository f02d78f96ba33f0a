//! The conventions that make an element's parameters unique (a point on an axis nearest the
//! data's centroid, directions and normals oriented), and the map back from the normalized
//! data (centred and scaled) to the data's frame.

use super::element::Element;
use nalgebra::Vector3;

impl Element {
    /// The element with its point moved along its axis (a plane's: in the plane) to the
    /// projection of `centroid` (the NIST convention), its direction made canonical (a cone's toward the wider end), the cone's
    /// orthogonal distance adjusted to the new point.
    pub(crate) fn canonical(&self, centroid: &Vector3<f64>) -> Self {
        let along = |p: &Vector3<f64>, a: &Vector3<f64>| p + a * a.dot(&(centroid - p));
        match *self {
            Element::Line2 { point, direction } => Element::Line2 {
                point: along(&point, &direction),
                direction,
            },
            Element::Line3 { point, direction } => Element::Line3 {
                point: along(&point, &direction),
                direction,
            },
            Element::Cylinder {
                point,
                direction,
                radius,
            } => Element::Cylinder {
                point: along(&point, &direction),
                direction,
                radius,
            },
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                // The same surface: (a, φ + π, −s) (the residual negated, so reduced to
                // |φ| ≤ π/2, where it is positive away from the axis) and (−a, −φ, s) (a
                // negative half-angle is the axis reversed).
                let mut phi = (half_angle + core::f64::consts::PI)
                    .rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
                let mut distance = distance;
                if phi.abs() > core::f64::consts::FRAC_PI_2 {
                    phi -= core::f64::consts::PI.copysign(phi);
                    distance = -distance;
                }
                let (a, phi) = if phi < 0.0 {
                    (-direction, -phi)
                } else {
                    (direction, phi)
                };
                let tau = a.dot(&(centroid - point));
                Element::Cone {
                    point: point + a * tau,
                    direction: a,
                    half_angle: phi,
                    distance: distance + tau * phi.sin(),
                }
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius: minor_radius.abs(),
            },
            Element::Plane { point, normal } => Element::Plane {
                point: centroid - normal * normal.dot(&(centroid - point)),
                normal,
            },
            other => other,
        }
    }

    /// The element in other coordinates: x ↦ x̄ + s·x (positions scaled and moved, sizes scaled,
    /// angles kept).
    pub(crate) fn denormalized(&self, origin: &Vector3<f64>, s: f64) -> Self {
        let p = |x: &Vector3<f64>| origin + x * s;
        match *self {
            Element::Line2 { point, direction } => Element::Line2 {
                point: p(&point),
                direction,
            },
            Element::Line3 { point, direction } => Element::Line3 {
                point: p(&point),
                direction,
            },
            Element::Plane { point, normal } => Element::Plane {
                point: p(&point),
                normal,
            },
            Element::Circle {
                center,
                normal,
                radius,
            } => Element::Circle {
                center: p(&center),
                normal,
                radius: radius * s,
            },
            Element::Sphere { center, radius } => Element::Sphere {
                center: p(&center),
                radius: radius * s,
            },
            Element::Cylinder {
                point,
                direction,
                radius,
            } => Element::Cylinder {
                point: p(&point),
                direction,
                radius: radius * s,
            },
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => Element::Cone {
                point: p(&point),
                direction,
                half_angle,
                distance: distance * s,
            },
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => Element::Torus {
                center: p(&center),
                normal,
                major_radius: major_radius * s,
                minor_radius: minor_radius * s,
            },
        }
    }
}
