//! The files `cas` reads, by path: models (model JSON, STEP with its sidecar, or a catalog
//! name), points (CSV, XYZ, PLY), poses and GD&T specifications; every error names the file.

use super::error::InputError;
use super::{parse_cloud, parse_ply, parse_points, parse_pose, parse_scan_points, parse_spec};
use lie::SE3;
use localize::Measurement;
use surfaces::step::ImportOptions;
use surfaces::{catalog, Model};
use tolerance::gdt::Spec;

/// The format of a points file (`--format` of `cas`): `csv` (`x,y,z[,face][,weight]`), `xyz` (plain text, 3 or 6
/// numbers per line), `ply` (ASCII or binary); by default from the extension (.ply; .xyz, .asc,
/// .txt, .pts, .ds; anything else CSV).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[non_exhaustive]
pub enum PointFormat {
    /// CSV with a header.
    Csv,
    /// Plain XYZ / ASC text.
    Xyz,
    /// PLY.
    Ply,
}

impl PointFormat {
    /// The format of `path`: `given`, else from its extension.
    pub fn of(path: &str, given: Option<PointFormat>) -> PointFormat {
        given.unwrap_or_else(|| {
            let ext = std::path::Path::new(path)
                .extension()
                .and_then(|e| e.to_str())
                .map(|e| e.to_ascii_lowercase())
                .unwrap_or_default();
            match ext.as_str() {
                "ply" => PointFormat::Ply,
                "xyz" | "asc" | "txt" | "pts" | "ds" => PointFormat::Xyz,
                _ => PointFormat::Csv,
            }
        })
    }
}

fn cannot_read(path: &str, e: std::io::Error) -> InputError {
    InputError::new(path, 0, format!("cannot read: {e}"))
}

/// The text of a file.
pub fn read_file(path: &str) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| cannot_read(path, e))
}

/// A model file (model JSON, or STEP by its extension `.step`/`.stp` with the sidecar
/// `PART.step.json` when present), or the name of a catalog model when no such file exists;
/// a STEP file read with `options` (`--solid`, `--skip-unsupported`: the skipped faces are
/// listed on stderr).
pub fn load_model(arg: &str, options: &ImportOptions) -> Result<Model, InputError> {
    let step = super::step::is_step(arg);
    let lower = arg.to_ascii_lowercase();
    if [".stl", ".obj", ".off", ".3mf"]
        .iter()
        .any(|e| lower.ends_with(e))
    {
        return Err(InputError::new(
            arg,
            0,
            "a mesh is not CAD input here: the localization works on exact surfaces. Export the part as STEP (AP203, AP214 or AP242) from the CAD system, or give a model JSON",
        ));
    }
    if let (Some(sel), false) = (&options.solid, step) {
        return Err(InputError::new(
            arg,
            0,
            format!("--solid {sel} picks solids of a STEP file, and this model is not one: leave --solid out"),
        ));
    }
    if !std::path::Path::new(arg).exists() && catalog::NAMES.contains(&arg) {
        return Model::catalog(arg).map_err(|e| InputError::new(arg, 0, e.to_string()));
    }
    if step {
        let imported = load_step(arg, options)?;
        for k in &imported.skipped {
            eprintln!("cas: skipped: {k}");
        }
        for w in &imported.warnings {
            eprintln!("cas: warning: {arg}: {w}");
        }
        return Ok(imported.model);
    }
    Model::from_json_str(&read_file(arg)?).map_err(|e| InputError::new(arg, 0, e.to_string()))
}

/// The import options of `--solid` and `--skip-unsupported`.
pub fn import_options(solid: Option<&str>, skip_unsupported: bool) -> ImportOptions {
    let mut o = ImportOptions::default();
    if let Some(s) = solid {
        o = o.solid(s);
    }
    if skip_unsupported {
        o = o.skipping_unsupported();
    }
    o
}

/// A STEP file and its sidecar `PART.step.json` when present.
pub fn load_step(
    path: &str,
    options: &ImportOptions,
) -> Result<surfaces::step::Imported, InputError> {
    let bytes = std::fs::read(path).map_err(|e| cannot_read(path, e))?;
    let side_path = format!("{path}.json");
    let side = std::path::Path::new(&side_path)
        .exists()
        .then(|| read_file(&side_path))
        .transpose()?;
    super::step::read_step(
        &bytes,
        path,
        side.as_deref().map(|t| (side_path.as_str(), t)),
        options,
    )
}

/// A points CSV with a face per point (refused before reading when its points would not fit
/// in memory: [`super::budget`]).
pub fn load_points(path: &str) -> Result<Vec<Measurement>, InputError> {
    super::budget::check_points_file(path)?;
    parse_points(&read_file(path)?, path)
}

/// Points that may omit their face (`cas localize`): a CSV (faces optional; numbers only
/// without a header: no faces), or a scan in XYZ or PLY (no faces).
pub fn load_scan_points(
    path: &str,
    format: Option<PointFormat>,
) -> Result<Vec<Measurement>, InputError> {
    let unlabelled = |pts: Vec<nalgebra::Vector3<f64>>| {
        pts.into_iter()
            .map(|p| Measurement::new(p, String::new()))
            .collect()
    };
    super::budget::check_points_file(path)?;
    Ok(match PointFormat::of(path, format) {
        PointFormat::Csv => {
            let text = read_file(path)?;
            // Numbers only (x,y,z per line, no header, as scanners export it): unlabelled
            // points, read as XYZ text.
            if super::cloud::has_header(&text) {
                parse_scan_points(&text, path)?
            } else {
                unlabelled(parse_cloud(&text, path, None)?)
            }
        }
        PointFormat::Xyz => {
            let text = read_file(path)?;
            if super::cloud::has_face_column(&text) {
                return Err(InputError::new(
                    path,
                    1,
                    "--format xyz reads coordinates only, and this CSV labels its points with a face column: leave out --format xyz so each point is homed to its own face",
                ));
            }
            unlabelled(parse_cloud(&text, path, None)?)
        }
        PointFormat::Ply => {
            let bytes = std::fs::read(path).map_err(|e| cannot_read(path, e))?;
            unlabelled(parse_ply(&bytes, path)?)
        }
    })
}

/// A pose JSON (a `transform` field).
pub fn load_pose(path: &str) -> Result<SE3<f64>, InputError> {
    parse_pose(&read_file(path)?, path)
}

/// A GD&T specification file.
pub fn read_spec(path: &str) -> Result<Spec, InputError> {
    parse_spec(&read_file(path)?, path, false)
}
