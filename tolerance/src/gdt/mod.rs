//! Datum reference frames and GD&T evaluation (ASME Y14.5, ISO 5459, ISO 1101).
//!
//! A [`Spec`] names datums (A primary, B secondary, C tertiary, by the order a control lists
//! them) and controls; [`evaluate`] builds each control's datum reference frame from the
//! measured points of the datum features and evaluates the control in it.
//!
//! **Datum stages and symmetry.** A datum feature's simulator is invariant under the symmetry
//! subgroup G0 of its nominal surface (thesis Fig. 4.1): a plane under the translations along
//! it and the rotation about its normal, a cylinder under the translation along and rotation
//! about its axis, a sphere under the rotations about its centre. Datum k is fitted over the
//! motions the datums 1…k−1 left free, and removes from them exactly those not in its G0: with
//! F₀ = se(3) and F_k = F_{k−1} ∩ g0_k, datum k fixes F_{k−1} ⊖ F_k. A primary plane fixes 3
//! motions (its normal translation and the two rotations about in-plane axes), a perpendicular
//! secondary plane 2 (the rotation about the primary's normal and its own normal translation),
//! a tertiary plane perpendicular to both the last translation; a hole perpendicular to a primary
//! plane fixes the 2 translations across its axis, and then a second hole (or a plane) the
//! rotation about the axis. [`GdtResult::datums`] lists the twists each fixed and
//! [`GdtResult::free`] what is left; a control that needs a motion fixed that is still free is
//! refused with that motion named.
//!
//! **Methods** ([`DatumMethod`]): `ls`, the constrained least-squares simulator (a plane's
//! offset the mean, a hole's axis the least-squares circle's); `minmax`, constrained Chebyshev
//! on the material side (a plane tangent to the material minimizing the largest gap — it has
//! the direction of the minimum-zone plane — a hole's largest inscribed and a pin's smallest
//! circumscribed cylinder); `l1`, the least sum of absolute deviations (an LP; the offset a
//! median).
//!
//! **Characteristics** (each a measured value in model units, the tolerance with any bonus,
//! pass/fail and the worst point; see [`Characteristic`]):
//! - form, without datums: flatness (minimum-zone planes), straightness (the smallest cylinder
//!   about a line), circularity (minimum-zone circles per cross-section), cylindricity;
//! - orientation in the datum frame: a plane face between two planes of its nominal normal
//!   (value max nᵀq − min nᵀq), an axis in a cylinder of its nominal direction (the derived
//!   axis's ends across it);
//! - position: the derived axis (the unrelated mating envelope's axis, between the points'
//!   extreme stations) in a cylinder about the true position, value 2·max distance of its ends,
//!   with MMC/LMC bonus |size − MMC| from the mating size;
//! - profile of a surface: signed distances d to the nominal face in the datum frame (or after
//!   a best fit without datums), value 2·max |d| (equal-bilateral) or the scaled disposed zone;
//! - circular and total runout about the primary datum axis (radial for cylinders, axial for
//!   faces across the axis).
//!
//! **Datum shift** (datum features of size at MMB): the frame may move within the simulator;
//! position is evaluated at the most favourable admissible shift, reported, and never added to
//! the tolerance (`shift`).
//!
//! ## Example: flatness
//! ```
//! use localize::Measurement;
//! use tolerance::gdt::{evaluate, Characteristic, ControlSpec, Spec};
//! let model = surfaces::Model::catalog("bracket")?;
//! // 16 points on the base, exact but one 3 µm proud: its minimum zone is 0.003 wide.
//! let face = model.face("base-bottom")?;
//! let d = face.domain();
//! let m: Vec<Measurement> = (0..16)
//!     .map(|k| {
//!         let u = d.u.min + d.u.length() * (0.1 + 0.8 * (k % 4) as f64 / 3.0);
//!         let v = d.v.min + d.v.length() * (0.1 + 0.8 * (k / 4) as f64 / 3.0);
//!         let bump = if k == 5 { 0.003 } else { 0.0 };
//!         Measurement::new(face.point(u, v) + face.outward_normal(u, v).unwrap() * bump, "base-bottom")
//!     })
//!     .collect();
//! let spec = Spec::new(
//!     Default::default(),
//!     vec![ControlSpec::new("flat-1", Characteristic::Flatness, &["base-bottom"], 0.01)],
//! );
//! let r = evaluate(&model, &m, &spec)?;
//! assert!((r.controls[0].value - 0.003).abs() < 1e-9 && r.controls[0].pass);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Worked example: one plate, every kind of control
//!
//! A plate 100 × 60 × 10 (A its bottom, B and C two sides, a hole H of ⌀8 at (30, 20)), its
//! datum faces measured on nominal, the top z = 10 + 0.004·x/100 (rising 0.004), H probed on a
//! cylinder of ⌀8.06 whose axis is 0.03, −0.04 off and tilted 10⁻⁴ rad in x, the
//! side B leaning 0.002 over its height. Each value below is the construction's closed form:
//! - flatness of the top: 0 (a plane, however tilted: form needs no datum);
//! - parallelism of the top to A: 0.004·0.9 over the probed x ∈ [5, 95] (two planes whose
//!   orientation A fixes);
//! - perpendicularity of B to A: 0.002·6/10 over the probed heights z ∈ [2, 8];
//! - perpendicularity of H's axis to A: the tilt across the probed heights, 0.0001·6 (⌀);
//! - position of H to A|B|C: twice the largest distance of its axis ends from the true axis,
//!   measured from B's simulator, the material-side plane through B's outermost point
//!   (x = 0.0004 at z = 2); with MMC its bonus is 8.06 − 8.0 = 0.06;
//! - profile of the top to A|B|C: 2·max |d| = 2·0.004·0.95;
//! - cylindricity of H: 0 (a true cylinder, however placed); total runout of the top about
//!   H's own axis D (a datum axis as the primary reference): the spread of the axial
//!   coordinate, which the axis's tilt adds to the top's rise, (0.004/100 + 10⁻⁴)·90.
//!
//! The hole's sections are horizontal circles, so across its tilted axis they are ellipses
//! R(1 − θ²/2) by R: the values that involve H hold to the 10⁻⁸ of that second-order term
//! (the tests use untilted holes and hold every value to 10⁻⁹).
//! ```
//! use localize::Measurement;
//! use nalgebra::Vector3;
//! use std::f64::consts::TAU;
//! use tolerance::gdt::*;
//! let plane = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| {
//!     format!(r#"{{"id": "{id}", "surface": {{"type": "plane", "origin": {o:?}, "normal": {n:?}, "x_axis": {x:?}}}, "trim": {{"u": {u:?}, "v": {v:?}}}}}"#)
//! };
//! let model = surfaces::Model::from_json_str(&format!(
//!     r#"{{"name": "plate", "units": "mm", "faces": [{}, {}, {}, {},
//!        {{"id": "H", "reversed": true, "surface": {{"type": "cylinder", "origin": [30.0, 20.0, 0.0],
//!          "axis": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0], "radius": 4.0}},
//!          "trim": {{"u": [0.0, 6.283185307179586], "v": [0.0, 10.0]}}}}]}}"#,
//!     plane("A", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-60.0, 0.0]),
//!     plane("B", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 60.0], [-10.0, 0.0]),
//!     plane("C", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 10.0]),
//!     plane("top", [0.0, 0.0, 10.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 60.0]),
//! ))?;
//! let p = |x: f64, y: f64, z: f64, f: &str| Measurement::new(Vector3::new(x, y, z), f);
//! let mut m = Vec::new();
//! for i in 0..6 {
//!     for j in 0..4 {
//!         let (x, y) = (5.0 + 18.0 * i as f64, 5.0 + 16.0 * j as f64);
//!         m.push(p(x, y, 0.0, "A"));
//!         m.push(p(x, y, 10.0 + 0.004 * x / 100.0, "top"));
//!     }
//! }
//! for i in 0..4 {
//!     for z in [2.0, 5.0, 8.0] {
//!         m.push(p(0.002 * z / 10.0, 5.0 + 16.0 * i as f64, z, "B"));
//!         m.push(p(5.0 + 30.0 * i as f64, 0.0, z, "C"));
//!     }
//! }
//! for z in [2.0, 5.0, 8.0] {
//!     for k in 0..12 {
//!         let t = TAU * k as f64 / 12.0;
//!         m.push(p(30.03 + 0.0001 * z + 4.03 * t.cos(), 19.96 + 4.03 * t.sin(), z, "H"));
//!     }
//! }
//! let size = Size::new(8.0, 0.1, 0.0);
//! let mut datums = std::collections::BTreeMap::new();
//! for l in ["A", "B", "C"] {
//!     datums.insert(l.to_string(), DatumSpec::new(&[l], DatumMethod::Minmax));
//! }
//! datums.insert("D".to_string(), DatumSpec::new(&["H"], DatumMethod::Ls));
//! let abc = ["A", "B", "C"];
//! let spec = Spec::new(
//!     datums,
//!     vec![
//!         ControlSpec::new("flat", Characteristic::Flatness, &["top"], 0.01),
//!         ControlSpec::new("par", Characteristic::Parallelism, &["top"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("perp-B", Characteristic::Perpendicularity, &["B"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("perp-H", Characteristic::Perpendicularity, &["H"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("pos", Characteristic::Position, &["H"], 0.1).with_datums(&abc).with_modifier(Modifier::Mmc, size),
//!         ControlSpec::new("prof", Characteristic::Profile, &["top"], 0.01).with_datums(&abc),
//!         ControlSpec::new("cyl", Characteristic::Cylindricity, &["H"], 0.01),
//!         ControlSpec::new("run", Characteristic::TotalRunout, &["top"], 0.01).with_datums(&["D"]),
//!     ],
//! );
//! let r = evaluate(&model, &m, &spec)?;
//! let v: Vec<f64> = r.controls.iter().map(|c| c.value).collect();
//! let end = |z: f64| ((0.03 - 0.0004 + 0.0001 * z).powi(2) + 0.04f64.powi(2)).sqrt();
//! let want = [0.0, 0.004 * 0.9, 0.002 * 0.6, 0.0006, 2.0 * end(8.0), 2.0 * 0.004 * 0.95, 0.0, (0.004 / 100.0 + 1e-4) * 90.0];
//! for (c, (got, want)) in r.controls.iter().zip(v.iter().zip(want)) {
//!     let tol = if ["perp-H", "pos", "cyl", "run"].contains(&c.id.as_str()) { 1e-7 } else { 1e-9 };
//!     assert!((got - want).abs() < tol, "{}: {got} vs {want}", c.id);
//! }
//! assert!((r.controls[4].bonus - 0.06).abs() < 1e-7 && r.controls[4].pass);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod control;
mod datum;
mod nominal;
mod shift;
mod spec;

