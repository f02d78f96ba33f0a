//! The model JSON format (field names are an interface: other tools depend on them).
//!
//! ```json
//! {"name": "bracket", "units": "mm", "faces": [
//!   {"id": "top", "role": "finished", "tolerance": 0.03,
//!    "surface": {"type": "plane", "origin": [0,0,10], "normal": [0,0,1]}},
//!   {"id": "bore", "surface": {"type": "cylinder", "origin": [0,0,0], "axis": [0,0,1], "radius": 5}},
//!   {"id": "stock", "role": "unfinished", "allowance": 1.5, "reversed": true,
//!    "surface": {"type": "sphere", "center": [0,0,0], "radius": 30}}
//! ]}
//! ```
//!
//! Top-level fields: `name`, `units`, `faces`, and `gdt` (a GD&T specification for `cas gdt`,
//! accepted here and read by `tolerance::gdt`; it does not change the geometry).
//!
//! Face fields: `id` (required, unique), `role` (`finished`, the default, or `unfinished`),
//! `tolerance` (> 0), `allowance` (≥ 0), `reversed` (flips the outward normal), `trim`
//! (`{"u": [min, max], "v": [min, max]}` in the surface's local parameters), `boundary` (the
//! edge loops of a trimmed B-rep face, as imported from STEP: see [`boundary`]) and `surface`.
//!
//! Surface types and fields: `plane` {origin, normal}; `sphere` {center, radius}; `cylinder`
//! {origin (on the axis), axis, radius}; `cone` {apex, axis (from the apex into the cone),
//! half_angle_deg}; `torus` {center, axis, major_radius, minor_radius}; `paraboloid` {vertex,
//! axis, p} (x² + y² = 2pz with the vertex at the origin and the axis as +z); `nurbs` {degree_u,
//! degree_v, knots_u, knots_v, control_points (rows along u of columns along v of [x, y, z]),
//! weights (optional, same shape)}. Extensions: `asphere` {vertex, axis, radius, conic,
//! coefficients, semi_aperture}; `helicoid` {origin, axis, pitch}; `extrusion` {origin,
//! direction, curve}; `revolution` {origin, axis, profile}, where a curve is {degree, knots,
//! control_points ([x, y] in the plane normal to the direction; [r, z] for a profile),
//! weights}. Every axis-carrying surface accepts an optional `x_axis` fixing the local frame's
//! x direction (where u = 0); without it a deterministic default is used (and written back).
//!
//! The reader is strict where it must be and forgiving nowhere else: every object denies fields
//! it does not know, so a misspelled field (`"tolerence": 0.03`) is an error that names its path
//! (`faces[3].tolerence`), the face, the line and column, and the fields allowed there, instead
//! of a tolerance silently lost. `null` stands for an absent optional field. A custom surface
//! ([`crate::CustomSurface`]) is written as `{"type": "custom", "name": …}` and is not read back.

use crate::analytic::{Cone, Cylinder, EvenAsphere, Helicoid, Paraboloid, Plane, Sphere, Torus};
use crate::any::AnySurface;
use crate::error::{Error, Result};
use crate::face::{frame_from_axes, Face, Model, Role};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::surface::Interval;
use crate::swept::{Extrusion, Revolution};
use lie::SE3;
use nalgebra::Vector3;
use serde::Deserialize;
use serde_json::{json, Value};

pub mod boundary;

/// The model document. Every level denies unknown fields: a misspelled field is an error that
/// names its path and the fields allowed there, never a silently dropped value.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelDoc<'a> {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    units: Option<String>,
    #[serde(borrow)]
    faces: Vec<FaceDoc<'a>>,
    /// The GD&T specification (datums and controls) that `cas gdt` reads from the model file;
    /// not part of the geometry.
    #[serde(default)]
    #[allow(dead_code)]
    gdt: Option<serde::de::IgnoredAny>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FaceDoc<'a> {
    id: String,
    #[serde(default)]
    role: Option<Role>,
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    allowance: Option<f64>,
    #[serde(default)]
    reversed: Option<bool>,
    #[serde(default)]
    trim: Option<TrimDoc>,
    #[serde(default)]
    boundary: Option<boundary::BoundaryDoc>,
    /// Read in a second step, by its `type` (so that errors inside it name their field).
    #[serde(borrow)]
    surface: &'a serde_json::value::RawValue,
}

