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

use super::error::ImportError;
use super::part21::{Exchange, Value};
use super::reader::{Reader, R};
use super::topology::face::face;
use super::units::units;
use crate::face::Model;
use std::collections::HashMap;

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