pub use control::Worst;
pub use nominal::Nominal;
pub use spec::{
    Boundary, Characteristic, ControlSpec, DatumMethod, DatumRef, DatumSpec, Modifier, Size, Spec,
    Zone,
};

use crate::error::{Error, Result};
use datum::{Frame, Simulated};
use lie::{Twist, SE3};
use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use surfaces::Model;

impl ControlSpec {
    /// A control of `characteristic` on `faces` with `tolerance`, without datums or modifiers.
    pub fn new(id: &str, characteristic: Characteristic, faces: &[&str], tolerance: f64) -> Self {
        Self {
            id: id.into(),
            characteristic,
            faces: faces.iter().map(|f| f.to_string()).collect(),
            tolerance,
            modifier: None,
            datums: Vec::new(),
            size: None,
            zone: None,
        }
    }

    /// With these datum references (`"A"`, `"B|mmb"`).
    pub fn with_datums(mut self, datums: &[&str]) -> Self {
        self.datums = datums.iter().map(|d| d.to_string()).collect();
        self
    }

    /// With a material condition modifier and the feature's size limits.
    pub fn with_modifier(mut self, modifier: Modifier, size: Size) -> Self {
        self.modifier = Some(modifier);
        self.size = Some(size);
        self
    }

    /// With a disposed profile zone.
    pub fn with_zone(mut self, zone: Zone) -> Self {
        self.zone = Some(zone);
        self
    }
}

