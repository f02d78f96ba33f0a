//! The B-rep of an exchange file as the faces of a [`Model`]: shells, advanced faces, their
//! loops and edges, the surfaces and curves, and the length unit.
//!
//! Analytic STEP surfaces become the analytic surfaces of this crate (a PLANE a [`Plane`], a
//! TOROIDAL_SURFACE a [`Torus`], …), placed by their
//! AXIS2_PLACEMENT_3D, so that the symmetry of a face and its closed-form foot points are found
//! as for any other model; B-spline surfaces (rational too) become [`NurbsSurface`]s. Each face
//! is bounded by its loops ([`crate::boundary`]); its outward normal is the surface normal,
//! flipped when the face's `same_sense` is false.
//!
//! Face ids (pinned): the ADVANCED_FACE's name when it is non-empty and unique in the file,
//! otherwise `f` and the instance number (`#217` → `f217`).
//!
//! Supported: MANIFOLD_SOLID_BREP, BREP_WITH_VOIDS, CLOSED_SHELL, OPEN_SHELL,
//! SHELL_BASED_SURFACE_MODEL, ADVANCED_FACE (and FACE_SURFACE), FACE_OUTER_BOUND, FACE_BOUND,
//! EDGE_LOOP, VERTEX_LOOP (skipped: no extent), ORIENTED_EDGE, EDGE_CURVE, VERTEX_POINT;
//! PLANE, CYLINDRICAL_SURFACE, CONICAL_SURFACE, SPHERICAL_SURFACE, TOROIDAL_SURFACE,
//! B_SPLINE_SURFACE_WITH_KNOTS and its rational complex form (B-spline faces bounded by their
//! natural boundary only), SURFACE_OF_LINEAR_EXTRUSION of a B-spline curve; LINE, CIRCLE,
//! ELLIPSE, B_SPLINE_CURVE_WITH_KNOTS (rational too), SURFACE_CURVE and SEAM_CURVE (their 3-D
//! curve); lengths in metres with an SI prefix or a CONVERSION_BASED_UNIT (inch, foot), angles
//! in radians or degrees. The rest (SURFACE_OF_REVOLUTION, OFFSET_SURFACE, other extrusions,
//! trimmed B-spline faces) is an error naming the face, or skipped and listed with
//! `skip_unsupported`.

use super::part21::{Exchange, Instance, Value};
use crate::analytic::{Cone, Cylinder, Plane, Sphere, Torus};
use crate::boundary::{unwrap, BoundaryLoop, EdgeCurve, FaceBoundary};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::{AnySurface, Face, Model, Surface};
use core::f64::consts::TAU;
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// What went wrong in a file: the instance (number, type, line), the face that needed it, and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}{message}", instance.as_ref().map_or(String::new(), |(n, t, l)| format!("line {l}, #{n} ({t}): ")), face.map_or(String::new(), |f| format!("in face #{f}: ")))]
pub struct ImportError {
    /// (number, type, line) of the instance.
    pub instance: Option<(u64, String, usize)>,
    /// The face being read.
    pub face: Option<u64>,
    /// What is wrong, and what to do.
    pub message: String,
}

/// Options of [`import`].
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct ImportOptions {
    /// Skip faces of unsupported geometry (listed in [`Imported::skipped`]) instead of failing.
    pub skip_unsupported: bool,
}

impl ImportOptions {
    /// Skipping unsupported faces.
    pub fn skipping_unsupported(mut self) -> Self {
        self.skip_unsupported = true;
        self
    }
}

/// The result of [`import`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Imported {
    /// The faces, in millimetres.
    pub model: Model,
    /// The STEP instance number of each face of the model, in order.
    pub instances: Vec<u64>,
    /// The STEP type of each face's surface, in order (PLANE, CYLINDRICAL_SURFACE, …).
    pub surface_types: Vec<String>,
    /// The area of each face (mm²), in order: Green's theorem over its loops in the parameter
    /// plane, on polygons of the edges 4 and 8 times finer than those of the point-in-face
    /// test, extrapolated to zero step (Richardson).
    pub areas: Vec<f64>,
    /// The faces skipped (with `skip_unsupported`) and why.
    pub skipped: Vec<String>,
    /// The file's length unit and its size in millimetres.
    pub unit: (String, f64),
}

struct Reader<'x> {
    x: &'x Exchange,
    scale: f64,
    angle: f64,
    face: Option<u64>,
}

type R<T> = Result<T, ImportError>;

