//! A specification from the drawing's own GD&T: the semantic PMI of an AP242 file
//! ([`surfaces::step::Pmi`]) as a [`Spec`], and what of it cannot be evaluated here and why.
//!
//! Each datum becomes a datum on its features' faces, simulated on the material side
//! ([`DatumMethod::Minmax`]: ASME Y14.5's datum feature simulator, in contact with the
//! feature's high points), with the size limits of the size dimension on the same faces when
//! there is one (for MMB/LMB references). Each geometric tolerance becomes a control on its
//! faces with its value, material condition (and the size of its feature from the size
//! dimension on the same faces), datum references (`B(M)` as `B|mmb`) and, for an unequally
//! disposed profile, the zone outside the material. What this crate does not evaluate yet is
//! listed instead ([`NotEvaluated`]): line profile and symmetry, common datums
//! (`A-B`) and other datum modifiers, position in a zone other than a cylinder about an axis or a
//! sphere about a centre (a width's two planes), tolerances per
//! unit length or area, projected zones, the lower segments of composite frames, and controls
//! whose faces (or whose datums' faces) were not measured ([`Spec::restricted`]).

use super::evaluate::evaluate;
use super::nominal::{same_feature, Nominal};
use super::result::GdtResult;
use super::spec::{
    Characteristic, ControlSpec, DatumMethod, DatumRef, DatumSpec, Modifier, Size, SizeSpec, Spec,
    Zone,
};
use crate::error::{Error, Result};
use localize::Measurement;
use std::collections::{BTreeMap, BTreeSet};
use surfaces::step::pmi::{PmiDimension, PmiTolerance};
use surfaces::step::Pmi;
use surfaces::Model;

/// The faces of `faces` grouped into features (one plane, one axis, one sphere:
/// [`same_feature`] to 1e-6 of the model's size), in the order of their first faces; faces
/// not in the model each a group of their own.
fn features(model: &Model, faces: &[String]) -> Vec<Vec<String>> {
    let tol = 1e-6 * model.size();
    let mut groups: Vec<(Option<Nominal>, Vec<String>)> = Vec::new();
    for f in faces {
        let n = model.face(f).ok().map(Nominal::of);
        match groups.iter_mut().find(|(m, _)| match (m, &n) {
            (Some(m), Some(n)) => same_feature(m, n, tol),
            _ => false,
        }) {
            Some((_, g)) => g.push(f.clone()),
            None => groups.push((n, vec![f.clone()])),
        }
    }
    groups.into_iter().map(|(_, g)| g).collect()
}

/// A tolerance of the drawing that is not evaluated, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct NotEvaluated {
    /// The tolerance's id (its PMI id) or the datum (`datum A`).
    pub id: String,
    /// Why.
    pub reason: String,
}

impl NotEvaluated {
    /// The tolerance `id`, not evaluated because of `reason`.
    pub fn new(id: &str, reason: impl Into<String>) -> Self {
        Self {
            id: id.to_string(),
            reason: reason.into(),
        }
    }
}

/// The characteristic of the specification for a PMI characteristic, when it is evaluated.
fn characteristic(name: &str) -> Option<Characteristic> {
    Some(match name {
        "flatness" => Characteristic::Flatness,
        "straightness" => Characteristic::Straightness,
        "circularity" => Characteristic::Circularity,
        "cylindricity" => Characteristic::Cylindricity,
        "parallelism" => Characteristic::Parallelism,
        "perpendicularity" => Characteristic::Perpendicularity,
        "angularity" => Characteristic::Angularity,
        "position" => Characteristic::Position,
        "coaxiality" => Characteristic::Coaxiality,
        "profile" => Characteristic::Profile,
        "circular_runout" => Characteristic::CircularRunout,
        "total_runout" => Characteristic::TotalRunout,
        _ => return None,
    })
}

