//! The file's units: the length unit (SI with a prefix, or a conversion-based unit by its
//! conversion factor: inch, foot, a 'METRE' defined as 1000 mm) in millimetres and the
//! plane-angle unit in radians; per representation context (the units a solid's own context
//! assigns), and for the file as a whole when every context agrees.

use super::error::ImportError;
use super::part21::{Exchange, Instance, Value};

/// A length unit: its name and size in millimetres.
pub(crate) type Length = (String, f64);

/// The units of the contexts of the file's representations: the length unit and the size of
/// the plane-angle unit in radians. A file whose contexts assign different length units is
/// refused here; [`context_units`] reads one context's.
pub(crate) fn units(x: &Exchange) -> Result<(Length, f64), ImportError> {
    let assigned = assigned_units(x, None);
    let (lengths, angle) = read_units(x, &assigned)?;
    match lengths.as_slice() {
        [] => Ok((("MILLIMETRE (no unit given)".into(), 1.0), angle)),
        [a, rest @ ..] => {
            if rest.iter().all(|b| same(a.1, b.1)) {
                Ok((a.clone(), angle))
            } else {
                Err(ImportError {
                    instance: None,
                    face: None,
                    message: format!(
                        "the file declares several length units ({}) and no solid's representation context says which it uses",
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

/// The units a representation context `ctx` assigns (its GLOBAL_UNIT_ASSIGNED_CONTEXT); `None`
/// when it assigns none, or no single length unit.
pub(crate) fn context_units(x: &Exchange, ctx: u64) -> Result<Option<(Length, f64)>, ImportError> {
    let assigned = assigned_units(x, Some(ctx));
    if assigned.is_empty() {
        return Ok(None);
    }
    let (lengths, angle) = read_units(x, &assigned)?;
    Ok(match lengths.as_slice() {
        [a, rest @ ..] if rest.iter().all(|b| same(a.1, b.1)) => Some((a.clone(), angle)),
        _ => None,
    })
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// The unit instances assigned by the contexts (all of the file's, or the one `ctx`): an inch
/// is defined through a millimetre that is not itself a unit of the file.
fn assigned_units(x: &Exchange, ctx: Option<u64>) -> Vec<u64> {
    let contexts: Vec<&Instance> = match ctx {
        Some(c) => x.instances.get(&c).into_iter().collect(),
        None => x.instances.values().collect(),
    };
    let mut out: Vec<u64> = contexts
        .into_iter()
        .filter_map(|i| i.part("GLOBAL_UNIT_ASSIGNED_CONTEXT"))
        .filter_map(|e| e.params.first().and_then(Value::as_list))
        .flat_map(|l| l.iter().filter_map(Value::as_ref_id))
        .collect();
    out.sort_unstable();
    out.dedup();
    if out.is_empty() && ctx.is_none() {
        // No context assigns units: every unit instance of the file counts.
        out = x.instances.keys().copied().collect();
    }
    out
}

/// The length units (distinct) and the angle unit among the instances `ids`.
fn read_units(x: &Exchange, ids: &[u64]) -> Result<(Vec<Length>, f64), ImportError> {
    let mut lengths: Vec<Length> = Vec::new();
    let mut angle = 1.0;
    for &n in ids {
        let Some(i) = x.instances.get(&n) else {
            continue;
        };
        if i.part("LENGTH_UNIT").is_some() {
            let l = length_unit(x, n, 0)?;
            if !lengths.iter().any(|m| m.0 == l.0 && same(m.1, l.1)) {
                lengths.push(l);
            }
        }
        if i.part("PLANE_ANGLE_UNIT").is_some() {
            angle = angle_unit(x, n, 0)?;
        }
    }
    Ok((lengths, angle))
}

fn error(x: &Exchange, n: u64, message: String) -> ImportError {
    ImportError {
        instance: x.instances.get(&n).map(|i| (n, i.type_name(), i.line)),
        face: None,
        message,
    }
}

/// An SI prefix's factor.
fn prefix(p: Option<&Value>) -> Option<f64> {
    match p {
        Some(Value::Enum(e)) => match e.as_str() {
            "MILLI" => Some(1e-3),
            "CENTI" => Some(1e-2),
            "DECI" => Some(1e-1),
            "MICRO" => Some(1e-6),
            "NANO" => Some(1e-9),
            "KILO" => Some(1e3),
            "DECA" => Some(1e1),
            "HECTO" => Some(1e2),
            _ => None,
        },
        Some(Value::Unset) | None => Some(1.0),
        _ => None,
    }
}

/// The conversion factor of a CONVERSION_BASED_UNIT `n`: its MEASURE_WITH_UNIT's value times
/// the size of the unit it is given in (through `size`), or `None` when it cannot be read.
fn conversion(
    x: &Exchange,
    c: &[Value],
    depth: usize,
    size: impl Fn(u64, usize) -> Result<f64, ImportError>,
) -> Result<Option<f64>, ImportError> {
    let Some(m) = c.get(1).and_then(Value::as_ref_id) else {
        return Ok(None);
    };
    let Some(mi) = x.instances.get(&m) else {
        return Ok(None);
    };
    let Some(mw) = mi
        .parts
        .iter()
        .find(|e| e.name.ends_with("MEASURE_WITH_UNIT"))
    else {
        return Ok(None);
    };
    let value = match mw.params.first() {
        Some(Value::Typed(_, v)) => v.as_f64(),
        Some(v) => v.as_f64(),
        None => None,
    };
    let (Some(value), Some(unit)) = (value, mw.params.get(1).and_then(Value::as_ref_id)) else {
        return Ok(None);
    };
    let f = value * size(unit, depth + 1)?;
    Ok((f.is_finite() && f > 0.0).then_some(f))
}

/// The length unit `n`: its name and size in millimetres.
pub(crate) fn length_unit(x: &Exchange, n: u64, depth: usize) -> Result<Length, ImportError> {
    let i = x
        .instances
        .get(&n)
        .ok_or_else(|| error(x, n, format!("the unit #{n} is referenced but not defined")))?;
    if depth > 8 {
        return Err(error(
            x,
            n,
            "the units are defined through each other in a cycle".into(),
        ));
    }
    if let Some(si) = i.part("SI_UNIT") {
        let f =
            prefix(si.params.first()).ok_or_else(|| error(x, n, "an unknown SI prefix".into()))?;
        let name = match si.params.first() {
            Some(Value::Enum(e)) => format!("{e}METRE"),
            _ => "METRE".into(),
        };
        return Ok((name, f * 1000.0));
    }
    if let Some(c) = i.part("CONVERSION_BASED_UNIT") {
        let name = c
            .params
            .first()
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_ascii_uppercase();
        if let Some(mm) = conversion(x, &c.params, depth, |u, d| Ok(length_unit(x, u, d)?.1))? {
            return Ok((name, mm));
        }
        let mm = match name.as_str() {
            "INCH" => 25.4,
            "FOOT" => 304.8,
            "MILLIMETRE" | "MILLIMETER" => 1.0,
            "METRE" | "METER" => 1000.0,
            _ => {
                return Err(error(
                    x,
                    n,
                    format!(
                        "the length unit '{name}' has no readable conversion factor and is not known by name: use mm, m or inch"
                    ),
                ))
            }
        };
        return Ok((name, mm));
    }
    Err(error(
        x,
        n,
        "a length unit must be an SI_UNIT or a CONVERSION_BASED_UNIT".into(),
    ))
}

/// The plane-angle unit `n` in radians.
pub(crate) fn angle_unit(x: &Exchange, n: u64, depth: usize) -> Result<f64, ImportError> {
    let Some(i) = x.instances.get(&n) else {
        return Err(error(
            x,
            n,
            format!("the unit #{n} is referenced but not defined"),
        ));
    };
    if depth > 8 {
        return Err(error(
            x,
            n,
            "the units are defined through each other in a cycle".into(),
        ));
    }
    if i.part("SI_UNIT").is_some() {
        return Ok(1.0);
    }
    if let Some(c) = i.part("CONVERSION_BASED_UNIT") {
        if let Some(f) = conversion(x, &c.params, depth, |u, d| angle_unit(x, u, d))? {
            return Ok(f);
        }
        let name = c.params.first().and_then(Value::as_str).unwrap_or("");
        if name.eq_ignore_ascii_case("DEGREE") || name.eq_ignore_ascii_case("DEGREES") {
            return Ok(core::f64::consts::PI / 180.0);
        }
    }
    Ok(1.0)
}

/// The smallest gap, mm, at a vertex two edges share that is always taken as closed: writers
/// that state no tolerance round their vertices to a fraction of a micrometre (OCCT's ShapeFix
/// closes up to a micrometre; Parasolid models to 1e-5 m).
const TOPOLOGICAL_GAP: f64 = 1e-3;

/// The file's largest UNCERTAINTY_MEASURE_WITH_UNIT of a length, in its own unit (0 when it
/// states none).
pub(crate) fn uncertainty(x: &Exchange) -> f64 {
    x.instances
        .values()
        .filter_map(|i| i.part("UNCERTAINTY_MEASURE_WITH_UNIT"))
        .filter_map(|u| match u.params.first() {
            Some(Value::Typed(name, v)) if name == "LENGTH_MEASURE" => v.as_f64(),
            Some(Value::Typed(_, _)) => None,
            Some(v) => v.as_f64(),
            None => None,
        })
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold(0.0, f64::max)
}

/// How far, mm, the geometry may stray from the topology (edges from their shared vertex,
/// edge curves from the face's surface): the stated uncertainty `stated` (file units) at
/// `scale` mm per unit, but at least [`TOPOLOGICAL_GAP`] and at most a tenth of a millimetre.
pub(crate) fn tolerance(stated: f64, scale: f64) -> f64 {
    let t = stated * scale;
    if t.is_finite() {
        t.clamp(TOPOLOGICAL_GAP, 0.1)
    } else {
        TOPOLOGICAL_GAP
    }
}