impl<'x> Reader<'x> {
    fn err(&self, n: Option<u64>, message: impl Into<String>) -> ImportError {
        ImportError {
            instance: n.and_then(|n| self.x.instances.get(&n).map(|i| (n, i.type_name(), i.line))),
            face: self.face,
            message: message.into(),
        }
    }
    fn get(&self, n: u64) -> R<&'x Instance> {
        self.x
            .instances
            .get(&n)
            .ok_or_else(|| self.err(None, format!("#{n} is referenced but not defined")))
    }
    /// The parameters of instance `n`, which must be one of `names`.
    fn params(&self, n: u64, names: &[&str]) -> R<(&'x str, &'x [Value])> {
        let i = self.get(n)?;
        for e in &i.parts {
            if names.contains(&e.name.as_str()) {
                return Ok((e.name.as_str(), &e.params));
            }
        }
        Err(self.err(Some(n), format!("expected {}", names.join(" or "))))
    }
    fn param<'p>(&self, n: u64, p: &'p [Value], k: usize) -> R<&'p Value> {
        p.get(k)
            .ok_or_else(|| self.err(Some(n), format!("parameter {} is missing", k + 1)))
    }
    fn reference(&self, n: u64, p: &[Value], k: usize) -> R<u64> {
        self.param(n, p, k)?.as_ref_id().ok_or_else(|| {
            self.err(
                Some(n),
                format!("parameter {} must be a reference #…", k + 1),
            )
        })
    }
    fn number(&self, n: u64, p: &[Value], k: usize) -> R<f64> {
        let v = match self.param(n, p, k)? {
            Value::Typed(_, v) => v.as_ref(),
            v => v,
        };
        v.as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(Some(n), format!("parameter {} must be a number", k + 1)))
    }
    fn boolean(&self, n: u64, p: &[Value], k: usize) -> R<bool> {
        match self.param(n, p, k)? {
            Value::Enum(e) if e == "T" => Ok(true),
            Value::Enum(e) if e == "F" => Ok(false),
            _ => Err(self.err(Some(n), format!("parameter {} must be .T. or .F.", k + 1))),
        }
    }
    fn list<'p>(&self, n: u64, p: &'p [Value], k: usize) -> R<&'p [Value]> {
        self.param(n, p, k)?
            .as_list()
            .ok_or_else(|| self.err(Some(n), format!("parameter {} must be a list (…)", k + 1)))
    }
    /// A CARTESIAN_POINT in millimetres.
    fn point(&self, n: u64) -> R<Vector3<f64>> {
        let (_, p) = self.params(n, &["CARTESIAN_POINT"])?;
        let c = self.list(n, p, 1)?;
        let xs: Vec<f64> = c.iter().filter_map(Value::as_f64).collect();
        if xs.len() != c.len() || !(2..=3).contains(&xs.len()) || !xs.iter().all(|x| x.is_finite())
        {
            return Err(self.err(Some(n), "the coordinates must be 2 or 3 finite numbers"));
        }
        Ok(Vector3::new(xs[0], xs[1], xs.get(2).copied().unwrap_or(0.0)) * self.scale)
    }
    /// A DIRECTION, normalized.
    fn direction(&self, n: u64) -> R<Vector3<f64>> {
        let (_, p) = self.params(n, &["DIRECTION"])?;
        let c = self.list(n, p, 1)?;
        let xs: Vec<f64> = c.iter().filter_map(Value::as_f64).collect();
        if xs.len() != c.len() || !(2..=3).contains(&xs.len()) {
            return Err(self.err(Some(n), "the direction ratios must be 2 or 3 numbers"));
        }
        let d = Vector3::new(xs[0], xs[1], xs.get(2).copied().unwrap_or(0.0));
        let l = d.norm();
        if !(l.is_finite() && l > 1e-300) {
            return Err(self.err(Some(n), "a zero-length (or non-finite) direction"));
        }
        Ok(d / l)
    }
    /// An AXIS2_PLACEMENT_3D as a rigid motion local → model (x = ref_direction made
    /// orthogonal to the axis z).
    fn placement(&self, n: u64) -> R<SE3<f64>> {
        let (_, p) = self.params(n, &["AXIS2_PLACEMENT_3D"])?;
        let o = self.point(self.reference(n, p, 1)?)?;
        let z = match self.param(n, p, 2)? {
            Value::Unset => Vector3::z(),
            _ => self.direction(self.reference(n, p, 2)?)?,
        };
        let x0 = match p.get(3) {
            Some(Value::Ref(r)) => self.direction(*r)?,
            _ => {
                if z.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                }
            }
        };
        let x = x0 - z * x0.dot(&z);
        if x.norm() < 1e-9 {
            return Err(self.err(Some(n), "the reference direction is parallel to the axis"));
        }
        let x = x.normalize();
        let y = z.cross(&x);
        let m = Matrix3::from_columns(&[x, y, z]);
        Ok(SE3::from_parts(SO3::from_matrix_unchecked(m), o))
    }
    fn length(&self, n: u64, p: &[Value], k: usize) -> R<f64> {
        Ok(self.number(n, p, k)? * self.scale)
    }
}