/// The size limits of the diameter (or radius, doubled) dimension on exactly `faces`.
fn size_of(dimensions: &[PmiDimension], faces: &[String]) -> Option<Size> {
    let want: BTreeSet<&String> = faces.iter().collect();
    dimensions.iter().find_map(|d| {
        let k = match d.kind.as_str() {
            "diameter" | "spherical_diameter" => 1.0,
            "radius" | "spherical_radius" => 2.0,
            _ => return None,
        };
        if d.faces.iter().collect::<BTreeSet<_>>() != want {
            return None;
        }
        let (n, p, m) = (d.nominal?, d.plus.unwrap_or(0.0), d.minus.unwrap_or(0.0));
        Some(Size::new(k * n, k * p, k * m))
    })
}

/// A datum reference as written (`B`, `B(M)`, `B(L)`) in the specification's form.
fn datum_ref(written: &str) -> Option<String> {
    let (label, rest) = match written.find('(') {
        Some(k) => written.split_at(k),
        None => (written, ""),
    };
    if label.is_empty() || label.contains('-') {
        return None;
    }
    match rest {
        "" => Some(label.to_string()),
        "(M)" => Some(format!("{label}|mmb")),
        "(L)" => Some(format!("{label}|lmb")),
        _ => None,
    }
}

/// One tolerance as a control, or why it is not evaluated.
fn control(
    t: &PmiTolerance,
    dimensions: &[PmiDimension],
) -> std::result::Result<ControlSpec, String> {
    if t.faces.is_empty() {
        return Err("it names no face of the model (see the PMI's unmapped)".into());
    }
    let c = characteristic(t.characteristic).ok_or_else(|| {
        format!(
            "{} is not evaluated yet (line profile and symmetry are read, not evaluated)",
            t.characteristic
        )
    })?;
    if let Some(up) = &t.composite_of {
        return Err(format!(
            "the lower segment of a composite frame under {up} (its feature-relating zone) is not evaluated yet; the upper segment is"
        ));
    }
    if !t.per_unit.is_empty() {
        return Err("a tolerance per unit length or area is not evaluated yet".into());
    }
    if let Some(m) = t.modifiers.iter().find(|m| {
        !matches!(
            m.as_str(),
            "mmc" | "lmc" | "all_around" | "unequally_disposed"
        )
    }) {
        return Err(format!("the modifier {m} is not evaluated yet"));
    }
    if c == Characteristic::Straightness {
        return Err("straightness of line elements is not evaluated from the PMI yet (each element needs points of its own; the face's points are not one line)".into());
    }
    if c == Characteristic::Coaxiality && t.zone != "diameter" {
        return Err(format!(
            "a coaxiality zone of form {} (only a cylindrical zone ⌀ is evaluated)",
            t.zone
        ));
    }
    if c == Characteristic::Position && t.zone != "diameter" && t.zone != "spherical_diameter" {
        return Err(format!(
            "a position zone of form {} (only a cylindrical zone ⌀ about an axis and a spherical zone S⌀ about a centre are evaluated yet)",
            t.zone
        ));
    }
    let mut datums = Vec::new();
    for d in &t.datums {
        datums.push(datum_ref(d).ok_or_else(|| {
            format!("the datum reference {d} (a common datum or a modifier other than (M), (L)) is not evaluated yet")
        })?);
    }
    let mut out = ControlSpec::new(&t.id, c, &[], t.value);
    out.faces = t.faces.clone();
    out.datums = datums;
    let modifier = if t.modifiers.iter().any(|m| m == "mmc") {
        Some(Modifier::Mmc)
    } else if t.modifiers.iter().any(|m| m == "lmc") {
        Some(Modifier::Lmc)
    } else {
        None
    };
    if let Some(m) = modifier {
        let size = size_of(dimensions, &t.faces).ok_or_else(|| {
            "its material condition needs the size of its feature, and no diameter dimension of the drawing is on the same faces".to_string()
        })?;
        out = out.with_modifier(m, size);
    }
    if let Some(d) = t.displacement {
        out = out.with_zone(Zone::new(d));
    }
    Ok(out)
}

