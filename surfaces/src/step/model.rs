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
//! face, or skipped and listed with `skip_unsupported`.
//!
//! Tolerant geometry: a loop closes where consecutive edges share their VERTEX_POINT and end
//! within the file's tolerance of each other (its UNCERTAINTY_MEASURE_WITH_UNIT, at least
//! 1e-3 mm and at most 0.1 mm), as real NX, SolidWorks and Creo files need; edges that share no
//! vertex must meet to 1e-6 of the part's size.
//!
//! Assemblies and placed items ([`super::assembly`]): components placed by
//! NEXT_ASSEMBLY_USAGE_OCCURRENCE with CONTEXT_DEPENDENT_SHAPE_REPRESENTATION and
//! REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION (ITEM_DEFINED_TRANSFORMATION), and
//! MAPPED_ITEMs (REPRESENTATION_MAP) inside a shape representation, are read at their
//! placement in the root frame, each in the length unit of its own representation context;
//! ORIENTED_CLOSED_SHELL, ORIENTED_OPEN_SHELL and ORIENTED_FACE reverse what they carry. A
//! face placed once keeps its pinned id; a face placed more than once (the same component in
//! two places) is named by its path in the product tree, `<occurrence>/…/<id>`.

use super::assembly::{all_shells, placed_shells, PlacedShell};
use super::error::ImportError;
use super::part21::{Exchange, Value};
use super::reader::Reader;
use super::topology::face::face;
use super::units::{tolerance, uncertainty, units};
use crate::face::Model;
use lie::SE3;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};

/// Options of [`import`].
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct ImportOptions {
    /// Skip faces of unsupported geometry (listed in [`Imported::skipped`]) instead of failing.
    pub skip_unsupported: bool,
    /// Read only the solids this selects (see [`ImportOptions::solid`]); all when `None`.
    pub solid: Option<String>,
}

impl ImportOptions {
    /// Skipping unsupported faces.
    pub fn skipping_unsupported(mut self) -> Self {
        self.skip_unsupported = true;
        self
    }

    /// Only the solids `selector` picks among the file's [`Imported::solids`]: its number in
    /// that list (from 1), or a path of placement names (`wheel-2`, `axle/wheel-2`: that
    /// component and everything placed in it), or the name of the solid's own item. The faces
    /// keep the ids they have when the whole file is read.
    pub fn solid(mut self, selector: impl Into<String>) -> Self {
        self.solid = Some(selector.into());
        self
    }
}

/// One solid of an imported file, placed ([`Imported::solids`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Solid {
    /// Its number in the file's list, from 1.
    pub index: usize,
    /// The names of the placements from the root to it, joined by `/` (empty at the root).
    pub path: String,
    /// The name of its item (MANIFOLD_SOLID_BREP, BREP_WITH_VOIDS, SHELL_BASED_SURFACE_MODEL).
    pub name: String,
    /// The item's instance number.
    pub instance: u64,
    /// Where it is placed: root frame ← its representation's frame (millimetres).
    pub placement: SE3<f64>,
    /// How many faces it has in the file.
    pub faces: usize,
    /// Whether it was read (the options' [`ImportOptions::solid`] selects it, or there is none).
    pub selected: bool,
}