/// The size of the file's length unit in millimetres and its name; the size of its plane-angle
/// unit in radians.
fn units(x: &Exchange) -> Result<((String, f64), f64), ImportError> {
    let mut lengths: Vec<(String, f64)> = Vec::new();
    let mut angle = 1.0;
    let prefix = |p: &Value| match p {
        Value::Enum(e) => match e.as_str() {
            "MILLI" => Some(1e-3),
            "CENTI" => Some(1e-2),
            "DECI" => Some(1e-1),
            "MICRO" => Some(1e-6),
            "NANO" => Some(1e-9),
            "KILO" => Some(1e3),
            _ => None,
        },
        Value::Unset => Some(1.0),
        _ => None,
    };
    // The units the representation contexts assign (an inch is defined through a millimetre
    // that is not itself a unit of the file).
    let assigned: Vec<u64> = x
        .instances
        .values()
        .filter_map(|i| i.part("GLOBAL_UNIT_ASSIGNED_CONTEXT"))
        .filter_map(|e| e.params.first().and_then(Value::as_list))
        .flat_map(|l| l.iter().filter_map(Value::as_ref_id))
        .collect();
    for (n, i) in &x.instances {
        if !assigned.is_empty() && !assigned.contains(n) {
            continue;
        }
        let err = |m: String| ImportError {
            instance: Some((*n, i.type_name(), i.line)),
            face: None,
            message: m,
        };
        if i.part("LENGTH_UNIT").is_some() {
            if let Some(si) = i.part("SI_UNIT") {
                let f = si
                    .params
                    .first()
                    .and_then(prefix)
                    .ok_or_else(|| err("an unknown SI prefix".into()))?;
                let name = match si.params.first() {
                    Some(Value::Enum(e)) => format!("{}METRE", e),
                    _ => "METRE".into(),
                };
                lengths.push((name, f * 1000.0));
            } else if let Some(c) = i.part("CONVERSION_BASED_UNIT") {
                let name = c
                    .params
                    .first()
                    .and_then(Value::as_str)
                    .unwrap_or("")
                    .to_ascii_uppercase();
                let mm = match name.as_str() {
                    "INCH" => 25.4,
                    "FOOT" => 304.8,
                    "MILLIMETRE" | "MILLIMETER" => 1.0,
                    _ => {
                        return Err(err(format!(
                            "the length unit '{name}' is not known: use mm, m or inch"
                        )))
                    }
                };
                lengths.push((name, mm));
            }
        }
        if i.part("PLANE_ANGLE_UNIT").is_some() && i.part("CONVERSION_BASED_UNIT").is_some() {
            let name = i
                .part("CONVERSION_BASED_UNIT")
                .and_then(|c| c.params.first())
                .and_then(Value::as_str)
                .unwrap_or("");
            if name.eq_ignore_ascii_case("DEGREE") || name.eq_ignore_ascii_case("DEGREES") {
                angle = core::f64::consts::PI / 180.0;
            }
        }
    }
    lengths.dedup();
    match lengths.as_slice() {
        [] => Ok((("MILLIMETRE (no unit given)".into(), 1.0), angle)),
        [one] => Ok((one.clone(), angle)),
        [a, rest @ ..] => {
            if rest.iter().all(|b| (b.1 - a.1).abs() <= 1e-12 * a.1) {
                Ok((a.clone(), angle))
            } else {
                Err(ImportError {
                    instance: None,
                    face: None,
                    message: format!(
                        "the file declares several length units ({}): one is needed",
                        lengths
                            .iter()
                            .map(|l| l.0.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })
            }
        }
    }
}

/// Imports the faces of every solid and shell of `x` as a model named `name`.
pub fn import(x: &Exchange, name: &str, options: &ImportOptions) -> Result<Imported, ImportError> {
    let (unit, angle) = units(x)?;
    let mut r = Reader {
        x,
        scale: unit.1,
        angle,
        face: None,
    };
    // Faces of the shells, in the order of the shells and their face lists.
    let mut shells: Vec<u64> = Vec::new();
    for (n, i) in &x.instances {
        for e in &i.parts {
            match e.name.as_str() {
                "MANIFOLD_SOLID_BREP" => shells.push(r.reference(*n, &e.params, 1)?),
                "BREP_WITH_VOIDS" => {
                    shells.push(r.reference(*n, &e.params, 1)?);
                    for v in r.list(*n, &e.params, 2)? {
                        shells.extend(v.as_ref_id());
                    }
                }
                "SHELL_BASED_SURFACE_MODEL" => {
                    for v in r.list(*n, &e.params, 1)? {
                        shells.extend(v.as_ref_id());
                    }
                }
                _ => {}
            }
        }
    }
    if shells.is_empty() {
        // Loose shells.
        for (n, i) in &x.instances {
            if i.part("CLOSED_SHELL").is_some() || i.part("OPEN_SHELL").is_some() {
                shells.push(*n);
            }
        }
    }
    let mut faces: Vec<u64> = Vec::new();
    for s in &shells {
        let (_, p) = r.params(*s, &["CLOSED_SHELL", "OPEN_SHELL", "ORIENTED_CLOSED_SHELL"])?;
        for v in r.list(*s, p, 1)? {
            let f = v
                .as_ref_id()
                .ok_or_else(|| r.err(Some(*s), "a shell's faces must be references"))?;
            if !faces.contains(&f) {
                faces.push(f);
            }
        }
    }
    if faces.is_empty() {
        return Err(ImportError {
            instance: None,
            face: None,
            message: "the file has no solid or shell with faces (MANIFOLD_SOLID_BREP, CLOSED_SHELL, SHELL_BASED_SURFACE_MODEL, …)".into(),
        });
    }
    // Ids: the face's name when non-empty and unique, else f<instance>.
    let mut names: HashMap<String, usize> = HashMap::new();
    for f in &faces {
        if let Ok((_, p)) = r.params(*f, &["ADVANCED_FACE", "FACE_SURFACE"]) {
            if let Some(s) = p.first().and_then(Value::as_str).filter(|s| !s.is_empty()) {
                *names.entry(s.to_string()).or_default() += 1;
            }
        }
    }
    let mut out = Vec::new();
    let mut instances = Vec::new();
    let mut types = Vec::new();
    let mut areas = Vec::new();
    let mut skipped = Vec::new();
    for &f in &faces {
        r.face = Some(f);
        let (_, p) = r.params(f, &["ADVANCED_FACE", "FACE_SURFACE"])?;
        let name = p.first().and_then(Value::as_str).unwrap_or("");
        // A name that reads as another face's generated id would clash with it.
        let generated = name
            .strip_prefix('f')
            .and_then(|n| n.parse::<u64>().ok())
            .is_some_and(|n| faces.contains(&n));
        let id = if !name.is_empty() && names.get(name) == Some(&1) && !generated {
            name.to_string()
        } else {
            format!("f{f}")
        };
        match face(&r, f, p, &id) {
            Ok((face, ty, area)) => {
                out.push(face);
                instances.push(f);
                types.push(ty);
                areas.push(area);
            }
            Err(e) if options.skip_unsupported && e.message.contains("not supported") => {
                skipped.push(e.to_string());
            }
            Err(e) => return Err(e),
        }
    }
    let model = Model::new(name, "mm", out).map_err(|e| ImportError {
        instance: None,
        face: None,
        message: e.to_string(),
    })?;
    Ok(Imported {
        model,
        instances,
        surface_types: types,
        areas,
        skipped,
        unit,
    })
}

/// One face: its surface, placement, orientation and loops; its STEP surface type and area.
fn face(r: &Reader<'_>, f: u64, p: &[Value], id: &str) -> R<(Face, String, f64)> {
    let bounds = r.list(f, p, 1)?;
    let surface_ref = r.reference(f, p, 2)?;
    let same_sense = r.boolean(f, p, 3)?;
    let (ty, surface, placement) = surface(r, surface_ref)?;
    let local = placement.inverse();
    let period_u = surface.domain().periodic_u.then_some(TAU);
    let period_v = surface.domain().periodic_v.then_some(TAU);
    let mut loops = Vec::new();
    let mut loop_areas = Vec::new();
    for b in bounds {
        let b = b
            .as_ref_id()
            .ok_or_else(|| r.err(Some(f), "a face's bounds must be references"))?;
        let (kind, bp) = r.params(b, &["FACE_OUTER_BOUND", "FACE_BOUND"])?;
        let lp = r.reference(b, bp, 1)?;
        if r.params(lp, &["VERTEX_LOOP"]).is_ok() {
            continue; // a point: no extent
        }
        let (_, lpp) = r.params(lp, &["EDGE_LOOP"])?;
        let mut edges = Vec::new();
        for oe in r.list(lp, lpp, 1)? {
            let oe = oe
                .as_ref_id()
                .ok_or_else(|| r.err(Some(lp), "a loop's edges must be references"))?;
            edges.push(oriented_edge(r, oe)?);
        }
        if edges.is_empty() {
            return Err(r.err(Some(lp), "an edge loop without edges"));
        }
        // Closed: each edge starts where the previous ended.
        let tol = 1e-6
            * (1.0
                + edges
                    .iter()
                    .map(|e| e.point(0.0).norm())
                    .fold(0.0, f64::max));
        for k in 0..edges.len() {
            let end = edges[k].point(1.0);
            let next = edges[(k + 1) % edges.len()].point(0.0);
            if (end - next).norm() > tol.max(1e-6) {
                return Err(r.err(
                    Some(lp),
                    format!(
                        "the loop does not close: edge {} ends {:.3e} mm from where edge {} starts",
                        k + 1,
                        (end - next).norm(),
                        (k + 2 - 1) % edges.len() + 1
                    ),
                ));
            }
        }
        // The polygon of the point-in-face test: 2° pieces, 4× finer where an ellipse or a
        // B-spline edge lies on a curved surface (its image in (u, v) bends there).
        let bends = !matches!(surface, AnySurface::Plane(_))
            && edges
                .iter()
                .any(|e| matches!(e, EdgeCurve::Ellipse { .. } | EdgeCurve::Nurbs { .. }));
        let uv = loop_uv(
            r,
            f,
            &surface,
            &local,
            &edges,
            if bends { 4 } else { 1 },
            period_u,
            period_v,
        )?;
        // The area inside the loop (Green's theorem on 4× and 8× finer polygons, extrapolated;
        // a B-spline face, bounded by its natural boundary, is integrated over its box instead).
        if matches!(surface, AnySurface::Nurbs(_)) {
            loop_areas.push(green(&surface, &uv));
        } else {
            // Richardson: the trapezoidal error is c h² on the curved edges.
            let a4 = green(
                &surface,
                &loop_uv(r, f, &surface, &local, &edges, 4, period_u, period_v)?,
            );
            let a8 = green(
                &surface,
                &loop_uv(r, f, &surface, &local, &edges, 8, period_u, period_v)?,
            );
            loop_areas.push((4.0 * a8 - a4) / 3.0);
        }
        if let (Some(first), Some(last)) = (uv.first(), uv.last()) {
            // Unwrapped, a loop that goes round a periodic direction (without a seam) does not
            // close in the parameter plane.
            let open_u = period_u.is_some_and(|p| (first[0] - last[0]).abs() > 0.5 * p);
            let open_v = period_v.is_some_and(|p| (first[1] - last[1]).abs() > 0.5 * p);
            if open_u || open_v {
                return Err(r.err(Some(lp), "the loop runs round the surface's periodic direction without a seam edge: not supported yet"));
            }
        }
        loops.push(BoundaryLoop {
            edges,
            uv,
            outer: kind == "FACE_OUTER_BOUND",
        });
    }
    if loops.is_empty() {
        return Err(r.err(Some(f), "the face has no edge loop"));
    }
    if !loops.iter().any(|l| l.outer) {
        // Writers may give every loop as a FACE_BOUND: the outer one encloses the most.
        if let Some(k) = (0..loops.len()).max_by(|&a, &b| loop_areas[a].total_cmp(&loop_areas[b])) {
            loops[k].outer = true;
        }
    }
    if let AnySurface::Nurbs(n) = &surface {
        // A B-spline face: only its natural boundary (every loop point on the box edge).
        let d = n.domain();
        let on_edge = |p: &[f64; 2]| {
            let e = 1e-6 * (d.u.length() + d.v.length());
            (p[0] - d.u.min).abs() < e
                || (p[0] - d.u.max).abs() < e
                || (p[1] - d.v.min).abs() < e
                || (p[1] - d.v.max).abs() < e
        };
        if loops.len() != 1 || !loops[0].uv.iter().all(on_edge) {
            return Err(r.err(
                Some(f),
                "a B-spline face trimmed inside its parameter box is not supported yet",
            ));
        }
    }
    // The outer loop's area less the holes'.
    let area = match &surface {
        AnySurface::Nurbs(n) => nurbs_area(n),
        _ => {
            let (mut outer, mut holes) = (0.0, 0.0);
            for (l, a) in loops.iter().zip(&loop_areas) {
                if l.outer {
                    outer += a;
                } else {
                    holes += a;
                }
            }
            outer - holes
        }
    };
    let boundary = FaceBoundary::new(loops, period_u, period_v);
    let face = Face::new(id, surface, placement)
        .reversed(!same_sense)
        .bounded(boundary)
        .map_err(|e| r.err(Some(f), e.to_string()))?;
    Ok((face, ty, area))
}

/// The closed polygon in (u, v) of a loop's edges, `refine` times finer than the edges'
/// samples on curved edges, unwrapped along periodic directions.
#[allow(clippy::too_many_arguments)]
fn loop_uv(
    r: &Reader<'_>,
    f: u64,
    surface: &AnySurface,
    local: &SE3<f64>,
    edges: &[EdgeCurve],
    refine: usize,
    period_u: Option<f64>,
    period_v: Option<f64>,
) -> R<Vec<[f64; 2]>> {
    let mut uv: Vec<[f64; 2]> = Vec::new();
    let mut singular: Vec<bool> = Vec::new();
    for e in edges {
        let s = e.samples(refine);
        for q in &s[..s.len() - 1] {
            let ql = local.act_point(q);
            let prev = uv.last().copied();
            uv.push(parameters(r, f, surface, &ql, prev)?);
            singular.push(on_axis(surface, &ql));
        }
    }
    // At a pole or apex u is arbitrary: continue from the previous sample.
    for i in 0..uv.len() {
        if singular[i] {
            let prev = if i > 0 {
                uv[i - 1][0]
            } else {
                uv[(i + 1) % uv.len()][0]
            };
            uv[i][0] = prev;
        }
    }
    for (k, period) in [(0, period_u), (1, period_v)] {
        if let Some(p) = period {
            let mut xs: Vec<f64> = uv.iter().map(|x| x[k]).collect();
            unwrap(&mut xs, p, None);
            for (x, t) in uv.iter_mut().zip(xs) {
                x[k] = t;
            }
        }
    }
    // A loop through a pole that goes once round in u (a hemisphere: up the seam, down the
    // seam on its other side, round the equator) closes across the pole: the samples after it
    // move by one period.
    if let (Some(p), Some(s)) = (period_u, singular.iter().position(|&x| x)) {
        if let (Some(first), Some(last)) = (uv.first().copied(), uv.last().copied()) {
            let turns = ((last[0] - first[0]) / p).round();
            if turns != 0.0 {
                for x in &mut uv[s + 1..] {
                    x[0] -= turns * p;
                }
            }
        }
    }
    Ok(uv)
}

/// Whether a point (local frame) is at a singular point of the surface's parameters: a pole of
/// a sphere, the apex of a cone.
fn on_axis(s: &AnySurface, q: &Vector3<f64>) -> bool {
    let rho = q.xy().norm();
    match s {
        AnySurface::Sphere(sp) => rho <= 1e-9 * sp.radius(),
        AnySurface::Cone(_) => q.norm() <= 1e-9 * (1.0 + q.norm()) || rho <= 1e-12,
        _ => false,
    }
}

/// The area of the surface inside a closed (u, v) polygon: ∬ g(v) du dv = |∮ G(v) du| with
/// g = ‖ψ_u × ψ_v‖ (1 for a plane, R for a cylinder, v sin α for a cone, R² cos v for a sphere,
/// r (R + r cos v) for a torus) and G' = g; the trapezoidal rule on each polygon side.
fn green(s: &AnySurface, uv: &[[f64; 2]]) -> f64 {
    let big_g = |v: f64| match s {
        AnySurface::Cylinder(c) => c.radius() * v,
        AnySurface::Cone(c) => 0.5 * v * v * c.half_angle().sin(),
        AnySurface::Sphere(sp) => sp.radius() * sp.radius() * v.sin(),
        AnySurface::Torus(t) => {
            t.minor_radius() * (t.major_radius() * v + t.minor_radius() * v.sin())
        }
        _ => v,
    };
    let n = uv.len();
    let mut sum = 0.0;
    if let AnySurface::Extrusion(e) = s {
        // g = ‖c'(u)‖ depends on u: ∬ g du dv = |∮ v g(u) du|.
        let h = |u: f64, v: f64| v * e.curve().eval(u).d1.norm();
        for i in 0..n {
            let [ua, va] = uv[i];
            let [ub, vb] = uv[(i + 1) % n];
            sum += 0.5 * (h(ua, va) + h(ub, vb)) * (ub - ua);
        }
        return sum.abs();
    }
    for i in 0..n {
        let [ua, va] = uv[i];
        let [ub, vb] = uv[(i + 1) % n];
        sum += 0.5 * (big_g(va) + big_g(vb)) * (ub - ua);
    }
    sum.abs()
}

/// The area of a whole B-spline patch: Gauss–Legendre, 4 × 4 points in each of 64 × 64 cells.
fn nurbs_area(n: &NurbsSurface) -> f64 {
    let d = n.domain();
    let x = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    let w = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    let k = 64;
    let (hu, hv) = (d.u.length() / k as f64, d.v.length() / k as f64);
    let mut a = 0.0;
    for i in 0..k {
        for j in 0..k {
            for (xa, wa) in x.iter().zip(&w) {
                for (xb, wb) in x.iter().zip(&w) {
                    let u = d.u.min + hu * (i as f64 + 0.5 + 0.5 * xa);
                    let v = d.v.min + hv * (j as f64 + 0.5 + 0.5 * xb);
                    let der = n.derivatives(u, v);
                    a += wa * wb * 0.25 * hu * hv * der.du.cross(&der.dv).norm();
                }
            }
        }
    }
    a
}

/// The surface of a face in its local frame, and the placement local → model.
fn surface(r: &Reader<'_>, s: u64) -> R<(String, AnySurface, SE3<f64>)> {
    let inst = r.get(s)?;
    let bad = |e: crate::Error| r.err(Some(s), e.to_string());
    if inst.part("B_SPLINE_SURFACE_WITH_KNOTS").is_some() || inst.part("B_SPLINE_SURFACE").is_some()
    {
        return Ok((
            "B_SPLINE_SURFACE_WITH_KNOTS".into(),
            AnySurface::Nurbs(bspline_surface(r, s)?),
            SE3::identity(),
        ));
    }
    if let Some(e) = inst.part("SURFACE_OF_LINEAR_EXTRUSION") {
        let (surface, g) = extrusion(r, s, &e.params)?;
        return Ok(("SURFACE_OF_LINEAR_EXTRUSION".into(), surface, g));
    }
    let (name, p) = r
        .params(
            s,
            &[
                "PLANE",
                "CYLINDRICAL_SURFACE",
                "CONICAL_SURFACE",
                "SPHERICAL_SURFACE",
                "TOROIDAL_SURFACE",
            ],
        )
        .map_err(|_| {
            r.err(
                Some(s),
                format!("the surface {} is not supported yet", inst.type_name()),
            )
        })?;
    let g = r.placement(r.reference(s, p, 1)?)?;
    let out = match name {
        "PLANE" => (AnySurface::Plane(Plane), g),
        "CYLINDRICAL_SURFACE" => (
            AnySurface::Cylinder(Cylinder::new(r.length(s, p, 2)?).map_err(bad)?),
            g,
        ),
        "SPHERICAL_SURFACE" => (
            AnySurface::Sphere(Sphere::new(r.length(s, p, 2)?).map_err(bad)?),
            g,
        ),
        "TOROIDAL_SURFACE" => (
            AnySurface::Torus(Torus::new(r.length(s, p, 2)?, r.length(s, p, 3)?).map_err(bad)?),
            g,
        ),
        _ => {
            // CONICAL_SURFACE: radius R at the placement, semi-angle α; the apex R / tan α
            // behind it along the axis (this crate's cone has its apex at the local origin).
            let radius = r.length(s, p, 2)?;
            let alpha = r.number(s, p, 3)? * r.angle;
            let cone = Cone::new(alpha).map_err(bad)?;
            let back = radius / alpha.tan();
            let apex = g.act_point(&Vector3::new(0.0, 0.0, -back));
            (AnySurface::Cone(cone), SE3::from_parts(*g.rotation(), apex))
        }
    };
    Ok((name.to_string(), out.0, out.1))
}

/// A SURFACE_OF_LINEAR_EXTRUSION(name, swept curve, VECTOR): the same surface as the extrusion
/// of the curve's projection on the plane normal to the direction (every point moves along the
/// direction only), placed with its local z on the direction: (surface, placement).
fn extrusion(r: &Reader<'_>, s: u64, p: &[Value]) -> R<(AnySurface, SE3<f64>)> {
    let curve = r.reference(s, p, 1)?;
    let vector = r.reference(s, p, 2)?;
    let (_, vp) = r.params(vector, &["VECTOR"])?;
    let d = r.direction(r.reference(vector, vp, 1)?)?;
    let c = bspline_curve(r, curve).map_err(|_| {
        r.err(
            Some(curve),
            "an extrusion of this curve is not supported yet (B-spline curves are)",
        )
    })?;
    let x0 = if d.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let x = (x0 - d * x0.dot(&d)).normalize();
    let y = d.cross(&x);
    let o = c.control_points()[0];
    let g = SE3::from_parts(
        SO3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, d])),
        o,
    );
    let local: Vec<Vector3<f64>> = c
        .control_points()
        .iter()
        .map(|q| {
            let w = q - o;
            Vector3::new(w.dot(&x), w.dot(&y), 0.0)
        })
        .collect();
    let flat = NurbsCurve::new(
        c.degree(),
        c.knots().to_vec(),
        local,
        Some(c.weights().to_vec()),
    )
    .map_err(|e| r.err(Some(curve), format!("inconsistent B-spline curve: {e}")))?;
    let e = crate::swept::Extrusion::new(flat).map_err(|e| r.err(Some(s), e.to_string()))?;
    Ok((AnySurface::Extrusion(e), g))
}