/// Why a position zone's form does not fit its features (a ⌀ zone needs an axis, an S⌀ zone a
/// sphere's centre), if it does not.
fn zone_mismatch(
    t: &PmiTolerance,
    c: &ControlSpec,
    model: &Model,
    groups: &[Vec<String>],
) -> Option<String> {
    if !matches!(
        c.characteristic,
        Characteristic::Position | Characteristic::Coaxiality
    ) {
        return None;
    }
    let kind = |g: &Vec<String>| model.face(g.first()?).ok().map(Nominal::of);
    let fits = |n: &Nominal| match t.zone.as_str() {
        "spherical_diameter" => matches!(n, Nominal::Point { .. }),
        _ => matches!(n, Nominal::Axis { .. }),
    };
    groups.iter().find_map(|g| match kind(g) {
        Some(n) if fits(&n) => None,
        Some(n) => Some(format!(
            "a position zone of form {} on a {} ({}): {}",
            t.zone,
            n.kind(),
            g.join(", "),
            if t.zone == "spherical_diameter" {
                "a spherical zone is about a sphere's centre"
            } else {
                "a cylindrical zone is about a hole's or pin's axis"
            }
        )),
        None => None,
    })
}

/// The size checks of the drawing's diameter and radius dimensions with limits, one per
/// feature (`dID/1`, … for a dimension on several); the other toleranced dimensions listed.
fn sizes(pmi: &Pmi, model: &Model, skipped: &mut Vec<NotEvaluated>) -> Vec<SizeSpec> {
    let mut out = Vec::new();
    for d in &pmi.dimensions {
        let toleranced = d.nominal.is_some() && (d.plus.is_some() || d.fit.is_some());
        if !toleranced || d.faces.is_empty() {
            // A basic or reference dimension (no limits), or one on no face: not a check.
            continue;
        }
        let k = match d.kind.as_str() {
            "diameter" | "spherical_diameter" => 1.0,
            "radius" | "spherical_radius" => 2.0,
            other => {
                skipped.push(NotEvaluated::new(
                    &d.id,
                    format!("a {other} dimension is not checked yet (only diameters and radii of holes, pins and spheres are)"),
                ));
                continue;
            }
        };
        let (Some(n), Some(p), Some(m)) = (d.nominal, d.plus, d.minus) else {
            skipped.push(NotEvaluated::new(
                &d.id,
                "limits given as a fit designation are not checked yet",
            ));
            continue;
        };
        let size = Size::new(k * n, k * p, k * m);
        let groups = features(model, &d.faces);
        let many = groups.len() > 1;
        for (j, g) in groups.into_iter().enumerate() {
            let id = if many {
                format!("{}/{}", d.id, j + 1)
            } else {
                d.id.clone()
            };
            let mut z = SizeSpec::new(&id, &[], size);
            z.faces = g;
            out.push(z);
        }
    }
    out
}