/// The result of [`import`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Imported {
    /// The faces, in millimetres.
    pub model: Model,
    /// The STEP instance number of each face of the model, in order.
    pub instances: Vec<u64>,
    /// The name of each face's ADVANCED_FACE as the file writes it (empty when it has none), in
    /// order: the face's id when unique, and what other readings of the file (a QIF
    /// document's face labels) name the face by.
    pub names: Vec<String>,
    /// The STEP type of each face's surface, in order (PLANE, CYLINDRICAL_SURFACE, …).
    pub surface_types: Vec<String>,
    /// The area of each face (mm²), in order: Green's theorem over its loops in the parameter
    /// plane, on polygons of the edges 4 and 8 times finer than those of the point-in-face
    /// test, extrapolated to zero step (Richardson).
    pub areas: Vec<f64>,
    /// The faces skipped (with `skip_unsupported`) and why.
    pub skipped: Vec<String>,
    /// What was imported despite the file (a loop closed across a gap at a shared vertex
    /// beyond the file's tolerance), face by face.
    pub warnings: Vec<String>,
    /// The file's length unit and its size in millimetres.
    pub unit: (String, f64),
    /// How many of the faces' edge uses took their (u, v) polygon from a PCURVE on the face's
    /// surface (one that agrees with the 3-D edge within 1e-6 of the surface's size).
    pub edges_from_pcurves: usize,
    /// How many edge uses the faces' loops have (the others are the 3-D edges projected onto
    /// the surface).
    pub edge_uses: usize,
    /// The file's solids, each at its placement (a component placed twice is two solids), in
    /// the order of the product tree.
    pub solids: Vec<Solid>,
    /// The file's semantic PMI (AP242 datums, geometric tolerances, dimensions) on the
    /// imported faces ([`super::pmi::read`]); empty for a file without.
    pub pmi: super::pmi::Pmi,
}