/// The parameter of the point of a planar curve (local xy) nearest (x, y): the best of 257
/// samples, then Newton steps kept in the domain.
fn invert_curve(c: &NurbsCurve, x: f64, y: f64, hint: Option<f64>) -> f64 {
    let d = c.domain();
    let q = Vector3::new(x, y, 0.0);
    // From the previous sample of a loop (continuation), kept when it lands on the point.
    if let Some(h) = hint {
        let t = newton_on_curve(c, &q, d.clamp(h));
        if (c.eval(t).point - q).norm() <= 1e-9 * (1.0 + q.norm()) {
            return t;
        }
    }
    let n = 256;
    let t = (0..=n)
        .map(|k| d.min + d.length() * k as f64 / n as f64)
        .min_by(|a, b| {
            (c.eval(*a).point - q)
                .norm()
                .total_cmp(&(c.eval(*b).point - q).norm())
        })
        .unwrap_or(d.min);
    newton_on_curve(c, &q, t)
}

/// Newton's method for the foot of `q` on a curve from `t`, kept in the domain.
fn newton_on_curve(c: &NurbsCurve, q: &Vector3<f64>, mut t: f64) -> f64 {
    let d = c.domain();
    for _ in 0..30 {
        let e = c.eval(t);
        let r = e.point - q;
        let f1 = r.dot(&e.d1);
        let f2 = e.d1.dot(&e.d1) + r.dot(&e.d2);
        if f2.abs() <= 0.0 || !f2.is_finite() {
            break;
        }
        let next = d.clamp(t - f1 / f2);
        let done = (next - t).abs() < 1e-15 * (1.0 + d.length());
        t = next;
        if done {
            break;
        }
    }
    t
}

