//! Datums, datum systems and geometric tolerances.

use super::aspects::{is_target, Graph};
use super::entries::{no_face, snake, Pmi, PmiDatum, PmiTolerance, Unmapped};
use super::values::{Quantity, Units};
use crate::step::part21::{Entity, Instance, Value};
use std::collections::{BTreeMap, HashMap};

/// The AP242 tolerance entities and the specification's names of their characteristics.
const CHARACTERISTICS: &[(&str, &str)] = &[
    ("FLATNESS_TOLERANCE", "flatness"),
    ("STRAIGHTNESS_TOLERANCE", "straightness"),
    ("ROUNDNESS_TOLERANCE", "circularity"),
    ("CYLINDRICITY_TOLERANCE", "cylindricity"),
    ("SURFACE_PROFILE_TOLERANCE", "profile"),
    ("LINE_PROFILE_TOLERANCE", "profile_line"),
    ("POSITION_TOLERANCE", "position"),
    ("COAXIALITY_TOLERANCE", "coaxiality"),
    ("CONCENTRICITY_TOLERANCE", "coaxiality"),
    ("SYMMETRY_TOLERANCE", "symmetry"),
    ("PARALLELISM_TOLERANCE", "parallelism"),
    ("PERPENDICULARITY_TOLERANCE", "perpendicularity"),
    ("ANGULARITY_TOLERANCE", "angularity"),
    ("CIRCULAR_RUNOUT_TOLERANCE", "circular_runout"),
    ("TOTAL_RUNOUT_TOLERANCE", "total_runout"),
];

/// Whether an instance is a geometric tolerance (GEOMETRIC_TOLERANCE or one of its subtypes).
fn is_tolerance(i: &Instance) -> bool {
    i.parts.iter().any(|e| {
        e.name == "GEOMETRIC_TOLERANCE" || CHARACTERISTICS.iter().any(|(n, _)| *n == e.name)
    })
}

/// The datums of the file, each with the faces of its features and targets.
pub(super) fn datums(g: &Graph<'_>, pmi: &mut Pmi) {
    for (n, i) in &g.x.instances {
        let Some(d) = i.part("DATUM") else { continue };
        let label = d.params.get(4).and_then(Value::as_str).unwrap_or("");
        if label.is_empty() {
            pmi.unmapped.push(Unmapped::of(
                *n,
                i,
                "a DATUM without an identification (its label)",
            ));
            continue;
        }
        let (faces, _) = g.faces(*n);
        let targets = g
            .owners_of(*n)
            .iter()
            .filter(|&&o| g.get(o).is_some_and(is_target))
            .count();
        if faces.is_empty() {
            pmi.unmapped.push(Unmapped::of(*n, i, format!(
                    "datum {label}: no face of the model is related to it (no datum feature or target whose items are faces)"
                )));
        }
        pmi.datums.push(PmiDatum {
            label: label.to_string(),
            faces,
            targets,
            instance: *n,
        });
    }
    pmi.datums.sort_by(|a, b| a.label.cmp(&b.label));
}

/// The label of a DATUM.
fn datum_label(g: &Graph<'_>, n: u64) -> Option<String> {
    g.get(n)?
        .part("DATUM")?
        .params
        .get(4)
        .and_then(Value::as_str)
        .map(str::to_string)
}

/// A datum reference modifier as a drawing writes it after the label: `M`, `L`, or the
/// modifier's name.
fn datum_modifier(g: &Graph<'_>, v: &Value) -> Option<String> {
    match v {
        Value::Typed(_, e) => datum_modifier(g, e),
        Value::Enum(e) => Some(match e.as_str() {
            "MAXIMUM_MATERIAL_REQUIREMENT" => "M".into(),
            "LEAST_MATERIAL_REQUIREMENT" => "L".into(),
            "FREE_STATE" => "F".into(),
            other => snake(other),
        }),
        Value::Ref(r) => {
            // DATUM_REFERENCE_MODIFIER_WITH_VALUE(type, value)
            let e = g.get(*r)?.parts.first()?;
            let kind = match e.params.first() {
                Some(Value::Enum(k)) => snake(k),
                _ => snake(&e.name),
            };
            Some(kind)
        }
        _ => None,
    }
}

