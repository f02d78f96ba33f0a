//! The B-rep of an exchange file as the faces of a [`Model`]: shells, advanced faces, their
//! loops and edges, the surfaces and curves, and the length unit.
//!
//! Analytic STEP surfaces become the analytic surfaces of this crate (a PLANE a [`crate::analytic::Plane`], a
//! TOROIDAL_SURFACE a [`crate::analytic::Torus`], …), placed by their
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
//! B_SPLINE_SURFACE_WITH_KNOTS and its rational complex form (trimmed by any loops: the edges
//! are mapped into (u, v) by Gauss–Newton inversion, continued from sample to sample),
//! SURFACE_OF_LINEAR_EXTRUSION and SURFACE_OF_REVOLUTION of lines, circles, ellipses and
//! B-spline curves (analytic where the sweep is: a line extruded is a plane, a circle extruded
//! along its normal a cylinder, a line revolved in a plane with the axis a cylinder, plane or
//! cone, a circle revolved in a plane through the axis a sphere or torus; the others sweeps of
//! exact B-splines, ellipses as rational quadratics), OFFSET_SURFACE of an
//! analytic surface (itself analytic: a plane, a cylinder or sphere of another radius, …);
//! LINE, CIRCLE, ELLIPSE, B_SPLINE_CURVE_WITH_KNOTS (rational too), TRIMMED_CURVE (its basis,
//! run backwards when its sense does not agree; the vertices bound the edge), SURFACE_CURVE and
//! SEAM_CURVE (their 3-D curve, and their PCURVEs: a loop's polygon in (u, v) is taken from
//! the pcurve on the face's surface where it agrees with the 3-D edge at the same parameters,
//! otherwise the 3-D edge is projected onto the surface; see [`Imported::edges_from_pcurves`]);
//! lengths in metres with an SI prefix or a CONVERSION_BASED_UNIT (inch, foot),
//! angles in radians or degrees. Periodic faces may come with seam edges or without them (a
//! cylinder between two circles, a spherical cap inside one: see the face reader). The rest
//! (offsets of B-spline and swept surfaces, sweeps of other curves or off a plane through the
//! axis, loops
//! that go round v, or round u more than once, without a seam edge) is an error naming the
//! face, or skipped and listed with `skip_unsupported`. Assemblies that place components (ITEM_DEFINED_TRANSFORMATION
//! between different placements, MAPPED_ITEM) are refused: every shell is read in the file's
//! one coordinate system.

use super::geometry::{bspline_curve, invert_curve, parameters, surface};
use super::part21::{Exchange, Value};
use super::pcurve::{self, UvMap};
use super::reader::{Reader, R};
use crate::boundary::{first_gap, periods, unwrap, BoundaryLoop, EdgeCurve, FaceBoundary};
use crate::nurbs::NurbsSurface;
use crate::{AnySurface, Face, Model, Surface};
use core::f64::consts::TAU;
use lie::SE3;
use nalgebra::Vector3;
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
    /// How many of the faces' edge uses took their (u, v) polygon from a PCURVE on the face's
    /// surface (one that agrees with the 3-D edge within 1e-6 of the surface's size).
    pub edges_from_pcurves: usize,
    /// How many edge uses the faces' loops have (the others are the 3-D edges projected onto
    /// the surface).
    pub edge_uses: usize,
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
    placements_are_identities(&r)?;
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
    let (mut edges_from_pcurves, mut edge_uses) = (0, 0);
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
            Ok((face, ty, area, (given, all))) => {
                edges_from_pcurves += given;
                edge_uses += all;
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
        edges_from_pcurves,
        edge_uses,
    })
}