/// The `type` of a surface object.
#[derive(Deserialize)]
struct TypeOnly {
    #[serde(rename = "type")]
    kind: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrimDoc {
    u: [f64; 2],
    v: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveDoc {
    degree: usize,
    knots: Vec<f64>,
    control_points: Vec<[f64; 2]>,
    #[serde(default)]
    weights: Option<Vec<f64>>,
}

type V3 = [f64; 3];

/// A surface object, read by its `type`.
enum SurfaceDoc {
    Plane(PlaneDoc),
    Sphere(SphereDoc),
    Cylinder(CylinderDoc),
    Cone(ConeDoc),
    Torus(TorusDoc),
    Paraboloid(ParaboloidDoc),
    Asphere(AsphereDoc),
    Helicoid(HelicoidDoc),
    Extrusion(ExtrusionDoc),
    Revolution(RevolutionDoc),
    Nurbs(NurbsDoc),
}

/// The surface types of the format, by their `type` names.
const TYPES: [&str; 11] = [
    "plane",
    "sphere",
    "cylinder",
    "cone",
    "torus",
    "paraboloid",
    "asphere",
    "helicoid",
    "extrusion",
    "revolution",
    "nurbs",
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneDoc {
    #[serde(rename = "type")]
    _kind: String,
    origin: V3,
    normal: V3,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereDoc {
    #[serde(rename = "type")]
    _kind: String,
    center: V3,
    radius: f64,
    #[serde(default)]
    axis: Option<V3>,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CylinderDoc {
    #[serde(rename = "type")]
    _kind: String,
    origin: V3,
    axis: V3,
    radius: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConeDoc {
    #[serde(rename = "type")]
    _kind: String,
    apex: V3,
    axis: V3,
    half_angle_deg: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TorusDoc {
    #[serde(rename = "type")]
    _kind: String,
    center: V3,
    axis: V3,
    major_radius: f64,
    minor_radius: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParaboloidDoc {
    #[serde(rename = "type")]
    _kind: String,
    vertex: V3,
    axis: V3,
    p: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AsphereDoc {
    #[serde(rename = "type")]
    _kind: String,
    vertex: V3,
    axis: V3,
    radius: f64,
    #[serde(default)]
    conic: Option<f64>,
    #[serde(default)]
    coefficients: Option<Vec<f64>>,
    semi_aperture: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HelicoidDoc {
    #[serde(rename = "type")]
    _kind: String,
    origin: V3,
    axis: V3,
    pitch: f64,
    #[serde(default)]
    x_axis: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExtrusionDoc {
    #[serde(rename = "type")]
    _kind: String,
    origin: V3,
    direction: V3,
    #[serde(default)]
    x_axis: Option<V3>,
    curve: CurveDoc,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RevolutionDoc {
    #[serde(rename = "type")]
    _kind: String,
    origin: V3,
    axis: V3,
    #[serde(default)]
    x_axis: Option<V3>,
    profile: CurveDoc,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NurbsDoc {
    #[serde(rename = "type")]
    _kind: String,
    degree_u: usize,
    degree_v: usize,
    knots_u: Vec<f64>,
    knots_v: Vec<f64>,
    control_points: Vec<Vec<V3>>,
    #[serde(default)]
    weights: Option<Vec<Vec<f64>>>,
}

/// Checks of one face's values, naming the face and the field in every error.
struct Check<'a> {
    face: &'a str,
}

impl Check<'_> {
    fn err(&self, field: &str, message: impl Into<String>) -> Error {
        Error::Face {
            face: self.face.to_string(),
            field: field.to_string(),
            message: message.into(),
        }
    }
    fn finite(&self, field: &str, x: f64) -> Result<f64> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(field, "must be finite"))
        }
    }
    fn positive(&self, field: &str, x: f64) -> Result<f64> {
        if self.finite(field, x)? > 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, format!("must be positive, got {x}")))
        }
    }
    fn vec3(&self, field: &str, v: &V3) -> Result<Vector3<f64>> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(Vector3::new(v[0], v[1], v[2]))
        } else {
            Err(self.err(field, "must contain finite numbers"))
        }
    }
    fn direction(&self, field: &str, v: &V3) -> Result<Vector3<f64>> {
        let d = self.vec3(field, v)?;
        let n = d.norm();
        if !(n > 1e-12) {
            return Err(self.err(field, "has zero length; it cannot be made a unit vector"));
        }
        Ok(d / n)
    }
    /// The frame with origin `o`, z along the axis field, and x along the optional `x_axis`.
    fn frame(
        &self,
        origin: (&str, &V3),
        axis: (&str, &V3),
        x_axis: &Option<V3>,
    ) -> Result<SE3<f64>> {
        let o = self.vec3(origin.0, origin.1)?;
        let z = self.direction(&format!("surface.{}", axis.0), axis.1)?;
        let x = x_axis
            .as_ref()
            .map(|x| self.vec3("surface.x_axis", x))
            .transpose()?;
        frame_from_axes(&o, &z, x.as_ref()).map_err(|e| match e {
            Error::Invalid { what, message } => self.err(
                &if what == "x_axis" {
                    "surface.x_axis".to_string()
                } else {
                    format!("surface.{}", axis.0)
                },
                message,
            ),
            other => other,
        })
    }
    /// Lifts an [`Error::Invalid`] of a constructor to this face's field.
    fn lift(&self, field: &str) -> impl Fn(Error) -> Error + '_ {
        let field = field.to_string();
        move |e| match e {
            Error::Invalid { message, .. } => self.err(&field, message),
            other => other,
        }
    }
    fn curve(
        &self,
        field: &str,
        c: &CurveDoc,
        planar: fn(f64, f64) -> Vector3<f64>,
    ) -> Result<NurbsCurve> {
        let numbers = |name: &str, x: &[f64]| -> Result<()> {
            if x.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(self.err(&format!("{field}.{name}"), "must contain finite numbers"))
            }
        };
        numbers("knots", &c.knots)?;
        let pts = c
            .control_points
            .iter()
            .map(|p| {
                numbers("control_points", p)?;
                Ok(planar(p[0], p[1]))
            })
            .collect::<Result<Vec<_>>>()?;
        if let Some(w) = &c.weights {
            numbers("weights", w)?;
        }
        NurbsCurve::new(c.degree, c.knots.clone(), pts, c.weights.clone())
            .map_err(|e| self.err(&format!("{field}.curve"), e.to_string()))
    }
}

fn surface(check: &Check<'_>, doc: &SurfaceDoc) -> Result<(AnySurface, SE3<f64>)> {
    let c = check;
    Ok(match doc {
        SurfaceDoc::Plane(PlaneDoc {
            origin,
            normal,
            x_axis,
            ..
        }) => (
            AnySurface::Plane(Plane),
            c.frame(("surface.origin", origin), ("normal", normal), x_axis)?,
        ),
        SurfaceDoc::Sphere(SphereDoc {
            center,
            radius,
            axis,
            x_axis,
            ..
        }) => {
            let r = c.positive("surface.radius", *radius)?;
            let g = match axis {
                Some(a) => c.frame(("surface.center", center), ("axis", a), x_axis)?,
                None => SE3::from_translation(c.vec3("surface.center", center)?),
            };
            (
                AnySurface::Sphere(Sphere::new(r).map_err(c.lift("surface.radius"))?),
                g,
            )
        }
        SurfaceDoc::Cylinder(CylinderDoc {
            origin,
            axis,
            radius,
            x_axis,
            ..
        }) => (
            AnySurface::Cylinder(
                Cylinder::new(c.positive("surface.radius", *radius)?)
                    .map_err(c.lift("surface.radius"))?,
            ),
            c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
        ),
        SurfaceDoc::Cone(ConeDoc {
            apex,
            axis,
            half_angle_deg,
            x_axis,
            ..
        }) => {
            let a = c.finite("surface.half_angle_deg", *half_angle_deg)?;
            (
                AnySurface::Cone(
                    Cone::new(a.to_radians()).map_err(c.lift("surface.half_angle_deg"))?,
                ),
                c.frame(("surface.apex", apex), ("axis", axis), x_axis)?,
            )
        }
        SurfaceDoc::Torus(TorusDoc {
            center,
            axis,
            major_radius,
            minor_radius,
            x_axis,
            ..
        }) => {
            let t = Torus::new(
                c.positive("surface.major_radius", *major_radius)?,
                c.positive("surface.minor_radius", *minor_radius)?,
            )
            .map_err(c.lift("surface.minor_radius"))?;
            (
                AnySurface::Torus(t),
                c.frame(("surface.center", center), ("axis", axis), x_axis)?,
            )
        }
        SurfaceDoc::Paraboloid(ParaboloidDoc {
            vertex,
            axis,
            p,
            x_axis,
            ..
        }) => (
            AnySurface::Paraboloid(
                Paraboloid::new(c.positive("surface.p", *p)?).map_err(c.lift("surface.p"))?,
            ),
            c.frame(("surface.vertex", vertex), ("axis", axis), x_axis)?,
        ),
        SurfaceDoc::Asphere(AsphereDoc {
            vertex,
            axis,
            radius,
            conic,
            coefficients,
            semi_aperture,
            x_axis,
            ..
        }) => {
            let coeffs = coefficients.clone().unwrap_or_default();
            if !coeffs.iter().all(|x| x.is_finite()) {
                return Err(c.err("surface.coefficients", "must contain finite numbers"));
            }
            let a = EvenAsphere::new(
                c.finite("surface.radius", *radius)?,
                c.finite("surface.conic", conic.unwrap_or(0.0))?,
                coeffs,
                c.positive("surface.semi_aperture", *semi_aperture)?,
            )
            .map_err(c.lift("surface.semi_aperture"))?;
            (
                AnySurface::Asphere(a),
                c.frame(("surface.vertex", vertex), ("axis", axis), x_axis)?,
            )
        }
        SurfaceDoc::Helicoid(HelicoidDoc {
            origin,
            axis,
            pitch,
            x_axis,
            ..
        }) => (
            AnySurface::Helicoid(
                Helicoid::new(c.finite("surface.pitch", *pitch)?)
                    .map_err(c.lift("surface.pitch"))?,
            ),
            c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
        ),
        SurfaceDoc::Extrusion(ExtrusionDoc {
            origin,
            direction,
            x_axis,
            curve,
            ..
        }) => {
            let k = c.curve("surface.curve", curve, |x, y| Vector3::new(x, y, 0.0))?;
            (
                AnySurface::Extrusion(Extrusion::new(k).map_err(c.lift("surface.curve"))?),
                c.frame(("surface.origin", origin), ("direction", direction), x_axis)?,
            )
        }
        SurfaceDoc::Revolution(RevolutionDoc {
            origin,
            axis,
            x_axis,
            profile,
            ..
        }) => {
            let k = c.curve("surface.profile", profile, |r, z| Vector3::new(r, 0.0, z))?;
            (
                AnySurface::Revolution(Revolution::new(k).map_err(c.lift("surface.profile"))?),
                c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
            )
        }
        SurfaceDoc::Nurbs(NurbsDoc {
            degree_u,
            degree_v,
            knots_u,
            knots_v,
            control_points,
            weights,
            ..
        }) => {
            for (name, k) in [("surface.knots_u", knots_u), ("surface.knots_v", knots_v)] {
                if !k.iter().all(|x| x.is_finite()) {
                    return Err(c.err(name, "must contain finite numbers"));
                }
            }
            let grid = control_points
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|p| c.vec3("surface.control_points", p))
                        .collect::<Result<Vec<_>>>()
                })
                .collect::<Result<Vec<_>>>()?;
            if let Some(w) = weights {
                if !w.iter().flatten().all(|x| x.is_finite()) {
                    return Err(c.err("surface.weights", "must contain finite numbers"));
                }
            }
            let s = NurbsSurface::new(
                *degree_u,
                *degree_v,
                knots_u.clone(),
                knots_v.clone(),
                grid,
                weights.clone(),
            )
            .map_err(|e| match e {
                Error::Invalid { what, message } => c.err(&format!("surface.{what}"), message),
                other => other,
            })?;
            (AnySurface::Nurbs(s), SE3::identity())
        }
    })
}

