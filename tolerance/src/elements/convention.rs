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

    /// The element with its location (point or centre) mapped by `at` and its lengths
    /// (radii, a cone's distance) by `length`; directions, normals and angles kept.
    pub(crate) fn mapped(
        &self,
        at: impl Fn(&Vector3<f64>) -> Vector3<f64>,
        length: impl Fn(f64) -> f64,
    ) -> Self {
        let mut e = *self;
        match &mut e {
            Element::Line2 { point, .. }
            | Element::Line3 { point, .. }
            | Element::Plane { point, .. } => *point = at(point),
            Element::Circle { center, radius, .. } | Element::Sphere { center, radius } => {
                *center = at(center);
                *radius = length(*radius);
            }
            Element::Cylinder { point, radius, .. } => {
                *point = at(point);
                *radius = length(*radius);
            }
            Element::Cone {
                point, distance, ..
            } => {
                *point = at(point);
                *distance = length(*distance);
            }
            Element::Torus {
                center,
                major_radius,
                minor_radius,
                ..
            } => {
                *center = at(center);
                *major_radius = length(*major_radius);
                *minor_radius = length(*minor_radius);
            }
        }
        e
    }

    /// The element of the data's frame from one fitted to the normalized data (x − origin)/s.
    pub(crate) fn denormalized(&self, origin: &Vector3<f64>, s: f64) -> Self {
        self.mapped(|x| origin + x * s, |l| l * s)
    }
}