/// Knots with multiplicities expanded.
fn knots(r: &Reader<'_>, n: u64, mults: &[Value], values: &[Value]) -> R<Vec<f64>> {
    if mults.len() != values.len() {
        return Err(r.err(
            Some(n),
            format!(
                "{} knot multiplicities for {} knots",
                mults.len(),
                values.len()
            ),
        ));
    }
    let mut out = Vec::new();
    for (m, k) in mults.iter().zip(values) {
        let m = match m {
            Value::Integer(i) if (1..=64).contains(i) => *i as usize,
            _ => {
                return Err(r.err(
                    Some(n),
                    "a knot multiplicity must be an integer from 1 to 64",
                ))
            }
        };
        let k = k
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| r.err(Some(n), "a knot must be a number"))?;
        out.extend(std::iter::repeat_n(k, m));
    }
    Ok(out)
}

fn bspline_surface(r: &Reader<'_>, s: u64) -> R<NurbsSurface> {
    let inst = r.get(s)?;
    let base = inst
        .part("B_SPLINE_SURFACE_WITH_KNOTS")
        .filter(|e| e.params.len() >= 12)
        .map(|e| (e.params.as_slice(), None))
        .or_else(|| {
            inst.part("B_SPLINE_SURFACE").map(|e| {
                (
                    e.params.as_slice(),
                    inst.part("B_SPLINE_SURFACE_WITH_KNOTS"),
                )
            })
        })
        .ok_or_else(|| r.err(Some(s), "expected B_SPLINE_SURFACE_WITH_KNOTS"))?;
    // Simple form: (name, du, dv, grid, form, uc, vc, si, um, vm, uk, vk, spec); complex form:
    // B_SPLINE_SURFACE(du, dv, grid, form, uc, vc, si) B_SPLINE_SURFACE_WITH_KNOTS(um, vm, uk, vk, spec).
    let (p, k): (&[Value], &[Value]) = match base {
        (p, None) => (&p[1..], &p[8..12]),
        (p, Some(kw)) => {
            let p = if matches!(p.first(), Some(Value::Str(_))) {
                &p[1..]
            } else {
                p
            };
            (p, kw.params.as_slice())
        }
    };
    let int = |v: &Value| match v {
        Value::Integer(i) if (1..=crate::nurbs::MAX_DEGREE as i64).contains(i) => Ok(*i as usize),
        _ => Err(r.err(
            Some(s),
            "a degree must be an integer from 1 to the supported maximum",
        )),
    };
    let du = int(r.param(s, p, 0)?)?;
    let dv = int(r.param(s, p, 1)?)?;
    let grid = r.list(s, p, 2)?;
    let mut points = Vec::new();
    for row in grid {
        let row = row
            .as_list()
            .ok_or_else(|| r.err(Some(s), "the control grid must be a list of lists"))?;
        let mut out = Vec::new();
        for c in row {
            out.push(
                r.point(
                    c.as_ref_id()
                        .ok_or_else(|| r.err(Some(s), "a control point must be a reference"))?,
                )?,
            );
        }
        points.push(out);
    }
    let lists = |k: &[Value], i: usize| -> R<Vec<Value>> {
        k.get(i)
            .and_then(Value::as_list)
            .map(<[Value]>::to_vec)
            .ok_or_else(|| r.err(Some(s), "the knot lists are missing"))
    };
    let ku = knots(r, s, &lists(k, 0)?, &lists(k, 2)?)?;
    let kv = knots(r, s, &lists(k, 1)?, &lists(k, 3)?)?;
    let weights = match inst.part("RATIONAL_B_SPLINE_SURFACE") {
        None => None,
        Some(w) => {
            let rows = w
                .params
                .first()
                .and_then(Value::as_list)
                .ok_or_else(|| r.err(Some(s), "the weights must be a list of lists"))?;
            Some(
                rows.iter()
                    .map(|row| {
                        row.as_list()
                            .map(|v| v.iter().filter_map(Value::as_f64).collect::<Vec<f64>>())
                            .ok_or_else(|| r.err(Some(s), "the weights must be a list of lists"))
                    })
                    .collect::<R<Vec<_>>>()?,
            )
        }
    };
    NurbsSurface::new(du, dv, ku, kv, points, weights)
        .map_err(|e| r.err(Some(s), format!("inconsistent B-spline surface: {e}")))
}