/// The text being read: for line and column numbers, and the face ids of the messages.
struct Source<'t> {
    text: &'t str,
    positions: bool,
    ids: Value,
}

impl Source<'_> {
    /// The line and column in the whole text of (line, column) inside its sub-slice `part`.
    fn absolute(&self, part: &str, line: usize, column: usize) -> Option<(usize, usize)> {
        if !self.positions {
            return None;
        }
        let start = (part.as_ptr() as usize).checked_sub(self.text.as_ptr() as usize)?;
        let before = self.text.get(..start)?;
        let base_line = before.matches('\n').count() + 1;
        let base_column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
        Some(if line <= 1 {
            (base_line, base_column + column.saturating_sub(1))
        } else {
            (base_line + line - 1, column)
        })
    }
}

/// One part of the document (a surface object) as `T`, its errors placed under
/// `faces[i].surface`.
fn part<T: serde::de::DeserializeOwned>(src: &Source<'_>, i: usize, t: &str) -> Result<T> {
    let mut de = serde_json::Deserializer::from_str(t);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let inner_path = e.path().to_string();
        let inner = e.into_inner();
        let path = if inner_path.is_empty() || inner_path == "." {
            format!("faces[{i}].surface")
        } else {
            format!("faces[{i}].surface.{inner_path}")
        };
        let position = src.absolute(t, inner.line(), inner.column());
        structural(path, inner.to_string(), &src.ids, position)
    })
}

