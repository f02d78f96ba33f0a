//! What makes a file's PMI invalid, whatever the reader could still make of it: a PMI entity
//! that references an instance the file does not define (a usage naming a face that is not
//! there), shape aspects that are their own components or datum references that contain
//! themselves (a cycle), and modifiers the AP242 enumerations do not have
//! (geometric_tolerance_modifier, simple_datum_reference_modifier).

use super::aspects::collect_refs as refs;
use super::entries::Unmapped;
use crate::step::part21::{Exchange, Instance, Value};
use std::collections::{HashMap, HashSet};

/// AP242's geometric_tolerance_modifier.
const TOLERANCE_MODIFIERS: &[&str] = &[
    "ANY_CROSS_SECTION",
    "COMMON_ZONE",
    "EACH_RADIAL_ELEMENT",
    "FREE_STATE",
    "LEAST_MATERIAL_REQUIREMENT",
    "LINE_ELEMENT",
    "MAJOR_DIAMETER",
    "MAXIMUM_MATERIAL_REQUIREMENT",
    "MINOR_DIAMETER",
    "NOT_CONVEX",
    "PITCH_DIAMETER",
    "RECIPROCITY_REQUIREMENT",
    "SEPARATE_REQUIREMENT",
    "STATISTICAL_TOLERANCE",
    "TANGENT_PLANE",
];

/// AP242's simple_datum_reference_modifier.
const DATUM_MODIFIERS: &[&str] = &[
    "ANY_CROSS_SECTION",
    "ANY_LONGITUDINAL_SECTION",
    "BASIC",
    "CONTACTING_FEATURE",
    "DEGREE_OF_FREEDOM_CONSTRAINT_U",
    "DEGREE_OF_FREEDOM_CONSTRAINT_V",
    "DEGREE_OF_FREEDOM_CONSTRAINT_W",
    "DEGREE_OF_FREEDOM_CONSTRAINT_X",
    "DEGREE_OF_FREEDOM_CONSTRAINT_Y",
    "DEGREE_OF_FREEDOM_CONSTRAINT_Z",
    "DISTANCE_VARIABLE",
    "FREE_STATE",
    "LEAST_MATERIAL_REQUIREMENT",
    "LINE",
    "MAJOR_DIAMETER",
    "MAXIMUM_MATERIAL_REQUIREMENT",
    "MINOR_DIAMETER",
    "ORIENTATION",
    "PITCH_DIAMETER",
    "PLANE",
    "POINT",
    "TRANSLATION",
];

/// Whether a partial entity is one of the PMI's (its references are checked).
fn is_pmi(name: &str) -> bool {
    name.contains("TOLERANCE")
        || name.contains("DATUM")
        || name.contains("SHAPE_ASPECT")
        || name.starts_with("DIMENSIONAL_")
        || name.starts_with("ANGULAR_")
        || name == "GEOMETRIC_ITEM_SPECIFIC_USAGE"
        || name == "ITEM_IDENTIFIED_REPRESENTATION_USAGE"
        || name == "SHAPE_DIMENSION_REPRESENTATION"
        || name == "PROJECTED_ZONE_DEFINITION"
}

fn enums<'a>(v: &'a Value, out: &mut Vec<&'a str>) {
    match v {
        Value::Enum(e) => out.push(e),
        Value::List(l) => l.iter().for_each(|v| enums(v, out)),
        Value::Typed(_, v) => enums(v, out),
        _ => {}
    }
}

/// The problems of the file's PMI, in instance order.
pub(super) fn check(x: &Exchange) -> Vec<Unmapped> {
    let mut out = Vec::new();
    let bad = |n: u64, i: &Instance, reason: String| Unmapped::of(n, i, reason);
    // Containment: aspect → components, datum reference → its base elements.
    let mut contains: HashMap<u64, Vec<u64>> = HashMap::new();
    for (&n, i) in &x.instances {
        if !i.parts.iter().any(|e| is_pmi(&e.name)) {
            continue;
        }
        let mut r = Vec::new();
        for e in &i.parts {
            e.params.iter().for_each(|v| refs(v, &mut r));
        }
        if let Some(m) = r.iter().find(|m| !x.instances.contains_key(m)) {
            out.push(bad(
                n,
                i,
                format!("it references #{m}, which the file does not define"),
            ));
            continue;
        }
        for e in &i.parts {
            let (allowed, what, at) = match e.name.as_str() {
                "GEOMETRIC_TOLERANCE_WITH_MODIFIERS" => (TOLERANCE_MODIFIERS, "tolerance", 0),
                "DATUM_REFERENCE_COMPARTMENT" | "DATUM_REFERENCE_ELEMENT" => {
                    (DATUM_MODIFIERS, "datum reference", 5)
                }
                _ => continue,
            };
            let mut found = Vec::new();
            if let Some(v) = e.params.get(at) {
                enums(v, &mut found);
            }
            if let Some(u) = found.iter().find(|m| !allowed.contains(m)) {
                out.push(bad(
                    n,
                    i,
                    format!(
                        "the {what} modifier .{u}. is not one of AP242's ({})",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        if let Some(e) = i.parts.iter().find(|e| {
            e.name.ends_with("SHAPE_ASPECT_RELATIONSHIP")
                || e.name == "SHAPE_ASPECT_DERIVING_RELATIONSHIP"
        }) {
            if let (Some(a), Some(b)) = (
                e.params.get(2).and_then(Value::as_ref_id),
                e.params.get(3).and_then(Value::as_ref_id),
            ) {
                contains.entry(a).or_default().push(b);
            }
        }
        if let Some(e) = i
            .part("DATUM_REFERENCE_COMPARTMENT")
            .or_else(|| i.part("DATUM_REFERENCE_ELEMENT"))
        {
            let mut base = Vec::new();
            if let Some(v) = e.params.get(4) {
                refs(v, &mut base);
            }
            contains.entry(n).or_default().extend(base);
        }
    }
    // Cycles of containment (depth first, on a stack of its own).
    let mut done: HashSet<u64> = HashSet::new();
    let mut starts: Vec<u64> = contains.keys().copied().collect();
    starts.sort_unstable();
    for s in starts {
        if done.contains(&s) {
            continue;
        }
        let mut path: Vec<(u64, usize)> = vec![(s, 0)];
        let mut on_path: HashSet<u64> = HashSet::from([s]);
        while let Some(top) = path.last_mut() {
            let n = top.0;
            let next = contains.get(&n).and_then(|c| c.get(top.1)).copied();
            top.1 += 1;
            match next {
                Some(m) if on_path.contains(&m) => {
                    let cycle: Vec<String> = path
                        .iter()
                        .map(|(p, _)| *p)
                        .skip_while(|p| *p != m)
                        .map(|p| format!("#{p}"))
                        .collect();
                    if let Some(i) = x.instances.get(&m) {
                        out.push(bad(
                            m,
                            i,
                            format!(
                                "shape aspects or datum references contain themselves: {} → #{m}",
                                cycle.join(" → ")
                            ),
                        ));
                    }
                    // One report a cycle: stop this search.
                    done.extend(on_path.iter().copied());
                    path.clear();
                }
                Some(m) if !done.contains(&m) => {
                    path.push((m, 0));
                    on_path.insert(m);
                }
                Some(_) => {}
                None => {
                    done.insert(n);
                    on_path.remove(&n);
                    path.pop();
                }
            }
        }
    }
    out.sort_by_key(|u| u.instance);
    out
}