fn bspline_curve(r: &Reader<'_>, c: u64) -> R<NurbsCurve> {
    let inst = r.get(c)?;
    let (p, k): (&[Value], &[Value]) = if let Some(e) = inst
        .part("B_SPLINE_CURVE_WITH_KNOTS")
        .filter(|e| e.params.len() >= 9)
    {
        (&e.params[1..], &e.params[6..9])
    } else {
        let b = inst
            .part("B_SPLINE_CURVE")
            .ok_or_else(|| r.err(Some(c), "expected B_SPLINE_CURVE_WITH_KNOTS"))?;
        let kw = inst
            .part("B_SPLINE_CURVE_WITH_KNOTS")
            .ok_or_else(|| r.err(Some(c), "expected B_SPLINE_CURVE_WITH_KNOTS"))?;
        let p = if matches!(b.params.first(), Some(Value::Str(_))) {
            &b.params[1..]
        } else {
            &b.params[..]
        };
        (p, &kw.params[..])
    };
    let degree = match r.param(c, p, 0)? {
        Value::Integer(i) if (1..=crate::nurbs::MAX_DEGREE as i64).contains(i) => *i as usize,
        _ => {
            return Err(r.err(
                Some(c),
                "the degree must be an integer from 1 to the supported maximum",
            ))
        }
    };
    let pts = r
        .list(c, p, 1)?
        .iter()
        .map(|v| {
            r.point(
                v.as_ref_id()
                    .ok_or_else(|| r.err(Some(c), "a control point must be a reference"))?,
            )
        })
        .collect::<R<Vec<_>>>()?;
    let mults = k
        .first()
        .and_then(Value::as_list)
        .ok_or_else(|| r.err(Some(c), "the knot multiplicities are missing"))?;
    let values = k
        .get(1)
        .and_then(Value::as_list)
        .ok_or_else(|| r.err(Some(c), "the knots are missing"))?;
    let kn = knots(r, c, mults, values)?;
    let weights = inst
        .part("RATIONAL_B_SPLINE_CURVE")
        .and_then(|w| w.params.first())
        .and_then(Value::as_list)
        .map(|v| v.iter().filter_map(Value::as_f64).collect());
    NurbsCurve::new(degree, kn, pts, weights)
        .map_err(|e| r.err(Some(c), format!("inconsistent B-spline curve: {e}")))
}

