//! Size and location dimensions: their values and limits.

use super::aspects::Graph;
use super::entries::{no_face, snake, Pmi, PmiDimension, Unmapped};
use super::values::{Measure, Quantity, Units};
use crate::step::part21::Value;
use std::collections::{BTreeSet, HashMap};

/// The dimension entities (sizes of one aspect, locations between two).
const DIMENSIONS: &[&str] = &[
    "DIMENSIONAL_SIZE",
    "ANGULAR_SIZE",
    "DIMENSIONAL_LOCATION",
    "ANGULAR_LOCATION",
];

/// The dimensions of the file.
pub(super) fn dimensions(g: &Graph<'_>, units: &Units, pmi: &mut Pmi) {
    // Values and limits by dimension.
    let mut values: HashMap<u64, u64> = HashMap::new();
    let mut limits: HashMap<u64, u64> = HashMap::new();
    for i in g.x.instances.values() {
        if let Some(d) = i.part("DIMENSIONAL_CHARACTERISTIC_REPRESENTATION") {
            if let (Some(dim), Some(rep)) = (
                d.params.first().and_then(Value::as_ref_id),
                d.params.get(1).and_then(Value::as_ref_id),
            ) {
                values.entry(dim).or_insert(rep);
            }
        } else if let Some(p) = i.part("PLUS_MINUS_TOLERANCE") {
            if let (Some(range), Some(dim)) = (
                p.params.first().and_then(Value::as_ref_id),
                p.params.get(1).and_then(Value::as_ref_id),
            ) {
                limits.entry(dim).or_insert(range);
            }
        }
    }
    for (&n, i) in &g.x.instances {
        let Some(e) = DIMENSIONS.iter().find_map(|d| i.part(d)) else {
            continue;
        };
        let unmapped = |reason: String| Unmapped::of(n, i, reason);
        let location = e.name.ends_with("LOCATION");
        let angular = e.name.starts_with("ANGULAR");
        let kind = match (angular, location) {
            (true, false) => "angular_size".to_string(),
            (true, true) => "angular_location".to_string(),
            (false, false) => snake(e.params.get(1).and_then(Value::as_str).unwrap_or("")),
            (false, true) => snake(e.params.first().and_then(Value::as_str).unwrap_or("")),
        };
        let kind = if kind.is_empty() {
            if location { "location" } else { "size" }.to_string()
        } else {
            kind
        };
        // Faces: a size's feature, or both ends of a location.
        let aspects: Vec<u64> = if location {
            [2, 3]
                .iter()
                .filter_map(|&k| e.params.get(k).and_then(Value::as_ref_id))
                .collect()
        } else {
            e.params
                .first()
                .and_then(Value::as_ref_id)
                .into_iter()
                .collect()
        };
        let mut faces = BTreeSet::new();
        let mut construction = BTreeSet::new();
        for &a in &aspects {
            let (f, c) = g.faces(a);
            faces.extend(f);
            construction.extend(c);
        }
        // The value: 'nominal value', or the limits, in the SHAPE_DIMENSION_REPRESENTATION.
        let mut nominal = None;
        let (mut upper, mut lower) = (None, None);
        let mut quantity = if angular {
            Quantity::Angle
        } else {
            Quantity::Length
        };
        if let Some(rep) = values.get(&n).and_then(|r| g.get(*r)) {
            let items = rep
                .parts
                .first()
                .and_then(|e| e.params.get(1))
                .and_then(Value::as_list)
                .unwrap_or(&[]);
            let measures: Vec<Measure> = items
                .iter()
                .filter_map(Value::as_ref_id)
                .filter_map(|m| units.measure(g.x, m))
                .filter(|m| m.quantity != Quantity::Other)
                .collect();
            for m in &measures {
                match m.name.to_ascii_lowercase().as_str() {
                    "upper limit" => upper = Some(m.value),
                    "lower limit" => lower = Some(m.value),
                    "nominal value" => nominal = Some(m.value),
                    _ if measures.len() == 1 => nominal = Some(m.value),
                    _ => {}
                }
                quantity = m.quantity;
            }
        }
        let mut plus = None;
        let mut minus = None;
        let mut fit = None;
        if let (Some(u), Some(l)) = (upper, lower) {
            let c = nominal.unwrap_or(0.5 * (u + l));
            nominal = Some(c);
            plus = Some(u - c);
            minus = Some(c - l);
        }
        if let Some(range) = limits.get(&n).and_then(|r| g.get(*r)) {
            if let Some(tv) = range.part("TOLERANCE_VALUE") {
                let bound = |k: usize| {
                    tv.params
                        .get(k)
                        .and_then(Value::as_ref_id)
                        .and_then(|m| units.measure(g.x, m))
                        .map(|m| m.value)
                };
                match (bound(0), bound(1)) {
                    (Some(lo), Some(hi)) => {
                        minus = Some(0.0 - lo);
                        plus = Some(hi);
                    }
                    _ => pmi.unmapped.push(unmapped(
                        "its PLUS_MINUS_TOLERANCE's TOLERANCE_VALUE bounds are not measures".into(),
                    )),
                }
            } else if let Some(lf) = range.part("LIMITS_AND_FITS") {
                // (form variance, zone variance, grade, source): 'H' and '7' make H7.
                let s = |k: usize| lf.params.get(k).and_then(Value::as_str).unwrap_or("");
                fit = Some(format!("{}{}", s(1), s(2)));
            } else {
                pmi.unmapped.push(unmapped(format!(
                    "its limits are a {}, neither a TOLERANCE_VALUE nor LIMITS_AND_FITS",
                    range.type_name()
                )));
            }
        }
        if nominal.is_none() && values.contains_key(&n) {
            pmi.unmapped.push(unmapped(
                "its SHAPE_DIMENSION_REPRESENTATION has no length or angle measure".into(),
            ));
        }
        if faces.is_empty() {
            pmi.unmapped.push(unmapped(no_face(
                "its shape aspect",
                aspects.first().copied(),
                &construction,
            )));
        }
        pmi.dimensions.push(PmiDimension {
            id: format!("d{n}"),
            kind,
            nominal,
            plus,
            minus,
            fit,
            unit: if quantity == Quantity::Angle {
                "deg"
            } else {
                "mm"
            },
            faces: faces.into_iter().collect(),
            entity: e.name.clone(),
            instance: n,
        });
    }
}