/// The surface object of face `i`, read by its `type`.
fn read_surface(
    src: &Source<'_>,
    i: usize,
    raw: &serde_json::value::RawValue,
) -> Result<SurfaceDoc> {
    let t = raw.get();
    let kind: TypeOnly = part(src, i, t)?;
    let at = |field: &str, message: String| {
        structural(
            format!("faces[{i}].surface{field}"),
            message,
            &src.ids,
            src.absolute(t, 1, 1),
        )
    };
    match kind.kind.as_deref() {
        Some("plane") => part::<PlaneDoc>(src, i, t).map(SurfaceDoc::Plane),
        Some("sphere") => part::<SphereDoc>(src, i, t).map(SurfaceDoc::Sphere),
        Some("cylinder") => part::<CylinderDoc>(src, i, t).map(SurfaceDoc::Cylinder),
        Some("cone") => part::<ConeDoc>(src, i, t).map(SurfaceDoc::Cone),
        Some("torus") => part::<TorusDoc>(src, i, t).map(SurfaceDoc::Torus),
        Some("paraboloid") => part::<ParaboloidDoc>(src, i, t).map(SurfaceDoc::Paraboloid),
        Some("asphere") => part::<AsphereDoc>(src, i, t).map(SurfaceDoc::Asphere),
        Some("helicoid") => part::<HelicoidDoc>(src, i, t).map(SurfaceDoc::Helicoid),
        Some("extrusion") => part::<ExtrusionDoc>(src, i, t).map(SurfaceDoc::Extrusion),
        Some("revolution") => part::<RevolutionDoc>(src, i, t).map(SurfaceDoc::Revolution),
        Some("nurbs") => part::<NurbsDoc>(src, i, t).map(SurfaceDoc::Nurbs),
        Some(other) => Err(at(
            ".type",
            format!(
                "unknown surface type '{other}'; expected one of {}",
                TYPES.join(", ")
            ),
        )),
        None => Err(at(
            "",
            format!("missing field `type`; expected one of {}", TYPES.join(", ")),
        )),
    }
}