/// Assemblies are not read: every shell is taken in the file's one coordinate system. A file
/// that places a component elsewhere (an ITEM_DEFINED_TRANSFORMATION between two different
/// placements, a MAPPED_ITEM) would be imported wrong, so it is refused; identity placements,
/// as writers give a single part, are accepted.
fn placements_are_identities(r: &Reader<'_>) -> R<()> {
    for (n, i) in &r.x.instances {
        if i.part("MAPPED_ITEM").is_some() {
            return Err(r.err(
                Some(*n),
                "a mapped item (a placed copy of a representation) is not supported yet: export the part as one solid",
            ));
        }
        if let Some(t) = i.part("ITEM_DEFINED_TRANSFORMATION") {
            let a = r.placement(r.reference(*n, &t.params, 2)?)?;
            let b = r.placement(r.reference(*n, &t.params, 3)?)?;
            let e = a.error_to(&b);
            if e.rotation > 1e-12 || e.translation > 1e-9 {
                return Err(r.err(
                    Some(*n),
                    format!(
                        "an assembly placing a component {:.3e} mm and {:.3e} rad away is not supported yet: export the part as one solid",
                        e.translation, e.rotation
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A loop of a face as the file gives it: its edges (each from where the previous ended),
/// whether it is the FACE_OUTER_BOUND, and the bound's orientation flag.
struct RawLoop {
    n: u64,
    edges: Vec<EdgeCurve>,
    uses: Vec<EdgeUse>,
    outer: bool,
    sense: bool,
}

/// The loop of a face bound `b` (none for a VERTEX_LOOP, which has no extent), with the
/// pcurves of its edges that lie on the face's surface `surface`.
fn read_loop(r: &Reader<'_>, f: u64, b: &Value, surface: u64) -> R<Option<RawLoop>> {
    let b = b
        .as_ref_id()
        .ok_or_else(|| r.err(Some(f), "a face's bounds must be references"))?;
    let (kind, bp) = r.params(b, &["FACE_OUTER_BOUND", "FACE_BOUND"])?;
    let lp = r.reference(b, bp, 1)?;
    let sense = r.boolean(b, bp, 2).unwrap_or(true);
    if r.params(lp, &["VERTEX_LOOP"]).is_ok() {
        return Ok(None);
    }
    let (_, lpp) = r.params(lp, &["EDGE_LOOP"])?;
    let (mut edges, mut uses) = (Vec::new(), Vec::new());
    for oe in r.list(lp, lpp, 1)? {
        let oe = oe
            .as_ref_id()
            .ok_or_else(|| r.err(Some(lp), "a loop's edges must be references"))?;
        let (e, u) = oriented_edge(r, oe, surface)?;
        edges.push(e);
        uses.push(u);
    }
    if edges.is_empty() {
        return Err(r.err(Some(lp), "an edge loop without edges"));
    }
    // Closed: each edge starts where the previous ended.
    if let Some((k, gap)) = first_gap(&edges) {
        return Err(r.err(
            Some(lp),
            format!(
                "the loop does not close: edge {} ends {gap:.3e} mm from where edge {} starts",
                k + 1,
                (k + 1) % edges.len() + 1
            ),
        ));
    }
    Ok(Some(RawLoop {
        n: lp,
        edges,
        uses,
        outer: kind == "FACE_OUTER_BOUND",
        sense,
    }))
}

/// One face: its surface, placement, orientation and loops; its STEP surface type and area.
///
/// A loop that goes once round the periodic direction u without a seam edge (a full cylinder
/// bounded by two circles, a spherical cap by one, as some writers give them) is not closed in
/// the unwrapped parameter plane: it is closed there by the level v = V, up from its end, back
/// along V and down to its start. With V above every such loop, the even-odd rule gives the
/// band between two of them; a face with an odd number of them holds a pole, and V is the
/// domain's end on the side the loops' orientation puts the face (the face lies left of its
/// loops seen from its outward normal: above a loop that runs towards +u when the face agrees
/// with ψ_u × ψ_v). Its area is the sum of the closed polygons' signed areas (the levels
/// cancel), less the holes'.
fn face(r: &Reader<'_>, f: u64, p: &[Value], id: &str) -> R<(Face, String, f64, (usize, usize))> {
    let bounds = r.list(f, p, 1)?;
    let surface_ref = r.reference(f, p, 2)?;
    let (ty, placed) = surface(r, surface_ref)?;
    let (surface, placement, uv_map) = (placed.surface, placed.placement, placed.uv);
    // The face's normal against the natural normal of this crate's surface.
    let same_sense = r.boolean(f, p, 3)? != placed.reversed;
    let local = placement.inverse();
    let (period_u, period_v) = periods(&surface.domain());
    let mut raws = Vec::new();
    for b in bounds {
        raws.extend(read_loop(r, f, b, surface_ref)?);
    }
    if raws.is_empty() {
        return Err(r.err(Some(f), "the face has no edge loop"));
    }
    let on = OnSurface {
        f,
        surface: &surface,
        local: &local,
        map: uv_map,
    };
    let polygon = |l: &RawLoop, refine: usize| loop_uv(r, &on, l, refine, period_u, period_v);
    // The polygons of the point-in-face test: 2° pieces, 4× finer where an ellipse or a
    // B-spline edge lies on a curved surface (its image in (u, v) bends there).
    let mut base = Vec::new();
    let mut edges = (0, 0);
    for l in &raws {
        let bends = !matches!(surface, AnySurface::Plane(_))
            && l.edges
                .iter()
                .any(|e| matches!(e, EdgeCurve::Ellipse { .. } | EdgeCurve::Nurbs { .. }));
        let (uv, given) = polygon(l, if bends { 4 } else { 1 })?;
        edges.0 += given;
        edges.1 += l.edges.len();
        base.push(uv);
    }
    // How many times each loop goes round u (and v).
    let mut turns = Vec::new();
    for (l, uv) in raws.iter().zip(&base) {
        let (Some(first), Some(last)) = (uv.first(), uv.last()) else {
            return Err(r.err(Some(l.n), "an edge loop without points"));
        };
        let round =
            |i: usize, p: Option<f64>| p.map_or(0.0, |p| ((last[i] - first[i]) / p).round());
        let (ku, kv) = (round(0, period_u), round(1, period_v));
        if kv != 0.0 || ku.abs() > 1.0 {
            return Err(r.err(Some(l.n), "the loop runs round the surface's v direction, or more than once round u, without a seam edge: not supported yet"));
        }
        turns.push(ku);
    }
    let (level, shift) = closing_level(r, f, &surface, same_sense, &raws, &base, &turns, period_v)?;
    // A loop's polygon shifted and closed; the closing sides in `pieces` steps each (the
    // area's integrands vary along them).
    let close = |mut uv: Vec<[f64; 2]>, i: usize, pieces: usize| {
        let k = turns[i];
        for p in &mut uv {
            p[1] += shift[i];
        }
        if let (Some(p), Some(v_level), Some(&[u0, v0])) = (period_u, level, uv.first()) {
            if k != 0.0 {
                for to in [[u0 + k * p, v0], [u0 + k * p, v_level], [u0, v_level]] {
                    let from = uv.last().copied().unwrap_or(to);
                    for s in 1..=pieces {
                        let t = s as f64 / pieces as f64;
                        uv.push([
                            from[0] + t * (to[0] - from[0]),
                            from[1] + t * (to[1] - from[1]),
                        ]);
                    }
                }
            }
        }
        uv
    };
    // Each loop's signed area: Green's theorem on 4× and 8× finer polygons, extrapolated
    // (Richardson: the trapezoidal error is c h² on the curved edges).
    // (On a B-spline face every vertex costs a strip integral: refinements 2 and 4 there.)
    let coarse = if matches!(surface, AnySurface::Nurbs(_)) {
        2
    } else {
        4
    };
    let mut signed = Vec::new();
    for (i, l) in raws.iter().enumerate() {
        let a4 = signed_green(&surface, &close(polygon(l, coarse)?.0, i, coarse * 64));
        let a8 = signed_green(
            &surface,
            &close(polygon(l, 2 * coarse)?.0, i, 2 * coarse * 64),
        );
        signed.push((4.0 * a8 - a4) / 3.0);
    }
    let winding = turns.iter().any(|k| *k != 0.0);
    let mut loops: Vec<BoundaryLoop> = raws
        .iter()
        .zip(base)
        .zip(&turns)
        .enumerate()
        .map(|(i, ((l, uv), &k))| BoundaryLoop {
            edges: l.edges.clone(),
            uv: close(uv, i, 1),
            // With loops round u, those are the outer ones; the others are holes.
            outer: if winding { k != 0.0 } else { l.outer },
        })
        .collect();
    if !loops.iter().any(|l| l.outer) {
        // Writers may give every loop as a FACE_BOUND: the outer one encloses the most.
        if let Some(k) =
            (0..loops.len()).max_by(|&a, &b| signed[a].abs().total_cmp(&signed[b].abs()))
        {
            loops[k].outer = true;
        }
    }
    // A B-spline face bounded by its natural boundary (one loop, every point on the box's
    // edges): its area is that of the whole patch.
    let natural = match &surface {
        AnySurface::Nurbs(n) => {
            let d = n.domain();
            let e = 1e-6 * (d.u.length() + d.v.length());
            let on_edge = |p: &[f64; 2]| {
                (p[0] - d.u.min).abs() < e
                    || (p[0] - d.u.max).abs() < e
                    || (p[1] - d.v.min).abs() < e
                    || (p[1] - d.v.max).abs() < e
            };
            loops.len() == 1 && loops[0].uv.iter().all(on_edge)
        }
        _ => false,
    };
    let holes: f64 = loops
        .iter()
        .zip(&signed)
        .filter(|(l, _)| !l.outer)
        .map(|(_, a)| a.abs())
        .sum();
    let area = match &surface {
        AnySurface::Nurbs(n) if natural => nurbs_area(n),
        // The closed polygons' signed areas, each in the direction its bound gives it.
        _ if winding => {
            raws.iter()
                .zip(&signed)
                .zip(&turns)
                .filter(|(_, k)| **k != 0.0)
                .map(|((l, a), _)| if l.sense { *a } else { -a })
                .sum::<f64>()
                .abs()
                - holes
        }
        _ => {
            loops
                .iter()
                .zip(&signed)
                .filter(|(l, _)| l.outer)
                .map(|(_, a)| a.abs())
                .sum::<f64>()
                - holes
        }
    };
    let boundary = FaceBoundary::new(loops, period_u, period_v);
    let face = Face::new(id, surface, placement)
        .reversed(!same_sense)
        .bounded(boundary)
        .map_err(|e| r.err(Some(f), e.to_string()))?;
    Ok((face, ty, area, edges))
}

/// The level V at which the loops that go round u are closed (none without such loops), and
/// the shift in v of each loop. Seen from the outward normal a face lies left of its loops:
/// above (+v) a loop that runs towards +u when the face's normal is ψ_u × ψ_v. On a surface
/// closed in v (a torus) the loops' order is cyclic: the lowest loop moves up a period until
/// the face lies below the highest one (between two loops). Then V lies above them all when
/// they are even in number; with an odd number the face holds a pole, and V is the end of the v
/// domain on the face's side of the highest loop.
#[allow(clippy::too_many_arguments)]
fn closing_level(
    r: &Reader<'_>,
    f: u64,
    surface: &AnySurface,
    same_sense: bool,
    raws: &[RawLoop],
    base: &[Vec<[f64; 2]>],
    turns: &[f64],
    period_v: Option<f64>,
) -> R<(Option<f64>, Vec<f64>)> {
    let mut shift = vec![0.0; raws.len()];
    let round: Vec<usize> = (0..raws.len()).filter(|&i| turns[i] != 0.0).collect();
    let face_above = |i: usize| ((turns[i] > 0.0) == raws[i].sense) == same_sense;
    let extreme = |shift: &[f64], high: bool| {
        let level = |i: &usize| {
            let vs = base[*i].iter().map(|p| p[1] + shift[*i]);
            if high {
                vs.fold(f64::NEG_INFINITY, f64::max)
            } else {
                -vs.fold(f64::INFINITY, f64::min)
            }
        };
        round
            .iter()
            .copied()
            .max_by(|a, b| level(a).total_cmp(&level(b)))
    };
    let Some(mut highest) = extreme(&shift, true) else {
        return Ok((None, shift));
    };
    if let Some(p) = period_v {
        for _ in 0..round.len() {
            if !face_above(highest) {
                break;
            }
            if let Some(lowest) = extreme(&shift, false) {
                shift[lowest] += p;
            }
            highest = extreme(&shift, true).unwrap_or(highest);
        }
    }
    let top = base[highest]
        .iter()
        .map(|p| p[1] + shift[highest])
        .fold(f64::NEG_INFINITY, f64::max);
    if round.len() % 2 == 0 {
        return Ok((Some(top), shift));
    }
    let d = surface.domain().v;
    let v = if face_above(highest) { d.max } else { d.min };
    if !v.is_finite() {
        return Err(r.err(
            Some(f),
            "a loop round the surface bounds no finite face (the surface is open on the face's side)",
        ));
    }
    Ok((Some(v), shift))
}

/// A face's surface as the loops' polygons need it: the face, the surface (local frame), model
/// → local, and the map of the file's (u, v) to this crate's.
struct OnSurface<'s> {
    f: u64,
    surface: &'s AnySurface,
    local: &'s SE3<f64>,
    map: Option<UvMap>,
}

/// The (u, v) of an edge's samples at the fractions `fractions` from a pcurve on the face's
/// surface, when one is read here and every sample it gives lies on the 3-D edge's sample
/// (within 1e-6 of the surface's size: the writer's tolerance); `None` otherwise. Angles are
/// brought to the turn of this crate's parameters at the middle sample (one point projected).
fn pcurve_uv(
    r: &Reader<'_>,
    on: &OnSurface<'_>,
    edge: &EdgeCurve,
    using: &EdgeUse,
    fractions: &[f64],
    prev: Option<[f64; 2]>,
) -> R<Option<Vec<[f64; 2]>>> {
    let (Some(map), Some((f0, f1))) = (on.map, using.file) else {
        return Ok(None);
    };
    let tol = 1e-6 * (1.0 + on.surface.size());
    // Checked at every fourth sample and the last (a smooth curve between them).
    let last = fractions.len().saturating_sub(1);
    let Some(mut uv) = using.pcurves.iter().find_map(|c| {
        fractions
            .iter()
            .enumerate()
            .map(|(k, &s)| {
                let uv = c.uv(f0 + (f1 - f0) * s, &map);
                let ok = uv.iter().all(|x| x.is_finite())
                    && (k % 4 != 0 && k != last || {
                        let q = on.local.act_point(&edge.point(s));
                        (on.surface.point(uv[0], uv[1]) - q).norm() <= tol
                    });
                ok.then_some(uv)
            })
            .collect::<Option<Vec<[f64; 2]>>>()
    }) else {
        return Ok(None);
    };
    if map.turns.iter().any(|&t| t) && !uv.is_empty() {
        let k = uv.len() / 2;
        let q = on.local.act_point(&edge.point(fractions[k]));
        let here = parameters(r, on.f, on.surface, &q, prev)?;
        for i in 0..2 {
            if map.turns[i] {
                let shift = TAU * ((here[i] - uv[k][i]) / TAU).round();
                for p in &mut uv {
                    p[i] += shift;
                }
            }
        }
    }
    // In the surface's domain (a B-spline surface is evaluated at its box's edge beyond it),
    // except along periodic directions.
    let d = on.surface.domain();
    let inside = |x: f64, i: &crate::Interval, periodic: bool| {
        periodic || !i.is_bounded() || i.contains(x, 1e-9 * (1.0 + i.length()))
    };
    if !uv
        .iter()
        .all(|p| inside(p[0], &d.u, d.periodic_u) && inside(p[1], &d.v, d.periodic_v))
    {
        return Ok(None);
    }
    Ok(Some(uv))
}

/// The closed polygon in (u, v) of a loop's edges, `refine` times finer than the edges'
/// samples on curved edges, unwrapped along periodic directions; and how many edges it took
/// from their pcurves (the others are projected onto the surface).
fn loop_uv(
    r: &Reader<'_>,
    on: &OnSurface<'_>,
    l: &RawLoop,
    refine: usize,
    period_u: Option<f64>,
    period_v: Option<f64>,
) -> R<(Vec<[f64; 2]>, usize)> {
    let mut uv: Vec<[f64; 2]> = Vec::new();
    let mut singular: Vec<bool> = Vec::new();
    let mut from_pcurves = 0;
    for (e, using) in l.edges.iter().zip(&l.uses) {
        let fractions = e.sample_fractions(refine);
        let fractions = &fractions[..fractions.len() - 1];
        let given = pcurve_uv(r, on, e, using, fractions, uv.last().copied())?;
        from_pcurves += usize::from(given.is_some());
        for (k, &s) in fractions.iter().enumerate() {
            let ql = on.local.act_point(&e.point(s));
            match &given {
                Some(g) => uv.push(g[k]),
                None => {
                    let prev = uv.last().copied();
                    uv.push(parameters(r, on.f, on.surface, &ql, prev)?);
                }
            }
            singular.push(on_axis(on.surface, &ql));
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
    Ok((uv, from_pcurves))
}

/// Whether a point (local frame) is at a singular point of the surface's parameters: a pole of
/// a sphere, the apex of a cone, where a surface of revolution meets its axis.
fn on_axis(s: &AnySurface, q: &Vector3<f64>) -> bool {
    let rho = q.xy().norm();
    match s {
        AnySurface::Sphere(sp) => rho <= 1e-9 * sp.radius(),
        AnySurface::Cone(_) => q.norm() <= 1e-9 * (1.0 + q.norm()) || rho <= 1e-12,
        AnySurface::Revolution(rev) => rho <= 1e-9 * (1.0 + rev.size()),
        _ => false,
    }
}

/// The signed area of the surface inside a closed (u, v) polygon, positive when the polygon
/// runs counterclockwise: ∬ g(v) du dv = −∮ G(v) du (Green's theorem) with g = ‖ψ_u × ψ_v‖ (1
/// for a plane, R for a cylinder, v sin α for a cone, R² cos v for a sphere, r (R + r cos v) for
/// a torus) and G' = g; the trapezoidal rule on each polygon side.
fn signed_green(s: &AnySurface, uv: &[[f64; 2]]) -> f64 {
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
        // g = ‖c'(u)‖ depends on u: ∬ g du dv = −∮ v g(u) du (u unwrapped round a closed
        // curve: evaluated in its domain).
        let d = e.curve().domain();
        let h = |u: f64, v: f64| v * e.curve().eval(wrap(u, d)).d1.norm();
        for i in 0..n {
            let [ua, va] = uv[i];
            let [ub, vb] = uv[(i + 1) % n];
            sum += 0.5 * (h(ua, va) + h(ub, vb)) * (ub - ua);
        }
        return -sum;
    }
    if let AnySurface::Nurbs(n) = s {
        // g = ‖ψ_u × ψ_v‖ depends on both: ∬ g du dv = ∮ M(u, v) dv with
        // M(u, v) = ∫ g(s, v) ds from the box's u_min to u (Gauss–Legendre on the knot spans).
        let m: Vec<f64> = uv.iter().map(|&[u, v]| nurbs_strip(n, u, v)).collect();
        let k = uv.len();
        for i in 0..k {
            let j = (i + 1) % k;
            sum += 0.5 * (m[i] + m[j]) * (uv[j][1] - uv[i][1]);
        }
        return sum;
    }
    if let AnySurface::Revolution(rev) = s {
        // g = x(v) ‖c'(v)‖ depends on v: ∬ g du dv = ∮ u g(v) dv.
        let d = rev.profile().domain();
        let h = |u: f64, v: f64| {
            let c = rev.profile().eval(wrap(v, d));
            u * c.point.x * c.d1.norm()
        };
        for i in 0..n {
            let [ua, va] = uv[i];
            let [ub, vb] = uv[(i + 1) % n];
            sum += 0.5 * (h(ua, va) + h(ub, vb)) * (vb - va);
        }
        return sum;
    }
    for i in 0..n {
        let [ua, va] = uv[i];
        let [ub, vb] = uv[(i + 1) % n];
        sum += 0.5 * (big_g(va) + big_g(vb)) * (ub - ua);
    }
    -sum
}

/// A parameter unwrapped round a closed curve, brought back into the curve's domain `d`.
fn wrap(t: f64, d: crate::Interval) -> f64 {
    if d.contains(t, 0.0) || !(d.length() > 0.0) {
        t
    } else {
        d.min + (t - d.min).rem_euclid(d.length())
    }
}

/// ∫ ‖ψ_u × ψ_v‖(s, v) ds from the domain's u_min to u: 4-point Gauss–Legendre on each knot
/// span, each span split in 2.
fn nurbs_strip(n: &NurbsSurface, u: f64, v: f64) -> f64 {
    let d = n.domain();
    let u = d.u.clamp(u);
    let mut cuts: Vec<f64> = n
        .knots_u()
        .iter()
        .copied()
        .filter(|k| *k > d.u.min && *k < u)
        .collect();
    cuts.dedup();
    cuts.insert(0, d.u.min);
    cuts.push(u);
    let mut total = 0.0;
    for w in cuts.windows(2) {
        for k in 0..2 {
            let (a, b) = (
                w[0] + (w[1] - w[0]) * k as f64 / 2.0,
                w[0] + (w[1] - w[0]) * (k + 1) as f64 / 2.0,
            );
            for (x, wt) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
                let der = n.derivatives(s, v);
                total += wt * 0.5 * (b - a) * der.du.cross(&der.dv).norm();
            }
        }
    }
    total
}

/// The 4-point Gauss–Legendre nodes on [-1, 1] and their weights.
const GAUSS4: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GAUSS4_WEIGHTS: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

/// The area of a whole B-spline patch: Gauss–Legendre, 4 × 4 points in each of 64 × 64 cells.
fn nurbs_area(n: &NurbsSurface) -> f64 {
    let d = n.domain();
    let k = 64;
    let (hu, hv) = (d.u.length() / k as f64, d.v.length() / k as f64);
    let mut a = 0.0;
    for i in 0..k {
        for j in 0..k {
            for (xa, wa) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
                for (xb, wb) in GAUSS4.iter().zip(&GAUSS4_WEIGHTS) {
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

/// The basis of a TRIMMED_CURVE (nested ones too) and `forward` flipped when its sense does
/// not agree with the basis; any other curve as it is.
pub(super) fn trimmed_basis(r: &Reader<'_>, mut curve: u64, mut forward: bool) -> R<(u64, bool)> {
    for _ in 0..8 {
        let Ok((_, t)) = r.params(curve, &["TRIMMED_CURVE"]) else {
            return Ok((curve, forward));
        };
        if !r.boolean(curve, t, 4)? {
            forward = !forward;
        }
        curve = r.reference(curve, t, 1)?;
    }
    Err(r.err(Some(curve), "trimmed curves nested more than 8 deep"))
}

/// An ORIENTED_EDGE as the curve traversed from its start to its end.
fn oriented_edge(r: &Reader<'_>, oe: u64, surface: u64) -> R<(EdgeCurve, EdgeUse)> {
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
    let mut forward = same_sense == orientation;
    // SURFACE_CURVE / SEAM_CURVE: the 3-D curve; a TRIMMED_CURVE: its basis curve (the
    // vertices bound the edge), run the other way when its sense does not agree.
    let mut pcurves = Vec::new();
    let mut trimmed = false;
    for _ in 0..2 {
        if let Ok((_, sc)) = r.params(curve, &["SURFACE_CURVE", "SEAM_CURVE"]) {
            if let Some(Value::List(g)) = sc.get(2) {
                pcurves.extend(g.iter().filter_map(Value::as_ref_id));
            }
            curve = r.reference(curve, sc, 1)?;
        }
        let basis = trimmed_basis(r, curve, forward)?;
        trimmed |= basis.0 != curve;
        (curve, forward) = basis;
    }
    // (A trimmed curve's pcurves are not read: their parameters need not be the basis's.)
    if trimmed {
        pcurves.clear();
    }
    let edge = edge_curve(r, curve, start, end, forward)?;
    let file = file_parameters(r, curve, &edge);
    let pcurves = pcurves
        .into_iter()
        .filter_map(|pc| pcurve::on_surface(r, pc, surface))
        .collect();
    Ok((edge, EdgeUse { pcurves, file }))
}

/// How a loop uses an edge besides its 3-D curve: the edge's pcurves on the face's surface,
/// and the file's parameters of its curve at the edge's start and end (as the loop runs it).
struct EdgeUse {
    pcurves: Vec<pcurve::Curve2>,
    file: Option<(f64, f64)>,
}

/// The file's parameters of the curve `curve` at the start and the end of `edge` (read from it):
/// a LINE's t of p + t v, a circle's or an ellipse's angle in the file's unit, a B-spline's
/// knot value.
fn file_parameters(r: &Reader<'_>, curve: u64, edge: &EdgeCurve) -> Option<(f64, f64)> {
    match edge {
        EdgeCurve::Segment(a, b) => {
            let (_, l) = r.params(curve, &["LINE"]).ok()?;
            let p = r.point(r.reference(curve, l, 1).ok()?).ok()?;
            let v = r.reference(curve, l, 2).ok()?;
            let (_, vp) = r.params(v, &["VECTOR"]).ok()?;
            let d = r.direction(r.reference(v, vp, 1).ok()?).ok()?;
            let m = r.length(v, vp, 2).ok()?;
            let t = |q: &Vector3<f64>| (q - p).dot(&d) / m;
            (m.is_finite() && m != 0.0).then(|| (t(a), t(b)))
        }
        EdgeCurve::Arc { t0, t1, .. } | EdgeCurve::Ellipse { t0, t1, .. } => {
            Some((t0 / r.angle, t1 / r.angle))
        }
        EdgeCurve::Nurbs { t0, t1, .. } => Some((*t0, *t1)),
    }
}

/// The edge from `start` to `end` on the 3-D curve `curve`, along it when `forward`.
fn edge_curve(
    r: &Reader<'_>,
    curve: u64,
    start: Vector3<f64>,
    end: Vector3<f64>,
    forward: bool,
) -> R<EdgeCurve> {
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
        // The vertices' parameters: the nearest sample, refined by Newton's method.
        let param_of = |q: &Vector3<f64>| invert_curve(&c, *q, None);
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