impl DatumSpec {
    /// A datum on `faces` by `method`.
    pub fn new(faces: &[&str], method: DatumMethod) -> Self {
        Self {
            faces: faces.iter().map(|f| f.to_string()).collect(),
            method,
            size: None,
        }
    }

    /// With the size limits of a datum feature of size (for MMB/LMB).
    pub fn with_size(mut self, size: Size) -> Self {
        self.size = Some(size);
        self
    }
}

/// A datum of the frame and the motions it fixed.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct DatumResult {
    /// Its label.
    pub label: String,
    /// Its method.
    pub method: &'static str,
    /// The twists it fixed (model frame, (v, ω)).
    pub fixed: Vec<Twist<f64>>,
}

/// The result of one control.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct ControlResult {
    /// The control's id.
    pub id: String,
    /// Its characteristic.
    pub characteristic: &'static str,
    /// The measured value (model units; the zone's diameter for position).
    pub value: f64,
    /// The stated tolerance.
    pub tolerance: f64,
    /// The bonus tolerance from the feature's size (MMC/LMC), else 0.
    pub bonus: f64,
    /// value ≤ tolerance + bonus (and the size within its limits where a modifier applies).
    pub pass: bool,
    /// The worst point.
    pub worst: Worst,
    /// The feature's measured mating size (diameter), for features of size.
    pub size: Option<f64>,
    /// The datum shift used (model frame), when a datum is referenced at MMB.
    pub shift: Option<Vector3<f64>>,
    /// The value without the shift, when a shift was used.
    pub unshifted_value: Option<f64>,
    /// Why it failed beyond the value (a size out of its limits), if so.
    pub note: Option<String>,
}

