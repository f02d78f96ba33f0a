//! QIF in: a QIF document's datums and characteristics (a QIF MBD or Plan file, or a results
//! file `cas` wrote) as the drawing's GD&T, in the form of the STEP reader's PMI
//! ([`surfaces::step::Pmi`]), so that the one conversion `tolerance::gdt::Spec::from_pmi`
//! makes the specification `cas gdt --spec PART.qif` evaluates.
//!
//! The faces. A feature nominal names its faces either by `EntityExternalIds` (external
//! entities whose `EntityId` is a face id of the model: what `cas` writes) or by
//! `EntityInternalIds` (faces of the QIF document's own topology). A QIF `Face` is found in the
//! model by its `label`, which translators carry from the STEP file's ADVANCED_FACE name (MBDVidia
//! does: NIST CTC 01's QIF labels are the STEP names); a name shared by several faces of the
//! file (the two halves of a cylinder) maps to all of them, which is right only when the
//! feature names as many QIF faces with that label: otherwise the characteristic is listed as
//! not mapped. Faces are not matched by their geometry.
//!
//! Units: lengths are converted from the document's primary linear unit to millimetres (the
//! unit of an imported STEP model), angles from its (PMI) angular unit to degrees.

use super::error::QifError;
use super::read::{parse, Reader};
use roxmltree::Node;
use std::collections::{BTreeMap, BTreeSet};
use surfaces::step::pmi::{PmiDatum, PmiDimension, PmiTolerance, Unmapped};
use surfaces::step::Pmi;
use surfaces::Model;

/// How the model's faces are named: their ids, and the STEP names the file gives them (empty
/// for a model that is not a STEP file).
pub struct FaceNames {
    ids: BTreeSet<String>,
    by_name: BTreeMap<String, Vec<String>>,
}

impl FaceNames {
    /// The faces of `model`; `names` the STEP name of each face, in order (from
    /// `surfaces::step::Imported::names`), or empty.
    pub fn new(model: &Model, names: &[String]) -> Self {
        let ids: BTreeSet<String> = model.faces().iter().map(|f| f.id().to_string()).collect();
        let mut by_name: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for (f, n) in model.faces().iter().zip(names) {
            if !n.is_empty() {
                by_name
                    .entry(n.clone())
                    .or_default()
                    .push(f.id().to_string());
            }
        }
        Self { ids, by_name }
    }
}

/// The geometric characteristics, by QIF type prefix, with the PMI's name.
fn geometric(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "Flatness" => "flatness",
        "Straightness" => "straightness",
        "Circularity" => "circularity",
        "Cylindricity" => "cylindricity",
        "Parallelism" => "parallelism",
        "Perpendicularity" => "perpendicularity",
        "Angularity" => "angularity",
        "Position" => "position",
        "SurfaceProfile" | "SurfaceProfileNonUniform" => "profile",
        "LineProfile" => "profile_line",
        "CircularRunout" => "circular_runout",
        "TotalRunout" => "total_runout",
        "Concentricity" | "Coaxiality" => "coaxiality",
        "Symmetry" => "symmetry",
        _ => return None,
    })
}

/// The dimensional characteristics, by QIF type prefix, with the PMI's kind and whether the
/// value is an angle.
fn dimensional(kind: &str) -> Option<(&'static str, bool)> {
    Some(match kind {
        "Diameter" => ("diameter", false),
        "Radius" => ("radius", false),
        "SphericalDiameter" => ("spherical_diameter", false),
        "SphericalRadius" => ("spherical_radius", false),
        "Length" | "Width" | "Height" | "Depth" | "Thickness" | "Distance" | "DistanceBetween"
        | "DistanceFrom" | "Chord" | "Curvilength" => ("linear_distance", false),
        "Angle" | "AngleBetween" | "AngleFrom" | "AngularCoordinate" => ("angular_size", true),
        _ => return None,
    })
}