fn face(src: &Source<'_>, i: usize, doc: &FaceDoc<'_>) -> Result<Face> {
    if doc.id.is_empty() {
        return Err(Error::Face {
            face: String::new(),
            field: "id".into(),
            message: "must be a non-empty string".into(),
        });
    }
    let c = Check { face: &doc.id };
    let (s, placement) = surface(&c, &read_surface(src, i, doc.surface)?)?;
    let mut face = Face::new(doc.id.clone(), s, placement);
    if let Some(r) = doc.reversed {
        face = face.reversed(r);
    }
    if let Some(r) = doc.role {
        face = face.with_role(r);
    }
    if let Some(t) = doc.tolerance {
        face = face
            .with_tolerance(c.finite("tolerance", t)?)
            .map_err(c.lift("tolerance"))?;
    }
    if let Some(a) = doc.allowance {
        face = face
            .with_allowance(c.finite("allowance", a)?)
            .map_err(c.lift("allowance"))?;
    }
    if let Some(t) = &doc.trim {
        let range = |k: &str, x: &[f64; 2]| -> Result<Interval> {
            if !(x[0].is_finite() && x[1].is_finite() && x[0] < x[1]) {
                return Err(c.err(&format!("trim.{k}"), "must be [min, max] with min < max"));
            }
            Ok(Interval::new(x[0], x[1]))
        };
        face = face
            .trimmed(range("u", &t.u)?, range("v", &t.v)?)
            .map_err(c.lift("trim"))?;
    }
    if let Some(b) = &doc.boundary {
        let domain = crate::surface::Surface::domain(face.surface());
        face = face
            .bounded(boundary::read(&c, b, &domain)?)
            .map_err(c.lift("boundary"))?;
    }
    Ok(face)
}