impl Spec {
    /// The specification of a drawing's PMI on `model` (the faces it was read with): its
    /// datums and the controls this crate evaluates, with the tolerances it does not (and
    /// why). A tolerance on several features (a pattern of holes, 2X faces) becomes a control
    /// per feature, `ID/1`, `ID/2`, … (a profile stays one: its zone spans the faces).
    pub fn from_pmi(pmi: &Pmi, model: &Model) -> (Self, Vec<NotEvaluated>) {
        let mut skipped = Vec::new();
        let mut controls = Vec::new();
        for t in &pmi.tolerances {
            match control(t, &pmi.dimensions) {
                Ok(c) => {
                    let groups = features(model, &c.faces);
                    if let Some(why) = zone_mismatch(t, &c, model, &groups) {
                        skipped.push(NotEvaluated::new(&t.id, why));
                        continue;
                    }
                    if c.characteristic == Characteristic::Profile || groups.len() == 1 {
                        controls.push(c);
                        continue;
                    }
                    for (k, g) in groups.into_iter().enumerate() {
                        let mut one = c.clone();
                        one.id = format!("{}/{}", c.id, k + 1);
                        if let Some(m) = c.modifier {
                            match size_of(&pmi.dimensions, &g).or(c.size) {
                                Some(size) => one = one.with_modifier(m, size),
                                None => one.size = None,
                            }
                        }
                        one.faces = g;
                        controls.push(one);
                    }
                }
                Err(reason) => skipped.push(NotEvaluated::new(&t.id, reason)),
            }
        }
        let mut datums = BTreeMap::new();
        let mut unavailable = BTreeMap::new();
        for d in &pmi.datums {
            if d.faces.is_empty() {
                unavailable.insert(d.label.clone(), "it names no face".to_string());
                continue;
            }
            let groups = features(model, &d.faces);
            if groups.len() > 1 {
                unavailable.insert(
                    d.label.clone(),
                    format!(
                        "its faces are {} features (a pattern, or the two sides of a width or slot), and a datum from several features is not evaluated yet",
                        groups.len()
                    ),
                );
                continue;
            }
            let mut spec = DatumSpec::new(&[], DatumMethod::Minmax);
            spec.faces = d.faces.clone();
            spec.size = size_of(&pmi.dimensions, &d.faces);
            datums.insert(d.label.clone(), spec);
        }
        let mut spec = Self::new(datums, controls).with_sizes(sizes(pmi, model, &mut skipped));
        spec.drop_undefined(&unavailable, &mut skipped);
        (spec, skipped)
    }

    /// This specification restricted to what `measured` (face ids with points) allows: the
    /// datums whose faces are all measured, the controls whose faces are all measured and
    /// whose datums remain; the others listed.
    pub fn restricted(&self, measured: &BTreeSet<&str>) -> (Self, Vec<NotEvaluated>) {
        let mut skipped = Vec::new();
        let unmeasured = |faces: &[String]| -> Vec<String> {
            faces
                .iter()
                .filter(|f| !measured.contains(f.as_str()))
                .cloned()
                .collect()
        };
        let mut out = Self::default();
        for (l, d) in &self.datums {
            if unmeasured(&d.faces).is_empty() {
                out.datums.insert(l.clone(), d.clone());
            }
        }
        // A check (id, faces) is kept when its faces are all measured, else listed.
        let mut keep = |id: &str, faces: &[String]| {
            let missing = unmeasured(faces);
            if !missing.is_empty() {
                skipped.push(NotEvaluated::new(
                    id,
                    format!("no points on face {}", missing.join(", ")),
                ));
            }
            missing.is_empty()
        };
        out.sizes = self
            .sizes
            .iter()
            .filter(|z| keep(&z.id, &z.faces))
            .cloned()
            .collect();
        out.controls = self
            .controls
            .iter()
            .filter(|c| keep(&c.id, &c.faces))
            .cloned()
            .collect();
        let unmeasured_datums = self
            .datums
            .keys()
            .filter(|l| !out.datums.contains_key(*l))
            .map(|l| (l.clone(), "its faces were not all measured".to_string()))
            .collect();
        out.drop_undefined(&unmeasured_datums, &mut skipped);
        (out, skipped)
    }

    /// Without the controls and size checks `ids`: each listed with `reason`, and the datums
    /// no control uses any more.
    pub fn without(&self, ids: &[&str], reason: &str) -> (Self, Vec<NotEvaluated>) {
        let mut out = self.clone();
        let mut skipped = Vec::new();
        out.sizes.retain(|z| {
            let keep = !ids.contains(&z.id.as_str());
            if !keep {
                skipped.push(NotEvaluated::new(&z.id, reason));
            }
            keep
        });
        out.controls.retain(|c| {
            let keep = !ids.contains(&c.id.as_str());
            if !keep {
                skipped.push(NotEvaluated::new(&c.id, reason));
            }
            keep
        });
        out.drop_undefined(&BTreeMap::new(), &mut skipped);
        (out, skipped)
    }