/// The end angle of an arc from angle `a` to the angle `b` of its end point, running forward
/// (increasing) or backward; a whole turn when the edge is closed.
fn angle_end(a: f64, b: f64, closed: bool, forward: bool) -> f64 {
    let turn = |d: f64| if closed || d == 0.0 { TAU } else { d };
    if forward {
        a + turn((b - a).rem_euclid(TAU))
    } else {
        a - turn((a - b).rem_euclid(TAU))
    }
}

/// An ORIENTED_EDGE as the curve traversed from its start to its end.
fn oriented_edge(r: &Reader<'_>, oe: u64) -> R<EdgeCurve> {
    let (_, p) = r.params(oe, &["ORIENTED_EDGE"])?;
    let ec = r.reference(oe, p, 3)?;
    let orientation = r.boolean(oe, p, 4)?;
    let (_, e) = r.params(ec, &["EDGE_CURVE"])?;
    let vertex = |k: usize| -> R<Vector3<f64>> {
        let v = r.reference(ec, e, k)?;
        let (_, vp) = r.params(v, &["VERTEX_POINT"])?;
        r.point(r.reference(v, vp, 1)?)
    };
    let (v1, v2) = (vertex(1)?, vertex(2)?);
    let mut curve = r.reference(ec, e, 3)?;
    let same_sense = r.boolean(ec, e, 4)?;
    let (start, end) = if orientation { (v1, v2) } else { (v2, v1) };
    let forward = same_sense == orientation;
    // SURFACE_CURVE / SEAM_CURVE: the 3-D curve.
    if let Ok((_, sc)) = r.params(curve, &["SURFACE_CURVE", "SEAM_CURVE"]) {
        curve = r.reference(curve, sc, 1)?;
    }
    let inst = r.get(curve)?;
    if inst.part("LINE").is_some() {
        return Ok(EdgeCurve::Segment(start, end));
    }
    if let Some(ci) = inst.part("CIRCLE") {
        let g = r.placement(r.reference(curve, &ci.params, 1)?)?;
        let radius = r.length(curve, &ci.params, 2)?;
        let (centre, x, y) = (
            *g.translation(),
            g.act_vector(&Vector3::x()),
            g.act_vector(&Vector3::y()),
        );
        let angle = |q: &Vector3<f64>| (q - centre).dot(&y).atan2((q - centre).dot(&x));
        let (a, b) = (angle(&start), angle(&end));
        let closed = (start - end).norm() <= 1e-9 * (1.0 + radius);
        let t1 = angle_end(a, b, closed, forward);
        return Ok(EdgeCurve::Arc {
            centre,
            x,
            y,
            radius,
            t0: a,
            t1,
        });
    }
    if let Some(el) = inst.part("ELLIPSE") {
        let g = r.placement(r.reference(curve, &el.params, 1)?)?;
        let (a, b) = (
            r.length(curve, &el.params, 2)?,
            r.length(curve, &el.params, 3)?,
        );
        if !(a > 0.0 && b > 0.0) {
            return Err(r.err(Some(curve), "the semi-axes of an ellipse must be positive"));
        }
        let (centre, x, y) = (
            *g.translation(),
            g.act_vector(&Vector3::x()),
            g.act_vector(&Vector3::y()),
        );
        // The parameter of a point of the ellipse: the angle of its scaled coordinates.
        let param = |q: &Vector3<f64>| ((q - centre).dot(&y) / b).atan2((q - centre).dot(&x) / a);
        let (s, e) = (param(&start), param(&end));
        let closed = (start - end).norm() <= 1e-9 * (1.0 + a);
        let t1 = angle_end(s, e, closed, forward);
        return Ok(EdgeCurve::Ellipse {
            centre,
            x,
            y,
            a,
            b,
            t0: s,
            t1,
        });
    }
    if inst.part("B_SPLINE_CURVE_WITH_KNOTS").is_some() {
        let c = bspline_curve(r, curve)?;
        let dom = c.domain();
        let param_of = |q: &Vector3<f64>| {
            let n = 400;
            (0..=n)
                .map(|k| dom.min + dom.length() * k as f64 / n as f64)
                .min_by(|a, b| {
                    (c.eval(*a).point - q)
                        .norm()
                        .total_cmp(&(c.eval(*b).point - q).norm())
                })
                .unwrap_or(dom.min)
        };
        let (t0, t1) = if (start - end).norm() <= 1e-9 * (1.0 + start.norm()) {
            if forward {
                (dom.min, dom.max)
            } else {
                (dom.max, dom.min)
            }
        } else {
            (param_of(&start), param_of(&end))
        };
        return Ok(EdgeCurve::Nurbs { curve: c, t0, t1 });
    }
    Err(r.err(
        Some(curve),
        format!("the edge curve {} is not supported yet", inst.type_name()),
    ))
}

