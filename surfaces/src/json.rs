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
//! Face fields: `id` (required, unique), `role` (`finished`, the default, or `unfinished`),
//! `tolerance` (> 0), `allowance` (≥ 0), `reversed` (flips the outward normal), `trim`
//! (`{"u": [min, max], "v": [min, max]}` in the surface's local parameters) and `surface`.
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

use crate::analytic::{Cone, Cylinder, EvenAsphere, Helicoid, Paraboloid, Plane, Sphere, Torus};
use crate::any::AnySurface;
use crate::error::{Error, Result};
use crate::face::{frame_from_axes, Face, Model, Role};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::surface::Interval;
use crate::swept::{Extrusion, Revolution};
use lie::SE3;
use nalgebra::Vector3;
use serde_json::{json, Map, Value};

const TYPES: &str = "plane, sphere, cylinder, cone, torus, paraboloid, nurbs, asphere, helicoid, extrusion, revolution";

/// A reader of one face's JSON object that names the face and the field in every error.
struct Fields<'a> {
    face: &'a str,
    prefix: &'a str,
    obj: &'a Map<String, Value>,
}

impl<'a> Fields<'a> {
    fn err(&self, field: &str, message: impl Into<String>) -> Error {
        Error::Face {
            face: self.face.to_string(),
            field: format!("{}{field}", self.prefix),
            message: message.into(),
        }
    }
    fn get(&self, field: &str) -> Result<&'a Value> {
        self.obj
            .get(field)
            .ok_or_else(|| self.err(field, "is missing"))
    }
    fn number(&self, field: &str) -> Result<f64> {
        let v = self.get(field)?;
        let x = v
            .as_f64()
            .ok_or_else(|| self.err(field, format!("must be a number, got {v}")))?;
        if !x.is_finite() {
            return Err(self.err(field, "must be finite"));
        }
        Ok(x)
    }
    fn positive(&self, field: &str) -> Result<f64> {
        let x = self.number(field)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, format!("must be positive, got {x}")))
        }
    }
    fn opt_number(&self, field: &str) -> Result<Option<f64>> {
        if self.obj.contains_key(field) {
            self.number(field).map(Some)
        } else {
            Ok(None)
        }
    }
    fn usize(&self, field: &str) -> Result<usize> {
        let v = self.get(field)?;
        v.as_u64()
            .map(|x| x as usize)
            .ok_or_else(|| self.err(field, format!("must be a non-negative integer, got {v}")))
    }
    fn numbers(&self, field: &str, v: &Value) -> Result<Vec<f64>> {
        let arr = v
            .as_array()
            .ok_or_else(|| self.err(field, format!("must be an array of numbers, got {v}")))?;
        arr.iter()
            .map(|x| {
                x.as_f64()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| self.err(field, format!("must contain finite numbers, got {x}")))
            })
            .collect()
    }
    fn vec3_of(&self, field: &str, v: &Value) -> Result<Vector3<f64>> {
        let x = self.numbers(field, v)?;
        if x.len() != 3 {
            return Err(self.err(
                field,
                format!("must be an array of 3 numbers, got {}", x.len()),
            ));
        }
        Ok(Vector3::new(x[0], x[1], x[2]))
    }
    fn vec3(&self, field: &str) -> Result<Vector3<f64>> {
        self.vec3_of(field, self.get(field)?)
    }
    fn direction(&self, field: &str) -> Result<Vector3<f64>> {
        let d = self.vec3(field)?;
        let n = d.norm();
        if !(n > 1e-12) {
            return Err(self.err(field, "has zero length; it cannot be made a unit vector"));
        }
        Ok(d / n)
    }
    /// The frame with origin `o`, z along `axis`, and x along the optional `x_axis`.
    fn frame(&self, origin: &str, axis: &str) -> Result<SE3<f64>> {
        let o = self.vec3(origin)?;
        let z = self.direction(axis)?;
        let x = if self.obj.contains_key("x_axis") {
            Some(self.vec3("x_axis")?)
        } else {
            None
        };
        frame_from_axes(&o, &z, x.as_ref()).map_err(|e| match e {
            Error::Invalid { what, message } => {
                self.err(if what == "x_axis" { "x_axis" } else { axis }, message)
            }
            other => other,
        })
    }
    fn curve(&self, field: &str, planar: fn(f64, f64) -> Vector3<f64>) -> Result<NurbsCurve> {
        let obj = self.get(field)?.as_object().ok_or_else(|| {
            self.err(
                field,
                "must be an object {degree, knots, control_points, weights}",
            )
        })?;
        let prefix = format!("{}{field}.", self.prefix);
        let sub = Fields {
            face: self.face,
            prefix: &prefix,
            obj,
        };
        let degree = sub.usize("degree")?;
        let knots = sub.numbers("knots", sub.get("knots")?)?;
        let pts = sub
            .get("control_points")?
            .as_array()
            .ok_or_else(|| sub.err("control_points", "must be an array of [x, y] points"))?;
        let pts = pts
            .iter()
            .map(|p| {
                let c = sub.numbers("control_points", p)?;
                if c.len() != 2 {
                    return Err(sub.err(
                        "control_points",
                        format!("each point must have 2 coordinates, got {}", c.len()),
                    ));
                }
                Ok(planar(c[0], c[1]))
            })
            .collect::<Result<Vec<_>>>()?;
        let weights = if obj.contains_key("weights") {
            Some(sub.numbers("weights", sub.get("weights")?)?)
        } else {
            None
        };
        NurbsCurve::new(degree, knots, pts, weights).map_err(|e| sub.err("curve", e.to_string()))
    }
}