/// The `faces[i]` index at the start of a serde path, and the rest of the path.
fn split_face_path(path: &str) -> Option<(usize, &str)> {
    let rest = path.strip_prefix("faces[")?;
    let (i, rest) = rest.split_once(']')?;
    Some((i.parse().ok()?, rest.strip_prefix('.').unwrap_or(rest)))
}

/// A structural error at `path` (e.g. `faces[3].tolerence`): names the face by its id when the
/// document gives one, and the line and column when the text is known.
fn structural(
    path: String,
    message: String,
    ids: &Value,
    position: Option<(usize, usize)>,
) -> Error {
    let face = split_face_path(&path).map(|(i, field)| {
        let id = ids
            .get("faces")
            .and_then(|f| f.get(i))
            .and_then(|f| f.get("id"))
            .and_then(Value::as_str)
            .map_or_else(|| format!("#{i}"), str::to_string);
        (id, field.to_string())
    });
    // serde_json appends its own position (relative to the part read) to the message; the
    // position reported is the one in the whole text.
    let message = strip_position(&message).to_string();
    Error::Json {
        path,
        face,
        position,
        message,
    }
}

fn parse(text: &str, positions: bool) -> Result<Model> {
    // The document as a value first: a syntax error, and the face ids for the messages.
    let ids: Value = serde_json::from_str(text).map_err(|e| {
        Error::Model(format!(
            "invalid JSON at line {}, column {}: {}",
            e.line(),
            e.column(),
            strip_position(&e.to_string())
        ))
    })?;
    if !ids.is_object() {
        return Err(Error::Model(
            "the model must be a JSON object with 'faces'".into(),
        ));
    }
    let src = Source {
        text,
        positions,
        ids,
    };
    let mut de = serde_json::Deserializer::from_str(text);
    let doc: ModelDoc = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let position = positions.then(|| (inner.line(), inner.column()));
        structural(path, inner.to_string(), &src.ids, position)
    })?;
    let faces = doc
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| face(&src, i, f))
        .collect::<Result<Vec<_>>>()?;
    Model::new(
        doc.name.unwrap_or_else(|| "model".into()),
        doc.units.unwrap_or_else(|| "mm".into()),
        faces,
    )
}

impl Model {
    /// Parses the model JSON format, validating every field: errors name the path
    /// (`faces[3].tolerence`), the face, the line and column, and the fields allowed there.
    pub fn from_json_str(text: &str) -> Result<Self> {
        parse(text, true)
    }

    /// Parses an already-decoded JSON value (errors name the path and the face, without a
    /// line).
    pub fn from_json_value(v: &Value) -> Result<Self> {
        parse(&v.to_string(), false)
    }

    /// The model in the JSON format.
    pub fn to_json_value(&self) -> Value {
        json!({"name": self.name(), "units": self.units(), "faces": self.faces().iter().map(face_json).collect::<Vec<_>>()})
    }