/// The result of a specification.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GdtResult {
    /// The datum reference frame of the controls with the most datums: model → machine.
    pub transform: SE3<f64>,
    /// Its datums in order of precedence.
    pub datums: Vec<DatumResult>,
    /// The motions that frame leaves free (model frame).
    pub free: Vec<Twist<f64>>,
    /// Every control, in the specification's order.
    pub controls: Vec<ControlResult>,
}

/// The indices of the measurements on `faces`.
fn indices(measurements: &[Measurement], faces: &[String]) -> Vec<usize> {
    measurements
        .iter()
        .enumerate()
        .filter(|(_, m)| faces.contains(&m.face))
        .map(|(i, _)| i)
        .collect()
}

fn describe(x: &Twist<f64>) -> String {
    let f = |v: &Vector3<f64>| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    if x.omega.norm() < 1e-12 {
        format!("the translation along {}", f(&x.v.normalize()))
    } else {
        format!("the rotation about {}", f(&x.omega.normalize()))
    }
}

/// Whether the motion ξ moves the nominal feature (ξ is not in its symmetry subgroup).
fn moves(
    face: &surfaces::Face,
    xi: &Twist<f64>,
    scale: f64,
    orientation_only: bool,
    nominal: &Nominal,
) -> Result<bool> {
    if orientation_only {
        // Orientation: only rotations matter, and those about the feature's own direction do
        // not change it.
        let w = xi.omega;
        if w.norm() < 1e-12 {
            return Ok(false);
        }
        let dir = match nominal {
            Nominal::Plane { normal, .. } => *normal,
            Nominal::Axis { direction, .. } => *direction,
            _ => return Ok(true),
        };
        return Ok(w.normalize().cross(&dir).norm() > 1e-9);
    }
    Ok(!face.symmetry(scale)?.contains(xi))
}

struct Evaluated {
    frame: Frame,
    transform: SE3<f64>,
    simulated: Vec<(String, Nominal, Simulated)>,
}