/// The parameters (u, v) of a point `q` of the surface (local frame); `prev`, those of the
/// previous point of a loop, seed the inversion of swept curves.
fn parameters(
    r: &Reader<'_>,
    f: u64,
    s: &AnySurface,
    q: &Vector3<f64>,
    prev: Option<[f64; 2]>,
) -> R<[f64; 2]> {
    let ang = |y: f64, x: f64| y.atan2(x).rem_euclid(TAU);
    Ok(match s {
        AnySurface::Plane(_) => [q.x, q.y],
        AnySurface::Cylinder(_) => [ang(q.y, q.x), q.z],
        AnySurface::Cone(c) => [ang(q.y, q.x), q.z / c.half_angle().cos()],
        AnySurface::Sphere(_) => [ang(q.y, q.x), q.z.atan2(q.xy().norm())],
        AnySurface::Torus(t) => [ang(q.y, q.x), q.z.atan2(q.xy().norm() - t.major_radius())],
        AnySurface::Nurbs(n) => invert(n, q),
        AnySurface::Extrusion(e) => [invert_curve(e.curve(), q.x, q.y, prev.map(|p| p[0])), q.z],
        _ => return Err(r.err(Some(f), "no parameters for this surface")),
    })
}

/// The parameters of the point of a B-spline surface nearest `q`: the best of a 33 × 33 grid,
/// then Gauss–Newton steps kept in the box.
fn invert(n: &NurbsSurface, q: &Vector3<f64>) -> [f64; 2] {
    let d = n.domain();
    let k = 32;
    let mut best = (d.u.min, d.v.min, f64::INFINITY);
    for i in 0..=k {
        for j in 0..=k {
            let (u, v) = (
                d.u.min + d.u.length() * i as f64 / k as f64,
                d.v.min + d.v.length() * j as f64 / k as f64,
            );
            let e = (n.point(u, v) - q).norm_squared();
            if e < best.2 {
                best = (u, v, e);
            }
        }
    }
    let (mut u, mut v) = (best.0, best.1);
    for _ in 0..30 {
        let der = n.derivatives(u, v);
        let r = der.point - q;
        let a = nalgebra::Matrix2::new(
            der.du.dot(&der.du),
            der.du.dot(&der.dv),
            der.du.dot(&der.dv),
            der.dv.dot(&der.dv),
        );
        let b = nalgebra::Vector2::new(-r.dot(&der.du), -r.dot(&der.dv));
        let Some(step) = a.lu().solve(&b) else { break };
        u = d.u.clamp(u + step.x);
        v = d.v.clamp(v + step.y);
        if step.norm() < 1e-14 * (1.0 + d.u.length() + d.v.length()) {
            break;
        }
    }
    [u, v]
}