/// A compartment or element of a datum system as written: `A`, `B(M)`, `A-B`.
fn reference(g: &Graph<'_>, n: u64, depth: usize) -> Option<String> {
    if depth > 8 {
        return None;
    }
    let i = g.get(n)?;
    if i.part("DATUM").is_some() {
        return datum_label(g, n);
    }
    let e = i
        .part("DATUM_REFERENCE_COMPARTMENT")
        .or_else(|| i.part("DATUM_REFERENCE_ELEMENT"))?;
    let base = e.params.get(4)?;
    let mut text = match base {
        Value::Ref(d) => reference(g, *d, depth + 1)?,
        Value::Typed(..) | Value::List(_) => base_list(base)?
            .iter()
            .filter_map(Value::as_ref_id)
            .map(|r| reference(g, r, depth + 1))
            .collect::<Option<Vec<_>>>()?
            .join("-"),
        _ => return None,
    };
    if let Some(m) = e.params.get(5).and_then(Value::as_list) {
        for v in m {
            if let Some(s) = datum_modifier(g, v) {
                text += &format!("({s})");
            }
        }
    }
    Some(text)
}

/// The list of a common datum (`COMMON_DATUM_LIST((#1, #2))` or a plain list).
fn base_list(v: &Value) -> Option<&[Value]> {
    match v {
        Value::Typed(_, l) => base_list(l),
        Value::List(l) => Some(l),
        _ => None,
    }
}

/// The datum references of a tolerance's DATUM_SYSTEMs (or older DATUM_REFERENCEs), in
/// order of precedence.
fn datum_refs(g: &Graph<'_>, systems: &[Value]) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut old: Vec<(i64, String)> = Vec::new();
    for s in systems.iter().filter_map(Value::as_ref_id) {
        let i = g.get(s)?;
        if let Some(ds) = i.part("DATUM_SYSTEM") {
            for c in ds.params.get(4)?.as_list()? {
                out.push(reference(g, c.as_ref_id()?, 0)?);
            }
        } else if let Some(dr) = i.part("DATUM_REFERENCE") {
            // AP214 / AP242 ed1: DATUM_REFERENCE(precedence, referenced_datum)
            let precedence = match dr.params.first() {
                Some(Value::Integer(k)) => *k,
                _ => 0,
            };
            let mut label = datum_label(g, dr.params.get(1)?.as_ref_id()?)?;
            if let Some(m) = i.part("REFERENCED_MODIFIED_DATUM") {
                if let Some(Value::Enum(e)) = m.params.first() {
                    label += &format!("({})", datum_modifier(g, &Value::Enum(e.clone()))?);
                }
            }
            old.push((precedence, label));
        } else {
            return None;
        }
    }
    old.sort_by_key(|(k, _)| *k);
    out.extend(old.into_iter().map(|(_, l)| l));
    Some(out)
}

/// The parameters of a tolerance past GEOMETRIC_TOLERANCE's four, in a simple instance of a
/// subtype (`PERPENDICULARITY_TOLERANCE('', '', #m, #a, (#ds))`).
fn extra(i: &Instance) -> &[Value] {
    match i.parts.as_slice() {
        [e] => e.params.get(4..).unwrap_or(&[]),
        _ => &[],
    }
}