fn parse_surface(face: &str, v: &Value) -> Result<(AnySurface, SE3<f64>)> {
    let obj = v.as_object().ok_or_else(|| Error::Face {
        face: face.into(),
        field: "surface".into(),
        message: "must be an object with a 'type'".into(),
    })?;
    let f = Fields {
        face,
        prefix: "surface.",
        obj,
    };
    let ty = f
        .get("type")?
        .as_str()
        .ok_or_else(|| f.err("type", "must be a string"))?;
    let lift = |e: Error, field: &str| match e {
        Error::Invalid { message, .. } => f.err(field, message),
        other => other,
    };
    Ok(match ty {
        "plane" => (AnySurface::Plane(Plane), f.frame("origin", "normal")?),
        "sphere" => {
            let r = f.positive("radius")?;
            let g = if obj.contains_key("axis") {
                f.frame("center", "axis")?
            } else {
                SE3::from_translation(f.vec3("center")?)
            };
            (
                AnySurface::Sphere(Sphere::new(r).map_err(|e| lift(e, "radius"))?),
                g,
            )
        }
        "cylinder" => (
            AnySurface::Cylinder(
                Cylinder::new(f.positive("radius")?).map_err(|e| lift(e, "radius"))?,
            ),
            f.frame("origin", "axis")?,
        ),
        "cone" => {
            let a = f.number("half_angle_deg")?;
            (
                AnySurface::Cone(Cone::new(a.to_radians()).map_err(|e| lift(e, "half_angle_deg"))?),
                f.frame("apex", "axis")?,
            )
        }
        "torus" => {
            let t = Torus::new(f.positive("major_radius")?, f.positive("minor_radius")?)
                .map_err(|e| lift(e, "minor_radius"))?;
            (AnySurface::Torus(t), f.frame("center", "axis")?)
        }
        "paraboloid" => (
            AnySurface::Paraboloid(Paraboloid::new(f.positive("p")?).map_err(|e| lift(e, "p"))?),
            f.frame("vertex", "axis")?,
        ),
        "asphere" => {
            let coeffs = if obj.contains_key("coefficients") {
                f.numbers("coefficients", f.get("coefficients")?)?
            } else {
                Vec::new()
            };
            let a = EvenAsphere::new(
                f.number("radius")?,
                f.opt_number("conic")?.unwrap_or(0.0),
                coeffs,
                f.positive("semi_aperture")?,
            )
            .map_err(|e| lift(e, "semi_aperture"))?;
            (AnySurface::Asphere(a), f.frame("vertex", "axis")?)
        }
        "helicoid" => (
            AnySurface::Helicoid(Helicoid::new(f.number("pitch")?).map_err(|e| lift(e, "pitch"))?),
            f.frame("origin", "axis")?,
        ),
        "extrusion" => {
            let c = f.curve("curve", |x, y| Vector3::new(x, y, 0.0))?;
            (
                AnySurface::Extrusion(Extrusion::new(c).map_err(|e| lift(e, "curve"))?),
                f.frame("origin", "direction")?,
            )
        }
        "revolution" => {
            let c = f.curve("profile", |r, z| Vector3::new(r, 0.0, z))?;
            (
                AnySurface::Revolution(Revolution::new(c).map_err(|e| lift(e, "profile"))?),
                f.frame("origin", "axis")?,
            )
        }
        "nurbs" => {
            let du = f.usize("degree_u")?;
            let dv = f.usize("degree_v")?;
            let ku = f.numbers("knots_u", f.get("knots_u")?)?;
            let kv = f.numbers("knots_v", f.get("knots_v")?)?;
            let rows = f.get("control_points")?.as_array().ok_or_else(|| {
                f.err(
                    "control_points",
                    "must be an array of rows of [x, y, z] points",
                )
            })?;
            let grid = rows
                .iter()
                .map(|r| {
                    r.as_array()
                        .ok_or_else(|| {
                            f.err(
                                "control_points",
                                "each row must be an array of [x, y, z] points",
                            )
                        })?
                        .iter()
                        .map(|p| f.vec3_of("control_points", p))
                        .collect::<Result<Vec<_>>>()
                })
                .collect::<Result<Vec<_>>>()?;
            let weights = if obj.contains_key("weights") {
                let rows = f
                    .get("weights")?
                    .as_array()
                    .ok_or_else(|| f.err("weights", "must be an array of rows of numbers"))?;
                Some(
                    rows.iter()
                        .map(|r| f.numbers("weights", r))
                        .collect::<Result<Vec<_>>>()?,
                )
            } else {
                None
            };
            let s = NurbsSurface::new(du, dv, ku, kv, grid, weights).map_err(|e| match e {
                Error::Invalid { what, message } => f.err(what, message),
                other => other,
            })?;
            (AnySurface::Nurbs(s), SE3::identity())
        }
        other => {
            return Err(f.err(
                "type",
                format!("unknown surface type '{other}'; expected one of {TYPES}"),
            ))
        }
    })
}