/// The factor of a unit element (`LinearUnit`, `AngularUnit`): its `UnitConversion/Factor`
/// (the size in SI units), 1 without one.
fn factor(r: &Reader<'_, '_>, unit: Option<Node<'_, '_>>) -> Result<f64, QifError> {
    match unit
        .and_then(|u| r.child(u, "UnitConversion"))
        .and_then(|c| r.child(c, "Factor"))
    {
        Some(f) => r.number(f),
        None => Ok(1.0),
    }
}

/// Reads the drawing of a QIF document: its datums, geometric tolerances and dimensions on the
/// faces of the model (`faces`), with what could not be mapped and why. `file` names it in
/// errors. Errors: text that is not XML, a root that is not `QIFDocument`, a reference to an
/// id the document does not have, a value that is not a number (each with the line).
pub fn read_drawing(text: &str, file: &str, faces: &FaceNames) -> Result<Pmi, QifError> {
    let doc = parse(text, file)?;
    let r = Reader::new(&doc)?;
    let units = r.all("PrimaryUnits").next();
    // Lengths in mm: the primary linear unit's size in metres × 1000 (mm when none is given).
    let linear = units.and_then(|u| r.child(u, "LinearUnit"));
    let name = |u: Option<Node<'_, '_>>| {
        u.and_then(|u| r.child(u, "UnitName"))
            .map(|n| r.text(n).to_ascii_lowercase())
    };
    // Known units by name (a written factor is often rounded: 0.017453292519943), others by
    // their factor.
    let mm = match name(linear).as_deref() {
        None => 1.0,
        Some("mm" | "millimeter" | "millimetre") => 1.0,
        Some("inch" | "in") => 25.4,
        Some("m" | "meter" | "metre") => 1000.0,
        Some(_) => 1000.0 * factor(&r, linear)?,
    };
    // Angles in degrees: the (PMI) angular unit's size in radians (degrees when none).
    let angular = units.and_then(|u| {
        r.child(u, "PMIAngularUnit")
            .or_else(|| r.child(u, "AngularUnit"))
    });
    let deg = match name(angular).as_deref() {
        None => 1.0,
        Some("degree" | "degrees" | "deg") => 1.0,
        Some("radian" | "radians" | "rad") => 180.0 / core::f64::consts::PI,
        Some(_) => factor(&r, angular)?.to_degrees(),
    };
    let mut unmapped = Vec::new();
    let line = |n: Node<'_, '_>| doc.text_pos_at(n.range().start).row as usize;
    let qid = |n: Node<'_, '_>| {
        n.attribute("id")
            .and_then(|v| v.parse().ok())
            .unwrap_or(0u64)
    };

    // The faces of a feature nominal, or why they are not known.
    let feature_faces = |nominal: Node<'_, '_>| -> Result<Result<Vec<String>, String>, QifError> {
        let mut out = BTreeSet::new();
        for e in r.id_list(nominal, "EntityExternalIds")? {
            let ent = r.find(nominal, e)?;
            let id = r.child(ent, "EntityId").map(|n| r.text(n)).unwrap_or("");
            if !faces.ids.contains(id) {
                return Ok(Err(format!(
                    "its external entity {e} names face '{id}', which the model does not have"
                )));
            }
            out.insert(id.to_string());
        }
        let mut labels: BTreeMap<String, usize> = BTreeMap::new();
        for e in r.id_list(nominal, "EntityInternalIds")? {
            let face = r.find(nominal, e)?;
            if face.tag_name().name() != "Face" {
                return Ok(Err(format!(
                    "its entity {e} is a QIF {}, not a face",
                    face.tag_name().name()
                )));
            }
            let label = face.attribute("label").unwrap_or("");
            *labels.entry(label.to_string()).or_default() += 1;
        }
        for (label, n) in labels {
            match faces.by_name.get(&label) {
                Some(ids) if ids.len() == n => out.extend(ids.iter().cloned()),
                Some(ids) => {
                    return Ok(Err(format!(
                        "{n} of its QIF faces carry the label '{label}', which {} faces of the model share: which of them is meant is not known",
                        ids.len()
                    )))
                }
                None if faces.ids.contains(&label) => {
                    out.insert(label);
                }
                None => {
                    return Ok(Err(format!(
                        "its QIF face labelled '{label}' is no face of the model (the labels must be the STEP file's face names)"
                    )))
                }
            }
        }
        if out.is_empty() {
            return Ok(Err("it names no face".into()));
        }
        Ok(Ok(out.into_iter().collect()))
    };
    // The faces of a list of feature nominals.
    let nominal_faces = |from: Node<'_, '_>| -> Result<Result<Vec<String>, String>, QifError> {
        let mut all = BTreeSet::new();
        let ids = r.id_list(from, "FeatureNominalIds")?;
        if ids.is_empty() {
            return Ok(Err("it names no feature".into()));
        }
        for f in ids {
            match feature_faces(r.find(from, f)?)? {
                Ok(fs) => all.extend(fs),
                Err(why) => return Ok(Err(format!("feature {f}: {why}"))),
            }
        }
        Ok(Ok(all.into_iter().collect()))
    };

    let mut datums = Vec::new();
    let mut labels: BTreeMap<u64, String> = BTreeMap::new();
    for d in r.all("DatumDefinition") {
        let label = r.text(r.need(d, "DatumLabel")?).to_string();
        labels.insert(qid(d), label.clone());
        match nominal_faces(d)? {
            Ok(fs) => datums.push(PmiDatum::new(&label, fs, qid(d))),
            Err(why) => {
                unmapped.push(Unmapped::new(
                    qid(d),
                    line(d),
                    "DatumDefinition",
                    format!("datum {label}: {why}"),
                ));
                datums.push(PmiDatum::new(&label, Vec::new(), qid(d)));
            }
        }
    }
    // A datum reference frame as written: `A`, `B(M)`, `A-B`.
    let frame = |drf: Node<'_, '_>| -> Result<Result<Vec<String>, String>, QifError> {
        let mut out = Vec::new();
        let Some(list) = r.child(drf, "Datums") else {
            return Ok(Ok(out));
        };
        for d in list
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "Datum")
        {
            let modifier = |s: Node<'_, '_>| match r.child(s, "MaterialModifier").map(|m| r.text(m))
            {
                Some("MAXIMUM") | Some("MAXIMUM_RPR") => "(M)",
                Some("LEAST") | Some("LEAST_RPR") => "(L)",
                _ => "",
            };
            let label = |s: Node<'_, '_>| -> Result<String, QifError> {
                let def = r.follow(s, "DatumDefinitionId")?;
                Ok(labels.get(&qid(def)).cloned().unwrap_or_default())
            };
            if let Some(s) = r.child(d, "SimpleDatum") {
                out.push(format!("{}{}", label(s)?, modifier(s)));
            } else if let Some(c) = r.child(d, "CompoundDatum") {
                let parts: Vec<String> = c
                    .descendants()
                    .filter(|n| n.is_element() && n.tag_name().name() == "Datum")
                    .map(|s| Ok(format!("{}{}", label(s)?, modifier(s))))
                    .collect::<Result<_, QifError>>()?;
                out.push(parts.join("-"));
            } else {
                return Ok(Err(
                    "a datum given by a feature rather than a datum definition is not read yet"
                        .into(),
                ));
            }
        }
        Ok(Ok(out))
    };

    let mut tolerances = Vec::new();
    let mut dimensions = Vec::new();
    for nominal in r
        .all("CharacteristicNominals")
        .flat_map(|l| l.children().filter(|c| c.is_element()))
    {
        let tag = nominal.tag_name().name();
        let kind = tag.strip_suffix("CharacteristicNominal").unwrap_or(tag);
        let def = r.follow(nominal, "CharacteristicDefinitionId")?;
        let id = r
            .child(nominal, "Name")
            .map(|n| r.text(n).to_string())
            .unwrap_or_else(|| format!("{kind}.{}", qid(nominal)));
        let skip =
            |why: String| Unmapped::new(qid(nominal), line(nominal), tag, format!("{id}: {why}"));
        let fs = match nominal_faces(nominal)? {
            Ok(fs) => fs,
            Err(why) => {
                unmapped.push(skip(why));
                continue;
            }
        };
        if let Some(characteristic) = geometric(kind) {
            let Some(v) = r.child(def, "ToleranceValue") else {
                unmapped.push(skip(
                    "its definition has no ToleranceValue (a zone per unit area is not read yet)"
                        .into(),
                ));
                continue;
            };
            let value = r.number(v)? * mm;
            let refs = match r.child(def, "DatumReferenceFrameId") {
                None => Vec::new(),
                Some(_) => match frame(r.follow(def, "DatumReferenceFrameId")?)? {
                    Ok(d) => d,
                    Err(why) => {
                        unmapped.push(skip(why));
                        continue;
                    }
                },
            };
            let mut modifiers = Vec::new();
            match r.child(def, "MaterialCondition").map(|m| r.text(m)) {
                Some("MAXIMUM") => modifiers.push("mmc".to_string()),
                Some("LEAST") => modifiers.push("lmc".to_string()),
                _ => {}
            }
            let zone = match r
                .child(def, "ZoneShape")
                .and_then(|z| z.children().find(|c| c.is_element()))
            {
                Some(z)
                    if z.tag_name().name() == "DiametricalZone"
                        || z.tag_name().name() == "CylindricalZone" =>
                {
                    "diameter"
                }
                Some(z) if z.tag_name().name() == "SphericalZone" => "spherical_diameter",
                _ => "width",
            };
            let mut t = PmiTolerance::new(&id, characteristic, value, refs, fs, tag, qid(nominal))
                .with_zone(zone)
                .with_modifiers(modifiers);
            // A profile zone not equally disposed: its outer part (OuterDisposition), or its
            // centre's offset outward (ISO's UZ, UnequallyDisposedZone).
            if let Some(o) = r.optional(def, "OuterDisposition")? {
                t = t.with_displacement(o * mm);
            } else if let Some(c) = r.optional(def, "UnequallyDisposedZone")? {
                t = t.with_displacement(0.5 * value + c * mm);
            }
            tolerances.push(t);
        } else if let Some((kind, angle)) = dimensional(kind) {
            let scale = if angle { deg } else { mm };
            let nominal_value = r.optional(nominal, "TargetValue")?.map(|v| v * scale);
            let (mut plus, mut minus) = (None, None);
            if let Some(t) = r.child(def, "Tolerance") {
                let hi = r.optional(t, "MaxValue")?.map(|v| v * scale);
                let lo = r.optional(t, "MinValue")?.map(|v| v * scale);
                let limit = r.child(t, "DefinedAsLimit").map(|d| r.text(d)) == Some("true");
                match (limit, nominal_value) {
                    (true, Some(n)) => {
                        plus = hi.map(|h| h - n);
                        minus = lo.map(|l| n - l);
                    }
                    (true, None) => {
                        unmapped.push(skip("its limits are given without a target value".into()));
                        continue;
                    }
                    (false, _) => {
                        plus = hi;
                        // 0 − l, not −l: a lower deviation of 0 reads as +0.
                        minus = lo.map(|l| 0.0 - l);
                    }
                }
            }
            dimensions.push(PmiDimension::new(
                &id,
                kind,
                (nominal_value, plus, minus),
                if angle { "deg" } else { "mm" },
                fs,
                tag,
                qid(nominal),
            ));
        } else {
            unmapped.push(skip(format!("a {kind} characteristic is not read yet")));
        }
    }
    Ok(Pmi::new(datums, tolerances, dimensions).with_unmapped(unmapped))
}