/// Evaluates every control of `spec` on the measured points (machine frame, each labelled with
/// its face).
pub fn evaluate(model: &Model, measurements: &[Measurement], spec: &Spec) -> Result<GdtResult> {
    validate(model, measurements, spec)?;
    let scale = model.size();
    // The approximate pose: a least-squares localization of every point.
    let g0 = Problem::new(model.clone(), measurements)
        .ok()
        .and_then(|p| {
            localize(
                &p,
                &mut HongTan,
                &p.initial_pose(),
                &LocalizeOptions::default(),
                None,
            )
            .ok()
            .map(|r| r.pose)
        })
        .unwrap_or_else(SE3::identity);
    let approx: Vec<Vector3<f64>> = measurements
        .iter()
        .map(|m| g0.inverse_act_point(&m.point))
        .collect();
    let nominal_of = |faces: &[String], what: &str| -> Result<Nominal> {
        let fs: Vec<&surfaces::Face> = faces
            .iter()
            .map(|f| model.face(f))
            .collect::<std::result::Result<_, _>>()?;
        nominal::of_faces(&fs, what)
    };
    let mut frames: BTreeMap<Vec<String>, Evaluated> = BTreeMap::new();
    let mut build = |labels: &[String]| -> Result<()> {
        if frames.contains_key(labels) {
            return Ok(());
        }
        let mut done: Vec<(Nominal, Simulated)> = Vec::new();
        let mut sims = Vec::new();
        for l in labels {
            let d = &spec.datums[l];
            let n = nominal_of(&d.faces, &format!("datum {l}"))?;
            let pts: Vec<Vector3<f64>> = indices(measurements, &d.faces)
                .iter()
                .map(|&i| approx[i])
                .collect();
            let s = datum::simulate(l, &n, &pts, d.method, &done)?;
            done.push((n, s));
            sims.push((l.clone(), n, s));
        }
        let frame = datum::frame(&done, scale);
        let transform = g0 * frame.map;
        frames.insert(
            labels.to_vec(),
            Evaluated {
                frame,
                transform,
                simulated: sims,
            },
        );
        Ok(())
    };
    let mut refs_of: Vec<Vec<DatumRef>> = Vec::new();
    for c in &spec.controls {
        let refs: Vec<DatumRef> = c
            .datums
            .iter()
            .map(|d| DatumRef::parse(d).map_err(|m| Error::gdt(format!("control {}", c.id), m)))
            .collect::<Result<_>>()?;
        let labels: Vec<String> = refs.iter().map(|r| r.label.clone()).collect();
        build(&labels)?;
        refs_of.push(refs);
    }
    let mut controls = Vec::new();
    for (c, refs) in spec.controls.iter().zip(&refs_of) {
        let labels: Vec<String> = refs.iter().map(|r| r.label.clone()).collect();
        let ev = &frames[&labels];
        controls.push(control(model, measurements, spec, c, refs, ev, g0, scale)?);
    }
    // The reported frame: the controls' longest datum system.
    let (transform, datums, free) = match frames.iter().max_by_key(|(k, _)| k.len()) {
        Some((labels, ev)) if !labels.is_empty() => (
            ev.transform,
            labels
                .iter()
                .zip(&ev.frame.fixed)
                .map(|(l, f)| DatumResult {
                    label: l.clone(),
                    method: spec.datums[l].method.as_str(),
                    fixed: f.clone(),
                })
                .collect(),
            ev.frame.free.clone(),
        ),
        _ => (g0, Vec::new(), Vec::new()),
    };
    Ok(GdtResult {
        transform,
        datums,
        free,
        controls,
    })
}