fn parse_face(index: usize, v: &Value) -> Result<Face> {
    let obj = v.as_object().ok_or_else(|| Error::Face {
        face: format!("#{index}"),
        field: "".into(),
        message: "a face must be a JSON object".into(),
    })?;
    let id = match obj.get("id") {
        Some(Value::String(s)) if !s.is_empty() => s.clone(),
        _ => {
            return Err(Error::Face {
                face: format!("#{index}"),
                field: "id".into(),
                message: "must be a non-empty string".into(),
            })
        }
    };
    let f = Fields {
        face: &id,
        prefix: "",
        obj,
    };
    let (surface, placement) = parse_surface(&id, f.get("surface")?)?;
    let mut face = Face::new(id.clone(), surface, placement);
    if let Some(r) = obj.get("reversed") {
        face = face.reversed(
            r.as_bool()
                .ok_or_else(|| f.err("reversed", "must be true or false"))?,
        );
    }
    if let Some(r) = obj.get("role") {
        face = face.with_role(match r.as_str() {
            Some("finished") => Role::Finished,
            Some("unfinished") => Role::Unfinished,
            _ => {
                return Err(f.err(
                    "role",
                    format!("must be \"finished\" or \"unfinished\", got {r}"),
                ))
            }
        });
    }
    if let Some(t) = f.opt_number("tolerance")? {
        face = face.with_tolerance(t)?;
    }
    if let Some(a) = f.opt_number("allowance")? {
        face = face.with_allowance(a)?;
    }
    if let Some(t) = obj.get("trim") {
        let t = t.as_object().ok_or_else(|| {
            f.err(
                "trim",
                "must be an object {\"u\": [min, max], \"v\": [min, max]}",
            )
        })?;
        let sub = Fields {
            face: &id,
            prefix: "trim.",
            obj: t,
        };
        let range = |k: &str| -> Result<Interval> {
            let x = sub.numbers(k, sub.get(k)?)?;
            if x.len() != 2 || !(x[0] < x[1]) {
                return Err(sub.err(k, "must be [min, max] with min < max"));
            }
            Ok(Interval::new(x[0], x[1]))
        };
        face = face.trimmed(range("u")?, range("v")?)?;
    }
    Ok(face)
}

impl Model {
    /// Parses the model JSON format, validating every field (errors name the face and field).
    pub fn from_json_str(text: &str) -> Result<Self> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| Error::Model(format!("invalid JSON: {e}")))?;
        Self::from_json_value(&v)
    }

    /// Parses an already-decoded JSON value.
    pub fn from_json_value(v: &Value) -> Result<Self> {
        let obj = v
            .as_object()
            .ok_or_else(|| Error::Model("the model must be a JSON object with 'faces'".into()))?;
        let name = obj
            .get("name")
            .and_then(Value::as_str)
            .unwrap_or("model")
            .to_string();
        let units = obj
            .get("units")
            .and_then(Value::as_str)
            .unwrap_or("mm")
            .to_string();
        let faces = obj
            .get("faces")
            .and_then(Value::as_array)
            .ok_or_else(|| Error::Model("'faces' must be an array of faces".into()))?;
        let faces = faces
            .iter()
            .enumerate()
            .map(|(i, f)| parse_face(i, f))
            .collect::<Result<Vec<_>>>()?;
        Model::new(name, units, faces)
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
    if let Some((u, v)) = face.trim() {
        f["trim"] = json!({"u": [u.min, u.max], "v": [v.min, v.max]});
    }
    f
}
