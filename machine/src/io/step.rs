//! STEP models for `--model PART.step` (or `.stp`): the file read by [`surfaces::step`], and the
//! optional sidecar `PART.step.json` beside it with what a plain STEP file does not hold, the
//! faces' roles, tolerances and allowances:
//!
//! ```json
//! {"faces": {"f217": {"role": "finished", "tolerance": 0.02}, "bore": {"allowance": 0.5}}}
//! ```
//!
//! Unknown fields and unknown face ids are errors (naming them and the file), never ignored.

use super::error::InputError;
use serde::Deserialize;
use std::collections::BTreeMap;
use surfaces::step::{import, parse, ImportOptions, Imported};
use surfaces::{Model, Role};

/// Whether a `--model` argument names a STEP file (by its extension).
pub fn is_step(path: &str) -> bool {
    let l = path.to_ascii_lowercase();
    l.ends_with(".step") || l.ends_with(".stp")
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    faces: BTreeMap<String, FaceExtra>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FaceExtra {
    role: Option<String>,
    tolerance: Option<f64>,
    allowance: Option<f64>,
}

/// Reads a STEP file (`bytes`, named `path` in errors) into a model, with the sidecar text
/// `sidecar` (named `sidecar_path`) applied when given.
pub fn read_step(
    bytes: &[u8],
    path: &str,
    sidecar: Option<(&str, &str)>,
    options: &ImportOptions,
) -> Result<Imported, InputError> {
    // Part 21 files are ISO 8859-1 or UTF-8; the geometry is ASCII either way.
    let text = String::from_utf8_lossy(bytes);
    let x = parse(&text).map_err(|e| {
        let at = e
            .instance
            .map_or(String::new(), |n| format!("instance #{n}: "));
        InputError::new(
            path,
            e.line,
            format!("column {}: {at}{}", e.column, e.message),
        )
    })?;
    let name = std::path::Path::new(path)
        .file_stem()
        .map_or("part".into(), |s| s.to_string_lossy().into_owned());
    let mut imported = import(&x, &name, options).map_err(|e| {
        let line = e.instance.as_ref().map_or(0, |i| i.2);
        // The line is in the location prefix already.
        let mut e2 = e.clone();
        if let Some((n, t, _)) = &e.instance {
            e2.message = format!("#{n} ({t}): {}", e.message);
            e2.instance = None;
        }
        let hint = if e.message.contains("not supported") && !options.skip_unsupported {
            format!("; --skip-unsupported reads the model without it (and `cas model import {path} --skip-unsupported` lists the skipped faces and writes the model of the others)")
        } else {
            String::new()
        };
        InputError::new(path, line, format!("{e2}{hint}"))
    })?;
    if let Some((side_path, text)) = sidecar {
        imported.model = apply_sidecar(&imported.model, text, side_path)?;
    }
    Ok(imported)
}

/// The model with the sidecar's roles, tolerances and allowances.
pub fn apply_sidecar(model: &Model, text: &str, file: &str) -> Result<Model, InputError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let side: Sidecar = serde::Deserialize::deserialize(de)
        .map_err(|e: serde_json::Error| InputError::new(file, e.line(), format!("{e}")))?;
    let mut faces = model.faces().to_vec();
    for (id, extra) in &side.faces {
        let Some(k) = model.face_index(id) else {
            return Err(InputError::new(
                file,
                0,
                format!(
                    "faces.{id}: the STEP model has no face '{id}' (its faces: {})",
                    model
                        .faces()
                        .iter()
                        .map(|f| f.id())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        let mut f = faces[k].clone();
        if let Some(r) = &extra.role {
            f = f.with_role(match r.as_str() {
                "finished" => Role::Finished,
                "unfinished" => Role::Unfinished,
                other => {
                    return Err(InputError::new(
                        file,
                        0,
                        format!(
                            "faces.{id}.role: '{other}' is not a role: use finished or unfinished"
                        ),
                    ))
                }
            });
        }
        if let Some(t) = extra.tolerance {
            f = f
                .with_tolerance(t)
                .map_err(|e| InputError::new(file, 0, format!("faces.{id}.tolerance: {e}")))?;
        }
        if let Some(a) = extra.allowance {
            f = f
                .with_allowance(a)
                .map_err(|e| InputError::new(file, 0, format!("faces.{id}.allowance: {e}")))?;
        }
        faces[k] = f;
    }
    Model::new(model.name(), model.units(), faces)
        .map_err(|e| InputError::new(file, 0, e.to_string()))
}

/// The file's PMI, refused when it is not valid AP242 (a reference to an instance the file
/// does not define, aspects or datum references containing themselves, an unknown modifier):
/// the error names the first problems by line and instance.
pub fn valid_pmi<'a>(
    file: &str,
    pmi: &'a surfaces::step::Pmi,
) -> Result<&'a surfaces::step::Pmi, InputError> {
    let Some(first) = pmi.invalid.first() else {
        return Ok(pmi);
    };
    let more = match pmi.invalid.len() {
        1 => String::new(),
        n => format!(
            "; and {} more: {}",
            n - 1,
            pmi.invalid[1..]
                .iter()
                .take(4)
                .map(|u| format!("line {}, #{}", u.line, u.instance))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Err(InputError::new(
        file,
        first.line,
        format!(
            "#{} ({}): {}: the file's PMI is not valid AP242{more}; fix the file (or export it again)",
            first.instance, first.entity, first.reason
        ),
    ))
}