/// The geometric tolerances of the file.
pub(super) fn tolerances(g: &Graph<'_>, units: &Units, pmi: &mut Pmi) {
    // Zones, projections and composite frames, by tolerance.
    let mut zones: HashMap<u64, u64> = HashMap::new();
    let mut projected: HashMap<u64, u64> = HashMap::new();
    let mut composite: HashMap<u64, u64> = HashMap::new();
    for (n, i) in &g.x.instances {
        if let Some(z) = i.part("TOLERANCE_ZONE") {
            if let Some(l) = z.params.get(4).and_then(Value::as_list) {
                for t in l.iter().filter_map(Value::as_ref_id) {
                    zones.insert(t, *n);
                }
            }
        } else if let Some(p) = i.part("PROJECTED_ZONE_DEFINITION") {
            if let Some(z) = p.params.first().and_then(Value::as_ref_id) {
                projected.insert(z, *n);
            }
        } else if let Some(r) = i.part("GEOMETRIC_TOLERANCE_RELATIONSHIP") {
            let name = r.params.first().and_then(Value::as_str).unwrap_or("");
            if let (true, Some(a), Some(b)) = (
                name.eq_ignore_ascii_case("composite"),
                r.params.get(2).and_then(Value::as_ref_id),
                r.params.get(3).and_then(Value::as_ref_id),
            ) {
                composite.insert(b, a);
            }
        }
    }
    let found: Vec<(u64, &Instance)> =
        g.x.instances
            .iter()
            .filter(|(_, i)| is_tolerance(i))
            .map(|(n, i)| (*n, i))
            .collect();
    // Ids: the name when unique among the tolerances.
    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    for (_, i) in &found {
        if let Some(s) = base(i).and_then(|b| b.params.first()?.as_str()) {
            *names.entry(s).or_default() += 1;
        }
    }
    let id_of = |n: u64, i: &Instance| -> String {
        match base(i).and_then(|b| b.params.first()?.as_str()) {
            Some(s) if !s.is_empty() && names.get(s) == Some(&1) => s.to_string(),
            _ => format!("t{n}"),
        }
    };
    let ids: HashMap<u64, String> = found.iter().map(|(n, i)| (*n, id_of(*n, i))).collect();
    for (n, i) in &found {
        let n = *n;
        let unmapped = |reason: String| Unmapped::of(n, i, reason);
        let Some(b) = base(i) else {
            pmi.unmapped
                .push(unmapped("no GEOMETRIC_TOLERANCE parameters".into()));
            continue;
        };
        let Some((kind, characteristic)) = CHARACTERISTICS
            .iter()
            .find(|(k, _)| i.part(k).is_some())
            .copied()
        else {
            pmi.unmapped.push(unmapped(
                "a GEOMETRIC_TOLERANCE of no characteristic (no subtype such as FLATNESS_TOLERANCE)"
                    .into(),
            ));
            continue;
        };
        let magnitude = b
            .params
            .get(2)
            .and_then(Value::as_ref_id)
            .and_then(|m| units.measure(g.x, m));
        let value = match magnitude {
            Some(m) if m.quantity != Quantity::Angle && m.value >= 0.0 => m.value,
            _ => {
                pmi.unmapped.push(unmapped(
                    "its magnitude is not a length measure of at least 0 (parameter 3)".into(),
                ));
                continue;
            }
        };
        // The datum systems: WITH_DATUM_REFERENCE's set, or a simple subtype's fifth parameter.
        let systems = i
            .part("GEOMETRIC_TOLERANCE_WITH_DATUM_REFERENCE")
            .and_then(|e| e.params.first())
            .or_else(|| extra(i).first().filter(|v| v.as_list().is_some()))
            .and_then(Value::as_list)
            .unwrap_or(&[]);
        let Some(datums) = datum_refs(g, systems) else {
            pmi.unmapped.push(unmapped(
                "its datum system cannot be read (DATUM_SYSTEM → DATUM_REFERENCE_COMPARTMENT → DATUM)"
                    .into(),
            ));
            continue;
        };
        let mut modifiers = Vec::new();
        if let Some(m) = i.part("GEOMETRIC_TOLERANCE_WITH_MODIFIERS") {
            for v in m.params.first().and_then(Value::as_list).unwrap_or(&[]) {
                if let Value::Enum(e) = v {
                    modifiers.push(match e.as_str() {
                        "MAXIMUM_MATERIAL_REQUIREMENT" => "mmc".to_string(),
                        "LEAST_MATERIAL_REQUIREMENT" => "lmc".to_string(),
                        other => snake(other),
                    });
                }
            }
        }
        let aspect = b.params.get(3).and_then(Value::as_ref_id);
        let target = aspect.and_then(|a| feature_of(g, a));
        if aspect
            .and_then(|a| g.get(a))
            .is_some_and(|a| a.part("ALL_AROUND_SHAPE_ASPECT").is_some())
        {
            modifiers.push("all_around".into());
        }
        let (faces, construction) = target.map(|a| g.faces(a)).unwrap_or_default();
        let mut zone = "width".to_string();
        let mut projected_length = None;
        if let Some(z) = zones.get(&n) {
            if let Some(form) = g
                .get(*z)
                .and_then(|zi| zi.part("TOLERANCE_ZONE"))
                .and_then(|e| e.params.get(5))
                .and_then(Value::as_ref_id)
                .and_then(|f| g.get(f))
                .and_then(|f| f.part("TOLERANCE_ZONE_FORM"))
                .and_then(|e| e.params.first())
                .and_then(Value::as_str)
            {
                zone = match form.to_ascii_lowercase().as_str() {
                    "cylindrical or circular" | "cylindrical" | "circular" => "diameter".into(),
                    "spherical" => "spherical_diameter".into(),
                    other => snake(other),
                };
            }
            if let Some(p) = projected.get(z) {
                modifiers.push("projected".into());
                projected_length = g
                    .get(*p)
                    .and_then(|pi| pi.part("PROJECTED_ZONE_DEFINITION"))
                    .and_then(|e| e.params.get(3))
                    .and_then(Value::as_ref_id)
                    .and_then(|m| units.measure(g.x, m))
                    .map(|m| m.value);
            }
        }
        let displacement = i
            .part("UNEQUALLY_DISPOSED_GEOMETRIC_TOLERANCE")
            .and_then(|e| e.params.first())
            .and_then(Value::as_ref_id)
            .and_then(|m| units.measure(g.x, m))
            .map(|m| m.value);
        if displacement.is_some() {
            modifiers.push("unequally_disposed".into());
        }
        let mut per_unit = Vec::new();
        if let Some(u) = i.part("GEOMETRIC_TOLERANCE_WITH_DEFINED_UNIT") {
            if let Some(m) = u
                .params
                .first()
                .and_then(Value::as_ref_id)
                .and_then(|m| units.measure(g.x, m))
            {
                per_unit.push(m.value);
            }
        }
        if let Some(u) = i.part("GEOMETRIC_TOLERANCE_WITH_DEFINED_AREA_UNIT") {
            if let Some(m) = u
                .params
                .get(1)
                .and_then(Value::as_ref_id)
                .and_then(|m| units.measure(g.x, m))
            {
                per_unit.push(m.value);
            }
        }
        let maximum = i
            .part("GEOMETRIC_TOLERANCE_WITH_MAXIMUM_TOLERANCE")
            .and_then(|e| e.params.first())
            .and_then(Value::as_ref_id)
            .and_then(|m| units.measure(g.x, m))
            .map(|m| m.value);
        if faces.is_empty() {
            pmi.unmapped.push(unmapped(no_face(
                "its toleranced shape aspect",
                aspect,
                &construction,
            )));
        }
        pmi.tolerances.push(PmiTolerance {
            id: ids[&n].clone(),
            characteristic,
            value,
            zone,
            modifiers,
            datums,
            faces,
            displacement,
            projected_length,
            per_unit,
            maximum,
            composite_of: composite.get(&n).and_then(|u| ids.get(u)).cloned(),
            entity: kind.to_string(),
            instance: n,
        });
    }
}

/// A tolerance's GEOMETRIC_TOLERANCE parameters (name, description, magnitude, aspect): its
/// partial entity of that name, or a simple instance of a subtype.
fn base(i: &Instance) -> Option<&Entity> {
    i.part("GEOMETRIC_TOLERANCE").or(match i.parts.as_slice() {
        [e] if e.params.len() >= 4 => Some(e),
        _ => None,
    })
}

/// The shape aspect whose faces a tolerance's target names: the aspect itself, or the
/// feature a DIMENSIONAL_SIZE applies to (a tolerance on a feature of size), or the whole part.
fn feature_of(g: &Graph<'_>, n: u64) -> Option<u64> {
    let i = g.get(n)?;
    if let Some(d) = i
        .part("DIMENSIONAL_SIZE")
        .or_else(|| i.part("ANGULAR_SIZE"))
    {
        return d.params.first()?.as_ref_id();
    }
    if let Some(d) = i
        .part("DIMENSIONAL_LOCATION")
        .or_else(|| i.part("ANGULAR_LOCATION"))
    {
        return d.params.get(2)?.as_ref_id();
    }
    Some(n)
}