    /// Drops the controls that reference an undefined datum (listing them, with the datum's
    /// reason from `why` when it has one) and the datums no control references.
    fn drop_undefined(&mut self, why: &BTreeMap<String, String>, skipped: &mut Vec<NotEvaluated>) {
        let datums = &self.datums;
        self.controls.retain(|c| {
            let missing: Vec<String> = c
                .datums
                .iter()
                .filter_map(|d| DatumRef::parse(d).ok())
                .map(|r| r.label)
                .filter(|l| !datums.contains_key(l))
                .collect();
            if missing.is_empty() {
                return true;
            }
            let reasons: Vec<String> = missing
                .iter()
                .map(|l| match why.get(l) {
                    Some(r) => format!("datum {l} is not evaluated: {r}"),
                    None => format!("datum {l} is not defined"),
                })
                .collect();
            skipped.push(NotEvaluated::new(&c.id, reasons.join("; ")));
            false
        });
        let used: BTreeSet<String> = self
            .controls
            .iter()
            .flat_map(|c| c.datums.iter())
            .filter_map(|d| DatumRef::parse(d).ok())
            .map(|r| r.label)
            .collect();
        self.datums.retain(|l, _| used.contains(l));
    }

    /// The controls and size checks an evaluation error names (`control ID (…)`, `size ID`,
    /// or `datum L`: the controls that reference it), as the evaluator names them.
    fn named_by(&self, e: &Error) -> Option<Vec<&str>> {
        let Error::Gdt { what, .. } = e else {
            return None;
        };
        if let Some(z) = self
            .sizes
            .iter()
            .find(|z| *what == format!("size {}", z.id))
        {
            return Some(vec![z.id.as_str()]);
        }
        if let Some(c) = self.controls.iter().find(|c| {
            *what == format!("control {}", c.id) || what.starts_with(&format!("control {} (", c.id))
        }) {
            return Some(vec![c.id.as_str()]);
        }
        let label = what.strip_prefix("datum ")?;
        let users: Vec<&str> = self
            .controls
            .iter()
            .filter(|c| {
                c.datums
                    .iter()
                    .any(|d| DatumRef::parse(d).is_ok_and(|r| r.label == label))
            })
            .map(|c| c.id.as_str())
            .collect();
        (!users.is_empty()).then_some(users)
    }

    /// Evaluates what of this specification (a drawing's, [`Spec::from_pmi`]) the
    /// measurements allow: restricted to the measured faces ([`Spec::restricted`]), then, each
    /// time the evaluator refuses a control, size check or datum (its error names it), the rest
    /// without it. The result, and what was left out and why. An error when nothing is left to
    /// evaluate, or when the error names none of them (the approximate localization failed).
    pub fn evaluate_available(
        &self,
        model: &Model,
        measurements: &[Measurement],
    ) -> Result<(GdtResult, Vec<NotEvaluated>)> {
        let measured: BTreeSet<&str> = measurements.iter().map(|m| m.face.as_str()).collect();
        let (mut spec, mut skipped) = self.restricted(&measured);
        loop {
            if spec.controls.is_empty() && spec.sizes.is_empty() {
                return Err(Error::gdt(
                    "the specification",
                    format!(
                        "none of its {} tolerances can be evaluated with these points: {}",
                        skipped.len(),
                        skipped
                            .iter()
                            .take(8)
                            .map(|s| format!("{}: {}", s.id, s.reason))
                            .collect::<Vec<_>>()
                            .join("; ")
                    ),
                ));
            }
            match evaluate(model, measurements, &spec) {
                Ok(r) => return Ok((r, skipped)),
                Err(e) => {
                    let Some(ids) = spec.named_by(&e) else {
                        return Err(e);
                    };
                    let (rest, dropped) = spec.without(&ids, &e.to_string());
                    skipped.extend(dropped);
                    spec = rest;
                }
            }
        }
    }
}
