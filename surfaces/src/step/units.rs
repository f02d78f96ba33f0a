//! The file's units: the length unit (SI with a prefix, or converted: inch, foot) in
//! millimetres and the plane-angle unit in radians.

use super::error::ImportError;
use super::part21::{Exchange, Value};

/// The size of the file's length unit in millimetres and its name; the size of its plane-angle
/// unit in radians.
pub(crate) fn units(x: &Exchange) -> Result<((String, f64), f64), ImportError> {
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