    /// The model as pretty-printed JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).unwrap_or_default()
    }
}

/// serde_json's message without its trailing " at line L column C".
fn strip_position(m: &str) -> &str {
    m.rfind(" at line ").map_or(m, |k| &m[..k])
}

fn v3(x: &Vector3<f64>) -> Value {
    json!([x.x, x.y, x.z])
}

fn curve_json(c: &NurbsCurve, planar: fn(&Vector3<f64>) -> [f64; 2]) -> Value {
    json!({"degree": c.degree(), "knots": c.knots(), "control_points": c.control_points().iter().map(planar).collect::<Vec<_>>(), "weights": c.weights()})
}

fn face_json(face: &Face) -> Value {
    let g = face.placement();
    let r = g.rotation().matrix();
    let (o, x, z) = (
        v3(g.translation()),
        v3(&r.column(0).into_owned()),
        v3(&r.column(2).into_owned()),
    );
    let surface = match face.surface() {
        AnySurface::Plane(_) => json!({"type": "plane", "origin": o, "normal": z, "x_axis": x}),
        AnySurface::Sphere(s) => {
            json!({"type": "sphere", "center": o, "radius": s.radius(), "axis": z, "x_axis": x})
        }
        AnySurface::Cylinder(s) => {
            json!({"type": "cylinder", "origin": o, "axis": z, "radius": s.radius(), "x_axis": x})
        }
        AnySurface::Cone(s) => {
            json!({"type": "cone", "apex": o, "axis": z, "half_angle_deg": s.half_angle().to_degrees(), "x_axis": x})
        }
        AnySurface::Torus(s) => {
            json!({"type": "torus", "center": o, "axis": z, "major_radius": s.major_radius(), "minor_radius": s.minor_radius(), "x_axis": x})
        }
        AnySurface::Paraboloid(s) => {
            json!({"type": "paraboloid", "vertex": o, "axis": z, "p": s.p(), "x_axis": x})
        }
        AnySurface::Asphere(s) => {
            json!({"type": "asphere", "vertex": o, "axis": z, "radius": s.vertex_radius(), "conic": s.conic(), "coefficients": s.coefficients(), "semi_aperture": s.semi_aperture(), "x_axis": x})
        }
        AnySurface::Helicoid(s) => {
            json!({"type": "helicoid", "origin": o, "axis": z, "pitch": s.pitch(), "x_axis": x})
        }
        AnySurface::Extrusion(s) => {
            json!({"type": "extrusion", "origin": o, "direction": z, "x_axis": x, "curve": curve_json(s.curve(), |p| [p.x, p.y])})
        }
        AnySurface::Revolution(s) => {
            json!({"type": "revolution", "origin": o, "axis": z, "x_axis": x, "profile": curve_json(s.profile(), |p| [p.x, p.z])})
        }
        AnySurface::Custom(s) => json!({"type": "custom", "name": s.name()}),
        AnySurface::Nurbs(s) => {
            let (du, dv) = s.degrees();
            // Control points are written in the model frame (a rigid motion of the control
            // points moves a NURBS surface exactly).
            let pts: Vec<Vec<Value>> = s
                .control_grid()
                .iter()
                .map(|r| r.iter().map(|p| v3(&g.act_point(p))).collect())
                .collect();
            let mut m = json!({"type": "nurbs", "degree_u": du, "degree_v": dv, "knots_u": s.knots_u(), "knots_v": s.knots_v(), "control_points": pts});
            if s.is_rational() {
                m["weights"] = json!(s.weight_grid());
            }
            m
        }
    };
    let mut f = json!({"id": face.id(), "role": face.role().as_str(), "surface": surface});
    if face.is_reversed() {
        f["reversed"] = json!(true);
    }
    if let Some(t) = face.tolerance() {
        f["tolerance"] = json!(t);
    }
    if let Some(a) = face.allowance() {
        f["allowance"] = json!(a);
    }
    if let Some(b) = face.boundary() {
        f["boundary"] = boundary::write(b);
    }
    if let Some((u, v)) = face.trim() {
        f["trim"] = json!({"u": [u.min, u.max], "v": [v.min, v.max]});
    }
    f
}
