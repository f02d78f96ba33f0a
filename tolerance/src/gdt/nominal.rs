//! The nominal geometry of the faces a specification names, in the model frame.

use crate::error::{Error, Result};
use nalgebra::Vector3;
use surfaces::{AnySurface, Face};

/// A face's nominal geometry as GD&T sees it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Nominal {
    /// A plane: a point and the outward unit normal.
    Plane {
        /// A point of the plane.
        point: Vector3<f64>,
        /// The outward unit normal.
        normal: Vector3<f64>,
    },
    /// A cylinder (a feature of size): its axis and radius; `internal` for a hole.
    Axis {
        /// A point of the axis.
        point: Vector3<f64>,
        /// The unit axis direction.
        direction: Vector3<f64>,
        /// The radius.
        radius: f64,
        /// A hole (material outside) rather than a pin.
        internal: bool,
    },
    /// A sphere (a feature of size): its centre and radius.
    Point {
        /// The centre.
        center: Vector3<f64>,
        /// The radius.
        radius: f64,
        /// A spherical socket rather than a ball.
        internal: bool,
    },
    /// Any other surface: only profile and form controls apply.
    Other,
}

impl Nominal {
    /// The nominal geometry of `face`.
    pub fn of(face: &Face) -> Self {
        let g = face.placement();
        let d = face.domain();
        let (u, v) = (d.u.middle(), d.v.middle());
        // Internal when the outward normal points toward the axis or centre.
        let inward = |c: &Vector3<f64>| {
            let p = face.point(u, v);
            face.outward_normal(u, v)
                .is_some_and(|n| n.dot(&(p - c)) < 0.0)
        };
        match face.surface() {
            AnySurface::Plane(_) => Nominal::Plane {
                point: g.act_point(&Vector3::zeros()),
                normal: g.act_vector(&Vector3::z()) * face.orientation(),
            },
            AnySurface::Cylinder(c) => {
                let point = g.act_point(&Vector3::zeros());
                let direction = g.act_vector(&Vector3::z());
                let p = face.point(u, v);
                let foot = point + direction * (p - point).dot(&direction);
                Nominal::Axis {
                    point,
                    direction,
                    radius: c.radius(),
                    internal: inward(&foot),
                }
            }
            AnySurface::Sphere(s) => {
                let center = g.act_point(&Vector3::zeros());
                Nominal::Point {
                    center,
                    radius: s.radius(),
                    internal: inward(&center),
                }
            }
            _ => Nominal::Other,
        }
    }

    /// A feature of size (cylinder or sphere).
    pub fn has_size(&self) -> bool {
        matches!(self, Nominal::Axis { .. } | Nominal::Point { .. })
    }

    /// The name of the kind, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Nominal::Plane { .. } => "plane",
            Nominal::Axis { .. } => "cylinder",
            Nominal::Point { .. } => "sphere",
            Nominal::Other => "free-form surface",
        }
    }
}

/// The one nominal geometry of a group of faces (a datum or a controlled feature): they must be
/// of one kind; the first face's geometry stands for them.
pub fn of_faces(faces: &[&Face], what: &str) -> Result<Nominal> {
    let first = faces.first().ok_or_else(|| Error::gdt(what, "no faces"))?;
    let n = Nominal::of(first);
    for f in &faces[1..] {
        let m = Nominal::of(f);
        if std::mem::discriminant(&m) != std::mem::discriminant(&n) {
            return Err(Error::gdt(
                what,
                format!(
                    "faces {} ({}) and {} ({}) are not of one kind",
                    first.id(),
                    n.kind(),
                    f.id(),
                    m.kind()
                ),
            ));
        }
    }
    Ok(n)
}

/// Whether two nominal geometries are one feature: one plane (the same outward normal and
/// offset), one cylinder (one axis, radius and side), one sphere, to `tol` (model units; free
/// forms cannot be told apart and count as one).
pub fn same_feature(a: &Nominal, b: &Nominal, tol: f64) -> bool {
    const PARALLEL: f64 = 1.0 - 1e-9;
    match (a, b) {
        (
            Nominal::Plane { point, normal },
            Nominal::Plane {
                point: q,
                normal: m,
            },
        ) => normal.dot(m) > PARALLEL && normal.dot(&(q - point)).abs() <= tol,
        (
            Nominal::Axis {
                point,
                direction,
                radius,
                internal,
            },
            Nominal::Axis {
                point: q,
                direction: e,
                radius: r,
                internal: i,
            },
        ) => {
            let off = q - point;
            direction.dot(e).abs() > PARALLEL
                && (off - direction * off.dot(direction)).norm() <= tol
                && (radius - r).abs() <= tol
                && internal == i
        }
        (
            Nominal::Point {
                center,
                radius,
                internal,
            },
            Nominal::Point {
                center: c,
                radius: r,
                internal: i,
            },
        ) => (center - c).norm() <= tol && (radius - r).abs() <= tol && internal == i,
        (Nominal::Other, Nominal::Other) => true,
        _ => false,
    }
}

/// The one nominal geometry of the faces of one feature ([`of_faces`], and every face
/// [`same_feature`] as the first to 1e-6 of `scale`): faces of several features (a pattern of
/// holes, two parallel planes) under one control or datum are refused, naming two of them.
pub fn of_feature(faces: &[&Face], what: &str, scale: f64) -> Result<Nominal> {
    let n = of_faces(faces, what)?;
    let tol = 1e-6 * scale.max(1e-300);
    for f in &faces[1..] {
        if !same_feature(&n, &Nominal::of(f), tol) {
            return Err(Error::gdt(
                what,
                format!(
                    "faces {} and {} are two features (not one {}): a control or datum applies to one feature; give one per feature",
                    faces[0].id(),
                    f.id(),
                    n.kind()
                ),
            ));
        }
    }
    Ok(n)
}
