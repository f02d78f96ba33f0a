//! Size checks of features of size (a hole, pin or sphere with its drawn limits), read as ASME
//! Y14.5's Rule #1 envelope: the actual mating envelope (the largest cylinder or sphere
//! inscribed in a hole, the smallest circumscribed about a pin) may not pass the maximum
//! material limit, and the actual minimum material envelope (its counterpart from the
//! material side) not the least material limit. The second is the conservative side of the
//! two-point sizes it bounds: every two-point size of a hole's section lies within its minimum
//! material envelope. The least-squares size (ISO 14405 GG) is reported beside them.

use super::nominal::Nominal;
use super::spec::SizeSpec;
use crate::elements::{fit, ElementKind, FitMethod};
use crate::error::{Error, Result};
use localize::{Measurement, Status};
use nalgebra::Vector3;
use surfaces::Model;

/// The result of one size check.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct SizeResult {
    /// The check's id.
    pub id: String,
    /// The drawn size (diameter), and its limits nominal − minus and nominal + plus.
    pub nominal: f64,
    /// The lower limit.
    pub lower: f64,
    /// The upper limit.
    pub upper: f64,
    /// The actual mating envelope's diameter.
    pub mating: f64,
    /// The actual minimum material envelope's diameter.
    pub minimum_material: f64,
    /// The least-squares diameter.
    pub least_squares: f64,
    /// Both envelopes within their limits (and every fit converged).
    pub pass: bool,
    /// Why it failed, when it did.
    pub note: Option<String>,
}

/// The diameter of the element `kind` fitted to `q` by `method`, and whether the fit converged.
fn diameter(
    kind: ElementKind,
    q: &[Vector3<f64>],
    method: FitMethod,
    what: &str,
) -> Result<(f64, bool)> {
    let f = fit(kind, q, method).map_err(|e| Error::gdt_because(what, e))?;
    let r = match kind {
        ElementKind::Sphere => f.element.as_sphere().map(|(_, r)| r),
        _ => f.element.as_cylinder().map(|(_, _, r)| r),
    }
    .ok_or_else(Error::wrong_element)?;
    Ok((
        2.0 * r,
        f.status.is_converged() || f.status == Status::Degenerate,
    ))
}

/// Checks the size of `s` on its points (machine frame: sizes need no datum frame).
pub(super) fn check(
    model: &Model,
    measurements: &[Measurement],
    s: &SizeSpec,
) -> Result<SizeResult> {
    let what = format!("size {}", s.id);
    let face = model.face(
        s.faces
            .first()
            .ok_or_else(|| Error::gdt(&what, "no faces"))?,
    )?;
    let (kind, internal) = match Nominal::of(face) {
        Nominal::Axis { internal, .. } => (ElementKind::Cylinder, internal),
        Nominal::Point { internal, .. } => (ElementKind::Sphere, internal),
        n => {
            return Err(Error::gdt(
                &what,
                format!(
                    "a size check applies to a hole, pin or sphere; face {} is a {}",
                    face.id(),
                    n.kind()
                ),
            ))
        }
    };
    let q: Vec<Vector3<f64>> = measurements
        .iter()
        .filter(|m| s.faces.contains(&m.face))
        .map(|m| m.point)
        .collect();
    let (inscribed, a) = diameter(kind, &q, FitMethod::Inscribed, &what)?;
    let (circumscribed, b) = diameter(kind, &q, FitMethod::Circumscribed, &what)?;
    let (least_squares, c) = diameter(kind, &q, FitMethod::LeastSquares, &what)?;
    let (mating, minimum_material) = if internal {
        (inscribed, circumscribed)
    } else {
        (circumscribed, inscribed)
    };
    let (lower, upper) = (s.size.nominal - s.size.minus, s.size.nominal + s.size.plus);
    // A hole's maximum material limit is its lower one, a pin's its upper. The limits are
    // inclusive, to the fits' rounding (1e-9 of the size: a feature made at its limit is in).
    let slack = 1e-9 * s.size.nominal.abs().max(1.0);
    let (mating_ok, minimum_ok) = if internal {
        (mating >= lower - slack, minimum_material <= upper + slack)
    } else {
        (mating <= upper + slack, minimum_material >= lower - slack)
    };
    let note = if !(a && b && c) {
        Some("an envelope fit did not converge".to_string())
    } else if !mating_ok {
        Some(format!(
            "the mating envelope ⌀{} passes the maximum material limit",
            surfaces::limits::short(mating)
        ))
    } else if !minimum_ok {
        Some(format!(
            "the minimum material envelope ⌀{} passes the least material limit",
            surfaces::limits::short(minimum_material)
        ))
    } else {
        None
    };
    Ok(SizeResult {
        id: s.id.clone(),
        nominal: s.size.nominal,
        lower,
        upper,
        mating,
        minimum_material,
        least_squares,
        pass: note.is_none(),
        note,
    })
}