/// Imports the faces of every solid and shell of `x` as a model named `name`: the solids of
/// every component of an assembly and every mapped item, each at its placement in the root
/// frame.
pub fn import(x: &Exchange, name: &str, options: &ImportOptions) -> Result<Imported, ImportError> {
    let probe = Reader {
        x,
        scale: 1.0,
        angle: 1.0,
        face: None,
        frame: SE3::identity(),
        flip: false,
        tolerance: tolerance(0.0, 1.0),
    };
    let placed = placed_shells(&probe)?;
    // The file's units: one for the whole file unless each solid's context says its own.
    let file_units = match placed.as_ref().and_then(|p| {
        p.iter()
            .map(|s| s.units.clone())
            .collect::<Option<Vec<_>>>()
    }) {
        Some(u) if !u.is_empty() => u[0].clone(),
        _ => units(x)?,
    };
    let placed: Vec<PlacedShell> = match placed {
        Some(p) => p,
        None => {
            let mut shells = all_shells(x);
            if shells.is_empty() {
                // Loose shells.
                for (n, i) in &x.instances {
                    if i.part("CLOSED_SHELL").is_some() || i.part("OPEN_SHELL").is_some() {
                        shells.push((*n, *n));
                    }
                }
            }
            shells
                .into_iter()
                .map(|(shell, solid)| PlacedShell {
                    shell,
                    solid,
                    frame: SE3::identity(),
                    path: Vec::new(),
                    units: None,
                })
                .collect()
        }
    };
    // Faces of the shells, in the order of the shells and their face lists, each with its
    // placement (a part used twice has its faces twice) and whether it is used reversed.
    struct Use {
        face: u64,
        flip: bool,
        shell: usize,
    }
    let mut uses: Vec<Use> = Vec::new();
    let mut seen: HashSet<(u64, usize)> = HashSet::new();
    for (k, s) in placed.iter().enumerate() {
        let (kind, p) = probe.params(
            s.shell,
            &[
                "CLOSED_SHELL",
                "OPEN_SHELL",
                "ORIENTED_CLOSED_SHELL",
                "ORIENTED_OPEN_SHELL",
            ],
        )?;
        let (shell, flip) = if kind.starts_with("ORIENTED_") {
            // (name, derived faces `*`, the shell, its orientation)
            let inner = probe.reference(s.shell, p, 2)?;
            let orientation = probe.boolean(s.shell, p, 3)?;
            (inner, !orientation)
        } else {
            (s.shell, false)
        };
        let (_, sp) = probe.params(shell, &["CLOSED_SHELL", "OPEN_SHELL"])?;
        for v in probe.list(shell, sp, 1)? {
            let f = v
                .as_ref_id()
                .ok_or_else(|| probe.err(Some(shell), "a shell's faces must be references"))?;
            let (f, face_flip) = match probe.params(f, &["ORIENTED_FACE"]) {
                Ok((_, op)) => (probe.reference(f, op, 2)?, !probe.boolean(f, op, 3)?),
                Err(_) => (f, false),
            };
            // A shell's face listed twice in one placement is one face.
            let placement = placed[..k]
                .iter()
                .position(|q| q.path == s.path && q.frame == s.frame)
                .unwrap_or(k);
            if seen.insert((f, placement)) {
                uses.push(Use {
                    face: f,
                    flip: flip != face_flip,
                    shell: k,
                });
            }
        }
    }
    let (mut solids, solid_of) = solids_of(&probe, &placed, uses.iter().map(|u| u.shell));
    select(&mut solids, options.solid.as_deref())?;
    if uses.is_empty() {
        return Err(ImportError {
            instance: None,
            face: None,
            message: "the file has no solid or shell with faces (MANIFOLD_SOLID_BREP, CLOSED_SHELL, SHELL_BASED_SURFACE_MODEL, …)".into(),
        });
    }
    // Ids: the face's name when non-empty and unique, else f<instance>; a face placed more
    // than once carries the names of its placements, `<path>/<id>`.
    let face_set: HashSet<u64> = uses.iter().map(|u| u.face).collect();
    let mut names: HashMap<String, usize> = HashMap::new();
    let mut placements_of: HashMap<u64, usize> = HashMap::new();
    for f in &face_set {
        if let Ok((_, p)) = probe.params(*f, &["ADVANCED_FACE", "FACE_SURFACE"]) {
            if let Some(s) = p.first().and_then(Value::as_str).filter(|s| !s.is_empty()) {
                *names.entry(s.to_string()).or_default() += 1;
            }
        }
    }
    for u in &uses {
        *placements_of.entry(u.face).or_default() += 1;
    }
    let mut out = Vec::new();
    let mut instances = Vec::new();
    let mut face_names = Vec::new();
    let mut types = Vec::new();
    let mut areas = Vec::new();
    let mut skipped = Vec::new();
    let mut warnings = Vec::new();
    let mut ids: HashSet<String> = HashSet::new();
    let (mut edges_from_pcurves, mut edge_uses) = (0, 0);
    let stated = uncertainty(x);
    let mut jobs = Vec::new();
    for u in &uses {
        if !solids[solid_of[u.shell]].selected {
            continue;
        }
        let f = u.face;
        let s = &placed[u.shell];
        let (length, angle) = s.units.clone().unwrap_or_else(|| file_units.clone());
        let r = Reader {
            x,
            scale: length.1,
            angle,
            face: Some(f),
            frame: s.frame,
            flip: u.flip,
            tolerance: tolerance(stated, length.1),
        };
        let (_, p) = r.params(f, &["ADVANCED_FACE", "FACE_SURFACE"])?;
        let name = p.first().and_then(Value::as_str).unwrap_or("");
        // A name that reads as another face's generated id would clash with it.
        let generated = name
            .strip_prefix('f')
            .and_then(|n| n.parse::<u64>().ok())
            .is_some_and(|n| face_set.contains(&n));
        let mut id = if !name.is_empty() && names.get(name) == Some(&1) && !generated {
            name.to_string()
        } else {
            format!("f{f}")
        };
        if placements_of.get(&f).copied().unwrap_or(0) > 1 {
            let path = if s.path.is_empty() {
                format!("#{}", u.shell)
            } else {
                s.path.join("/")
            };
            id = format!("{path}/{id}");
        }
        let mut unique = id.clone();
        let mut k = 2;
        while ids.contains(&unique) {
            unique = format!("{id}~{k}");
            k += 1;
        }
        ids.insert(unique.clone());
        jobs.push((r, f, p, unique));
    }
    // The faces are independent: read in parallel, taken in the file's order (the first
    // error in that order is the one returned, whatever the thread count).
    let read: Vec<_> = jobs
        .par_iter()
        .map(|(r, f, p, unique)| face(r, *f, p, unique))
        .collect();
    for ((_, f, p, _), res) in jobs.iter().zip(read) {
        match res {
            Ok(read) => {
                let id = read.face.id().to_string();
                warnings.extend(
                    read.warnings
                        .into_iter()
                        .map(|w| format!("face {id} (#{f}): {w}")),
                );
                edges_from_pcurves += read.edges.0;
                edge_uses += read.edges.1;
                out.push(read.face);
                instances.push(*f);
                face_names.push(p.first().and_then(Value::as_str).unwrap_or("").to_string());
                types.push(read.surface_type);
                areas.push(read.area);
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
    let pmi = super::pmi::read(x, &model, &instances);
    Ok(Imported {
        pmi,
        model,
        instances,
        names: face_names,
        surface_types: types,
        areas,
        skipped,
        warnings,
        unit: file_units.0,
        edges_from_pcurves,
        edge_uses,
        solids,
    })
}

/// The solids of the placed shells (a solid per item and placement, in order) with the face
/// count of each from the shells of the face uses `uses`, and the solid of each placed shell.
fn solids_of(
    r: &Reader<'_>,
    placed: &[PlacedShell],
    uses: impl Iterator<Item = usize>,
) -> (Vec<Solid>, Vec<usize>) {
    let mut solids: Vec<Solid> = Vec::new();
    let mut solid_of = Vec::with_capacity(placed.len());
    for s in placed {
        let path = s.path.join("/");
        let k = solids
            .iter()
            .position(|o| o.instance == s.solid && o.path == path && o.placement == s.frame)
            .unwrap_or_else(|| {
                let name = r
                    .get(s.solid)
                    .ok()
                    .and_then(|i| i.parts.first())
                    .and_then(|e| e.params.first())
                    .and_then(Value::as_str)
                    .unwrap_or("")
                    .to_string();
                solids.push(Solid {
                    index: solids.len() + 1,
                    path,
                    name,
                    instance: s.solid,
                    placement: s.frame,
                    faces: 0,
                    selected: true,
                });
                solids.len() - 1
            });
        solid_of.push(k);
    }
    for shell in uses {
        solids[solid_of[shell]].faces += 1;
    }
    (solids, solid_of)
}

/// Marks the solids `selector` picks ([`ImportOptions::solid`]); an error listing the solids
/// when it picks none.
fn select(solids: &mut [Solid], selector: Option<&str>) -> Result<(), ImportError> {
    let Some(sel) = selector else {
        return Ok(());
    };
    let sel = sel.trim().trim_matches('/');
    let by_index = sel.parse::<usize>().ok();
    for s in solids.iter_mut() {
        s.selected = by_index == Some(s.index)
            || (by_index.is_none()
                && !sel.is_empty()
                && (s.path == sel
                    || s.path.starts_with(&format!("{sel}/"))
                    || s.path.ends_with(&format!("/{sel}"))
                    || s.name == sel));
    }
    if solids.iter().any(|s| s.selected) {
        return Ok(());
    }
    let listed: Vec<String> = solids
        .iter()
        .take(20)
        .map(|s| {
            let mut t = format!("{}", s.index);
            if !s.path.is_empty() {
                t += &format!(" '{}'", s.path);
            }
            if !s.name.is_empty() {
                t += &format!(" ({})", s.name);
            }
            t
        })
        .collect();
    let more = if solids.len() > 20 {
        format!(", … ({} in all)", solids.len())
    } else {
        String::new()
    };
    Err(ImportError {
        instance: None,
        face: None,
        message: format!(
            "no solid matches --solid '{sel}': give a number from 1 to {}, a placement path or a solid's name; the file's solids: {}{more} (`cas model info FILE` lists them)",
            solids.len(),
            listed.join(", ")
        ),
    })
}