fn validate(model: &Model, measurements: &[Measurement], spec: &Spec) -> Result<()> {
    let ids: Vec<&str> = model.faces().iter().map(|f| f.id()).collect();
    let check_faces = |faces: &[String], what: &str| -> Result<()> {
        if faces.is_empty() {
            return Err(Error::gdt(what, "no faces given (\"faces\": [\"…\"])"));
        }
        for f in faces {
            if !ids.contains(&f.as_str()) {
                return Err(Error::gdt(
                    what,
                    format!(
                        "face {f:?} is not in the model (its faces: {})",
                        ids.join(", ")
                    ),
                ));
            }
            if !measurements.iter().any(|m| &m.face == f) {
                return Err(Error::gdt(
                    what,
                    format!("no measured points on face {f:?}"),
                ));
            }
        }
        Ok(())
    };
    for (l, d) in &spec.datums {
        check_faces(&d.faces, &format!("datum {l}"))?;
    }
    for c in &spec.controls {
        let what = format!("control {} ({})", c.id, c.characteristic.as_str());
        check_faces(&c.faces, &what)?;
        if !(c.tolerance.is_finite() && c.tolerance >= 0.0) {
            return Err(Error::gdt(
                &what,
                format!("the tolerance {} must be a number ≥ 0", c.tolerance),
            ));
        }
        let face = model.face(&c.faces[0])?;
        let n = Nominal::of(face);
        if matches!(c.modifier, Some(Modifier::Mmc | Modifier::Lmc)) && !n.has_size() {
            return Err(Error::gdt(&what, format!("a material condition modifier applies to a feature of size (a hole, pin or sphere); face {:?} is a {}",
                c.faces[0],
                n.kind()
            )));
        }
        if let Some(z) = c.zone {
            if c.characteristic != Characteristic::Profile
                || !(z.outside >= 0.0 && z.outside <= c.tolerance)
            {
                return Err(Error::gdt(
                    &what,
                    "a zone disposition applies to profile, with 0 ≤ outside ≤ the tolerance",
                ));
            }
        }
        let form = matches!(
            c.characteristic,
            Characteristic::Flatness
                | Characteristic::Straightness
                | Characteristic::Circularity
                | Characteristic::Cylindricity
        );
        if form && !c.datums.is_empty() {
            return Err(Error::gdt(&what, "a form tolerance takes no datums"));
        }
        let needs = matches!(
            c.characteristic,
            Characteristic::Parallelism
                | Characteristic::Perpendicularity
                | Characteristic::Angularity
                | Characteristic::Position
                | Characteristic::CircularRunout
                | Characteristic::TotalRunout
        );
        if needs && c.datums.is_empty() {
            return Err(Error::gdt(&what, "needs datums (\"datums\": [\"A\", …])"));
        }
        let mut seen = Vec::new();
        for d in &c.datums {
            let r = DatumRef::parse(d).map_err(|e| Error::gdt(&what, e))?;
            let Some(ds) = spec.datums.get(&r.label) else {
                return Err(Error::gdt(
                    &what,
                    format!(
                        "datum {:?} is not defined in \"datums\" (defined: {})",
                        r.label,
                        spec.datums.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                ));
            };
            if seen.contains(&r.label) {
                return Err(Error::gdt(
                    &what,
                    format!("datum {:?} referenced twice", r.label),
                ));
            }
            seen.push(r.label.clone());
            if r.boundary.is_some() {
                let n = Nominal::of(model.face(&ds.faces[0])?);
                if !n.has_size() {
                    return Err(Error::gdt(&what, format!("{d:?}: a material boundary applies to a datum feature of size (a hole, pin or sphere); datum {} is a {}",
                        r.label,
                        n.kind()
                    )));
                }
                if ds.size.is_none() {
                    return Err(Error::gdt(&what, format!("{d:?} needs the size limits of datum {} (\"size\": {{\"nominal\": …, \"plus\": …, \"minus\": …}} in its definition)",
                        r.label
                    )));
                }
                if r.boundary == Some(Boundary::Lmb) {
                    return Err(Error::gdt(&what, format!("{d:?}: datum shift at LMB is not supported yet; use mmb or no modifier")));
                }
            }
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn control(
    model: &Model,
    measurements: &[Measurement],
    spec: &Spec,
    c: &ControlSpec,
    refs: &[DatumRef],
    ev: &Evaluated,
    g0: SE3<f64>,
    scale: f64,
) -> Result<ControlResult> {
    let what = format!("control {} ({})", c.id, c.characteristic.as_str());
    let face = model.face(&c.faces[0])?;
    let fs: Vec<&surfaces::Face> = c
        .faces
        .iter()
        .map(|f| model.face(f))
        .collect::<std::result::Result<_, _>>()?;
    let nominal = nominal::of_faces(&fs, &what)?;
    // The motions the control needs fixed.
    // An orientation zone may turn about one datum plane's normal when the datums leave that
    // rotation free (perpendicularity to A alone).
    let orientation = matches!(
        c.characteristic,
        Characteristic::Parallelism | Characteristic::Perpendicularity | Characteristic::Angularity
    );
    let mut free_rotation = None;
    // Runout is measured about the datum axis itself: the motions along and about it, which a
    // lone datum axis leaves free, do not change it.
    let runout = matches!(
        c.characteristic,
        Characteristic::CircularRunout | Characteristic::TotalRunout
    );
    if !refs.is_empty() && !runout {
        for xi in &ev.frame.free {
            if orientation
                && free_rotation.is_none()
                && xi.omega.norm() > 1e-12
                && moves(face, xi, scale, true, &nominal)?
            {
                free_rotation = Some(xi.omega.normalize());
                continue;
            }
            if moves(face, xi, scale, orientation, &nominal)? {
                return Err(Error::gdt(&what, format!("the datums [{}] leave free {}, which moves the controlled feature; add a datum that fixes it",
                    c.datums.join(", "),
                    describe(xi)
                )));
            }
        }
    }
    let idx = indices(measurements, &c.faces);
    let transform = if refs.is_empty() { g0 } else { ev.transform };
    let q: Vec<Vector3<f64>> = idx
        .iter()
        .map(|&i| transform.inverse_act_point(&measurements[i].point))
        .collect();
    let deviations = if c.characteristic == Characteristic::Profile {
        let ms: Vec<Measurement> = idx.iter().map(|&i| measurements[i].clone()).collect();
        let problem = Problem::new(model.clone(), &ms)?;
        let pose = if refs.is_empty() {
            // Without datums: the best fit of the controlled faces alone.
            localize(
                &problem,
                &mut HongTan,
                &g0,
                &LocalizeOptions::default(),
                None,
            )?
            .pose
        } else {
            transform
        };
        let (_, feet) = problem.feet_at(&pose)?;
        Some(feet.iter().map(|f| f.signed_distance).collect::<Vec<f64>>())
    } else {
        None
    };
    let datum_axis = ev.simulated.first().and_then(|(_, n, _)| match n {
        Nominal::Axis {
            point, direction, ..
        } => Some((*point, *direction)),
        _ => None,
    });
    let mut m = control::measure(
        c,
        &nominal,
        &q,
        &idx,
        datum_axis,
        deviations.as_deref(),
        free_rotation,
    )?;
    let internal = matches!(
        nominal,
        Nominal::Axis { internal: true, .. } | Nominal::Point { internal: true, .. }
    );
    let bonus = match m.size {
        Some(s) => control::bonus(c, s, internal)?,
        None => 0.0,
    };
    // Datum shift for position with a datum feature of size at MMB.
    let mut shift = None;
    let mut unshifted = None;
    if c.characteristic == Characteristic::Position {
        if let Some((r, (_, n, _))) = refs.iter().zip(&ev.simulated).find(|(r, (_, n, _))| {
            r.boundary == Some(Boundary::Mmb) && matches!(n, Nominal::Axis { .. })
        }) {
            let Nominal::Axis {
                point: dp,
                direction: da,
                internal: din,
                ..
            } = *n
            else {
                unreachable!()
            };
            let size = spec.datums[&r.label].size.expect("validated");
            let mmb = if din {
                size.nominal - size.minus
            } else {
                size.nominal + size.plus
            };
            let dpts: Vec<Vector3<f64>> = indices(measurements, &spec.datums[&r.label].faces)
                .iter()
                .map(|&i| transform.inverse_act_point(&measurements[i].point))
                .collect();
            let sim = shift::Simulator {
                point: dp,
                axis: da,
                points: &dpts,
                radius: 0.5 * mmb,
                internal: din,
            };
            let Nominal::Axis {
                point,
                direction,
                internal,
                ..
            } = nominal
            else {
                unreachable!()
            };
            let (e1, e2, _) = control::mating_axis(&q, internal, c)?;
            let (tau, v) = shift::best_shift(&sim, &[e1, e2], &point, &direction);
            if v.is_finite() {
                unshifted = Some(m.value);
                m.value = v;
                shift = Some(tau);
            } else {
                m.note_failure = Some(format!(
                    "datum {} does not admit its MMB simulator ({mmb}): the feature is smaller than its boundary",
                    r.label
                ));
            }
        }
    }
    let mut note = m.note_failure.take();
    let mut pass = match m.within {
        Some(w) => w,
        None => m.value <= c.tolerance + bonus + 1e-12 * scale,
    };
    if let (Some(s), Some(Modifier::Mmc | Modifier::Lmc)) = (c.size, c.modifier) {
        let size = m.size.unwrap_or(s.nominal);
        let (lo, hi) = (s.nominal - s.minus, s.nominal + s.plus);
        if size < lo - 1e-12 * scale || size > hi + 1e-12 * scale {
            pass = false;
            note = Some(format!(
                "the size {size:.6} is outside its limits [{lo}, {hi}]"
            ));
        }
    }
    if note.is_some()
        && shift.is_none()
        && unshifted.is_none()
        && m.within.is_none()
        && c.characteristic == Characteristic::Position
    {
        pass = false;
    }
    Ok(ControlResult {
        id: c.id.clone(),
        characteristic: c.characteristic.as_str(),
        value: m.value,
        tolerance: c.tolerance,
        bonus,
        pass,
        worst: m.worst,
        size: m.size,
        shift,
        unshifted_value: unshifted,
        note,
    })
}
