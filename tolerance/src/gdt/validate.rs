//! The checks of a specification against the model and the points before anything is
//! fitted: faces that exist and are measured, tolerances, modifiers on features of size,
//! datums that are defined and referenced once.

use super::nominal::Nominal;
use super::spec::{Characteristic, DatumRef, Modifier, Size, Spec};
use crate::error::{Error, Result};
use localize::Measurement;
use surfaces::Model;

/// A feature of size's limits: a positive nominal diameter, deviations ≥ 0 (the limits are
/// nominal + plus and nominal − minus), a lower limit above zero, all finite.
fn check_size(s: &Size, what: &str) -> Result<()> {
    let ok = s.nominal.is_finite()
        && s.plus.is_finite()
        && s.minus.is_finite()
        && s.nominal > 0.0
        && s.plus >= 0.0
        && s.minus >= 0.0
        && s.nominal - s.minus > 0.0;
    if ok {
        return Ok(());
    }
    Err(Error::gdt(
        what,
        format!(
            "the size limits (nominal {}, plus {}, minus {}) are not limits of a diameter: the nominal must be positive, plus and minus ≥ 0 (the limits are nominal + plus and nominal − minus), and the lower limit above 0",
            surfaces::limits::short(s.nominal),
            surfaces::limits::short(s.plus),
            surfaces::limits::short(s.minus)
        ),
    ))
}

pub(crate) fn validate(model: &Model, measurements: &[Measurement], spec: &Spec) -> Result<()> {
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
        if let Some(s) = &d.size {
            check_size(s, &format!("datum {l}"))?;
        }
    }
    for s in &spec.sizes {
        let what = format!("size {}", s.id);
        check_faces(&s.faces, &what)?;
        check_size(&s.size, &what)?;
    }
    if spec.controls.is_empty() && spec.sizes.is_empty() {
        return Err(Error::gdt(
            "the specification",
            "has no controls: give at least one in \"controls\": [{\"id\": …, \"characteristic\": …, \"faces\": […], \"tolerance\": …}]",
        ));
    }

    for c in &spec.controls {
        let what = format!("control {} ({})", c.id, c.characteristic.as_str());
        check_faces(&c.faces, &what)?;
        if !(c.tolerance.is_finite() && c.tolerance >= 0.0) {
            return Err(Error::gdt(
                &what,
                format!(
                    "the tolerance {} must be a number ≥ 0",
                    surfaces::limits::short(c.tolerance)
                ),
            ));
        }
        if let Some(s) = &c.size {
            check_size(s, &what)?;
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
                | Characteristic::Coaxiality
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
            }
        }
    }
    Ok(())
}
