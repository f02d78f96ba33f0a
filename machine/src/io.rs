//! The file formats of the `cas` command line.
//!
//! - Points CSV: a header with the columns `x,y,z,face` and optionally `weight` (any order,
//!   case-insensitive); lines starting with `#` and blank lines are ignored. Coordinates are in the
//!   machine frame.
//! - Pose JSON: any JSON object with a `transform` field, the 4×4 homogeneous matrix (rows) of the
//!   pose y = R x + p (the output of `cas localize --json` is such an object).

use lie::SE3;
use localize::Measurement;
use nalgebra::{Matrix4, Vector3};
use serde_json::Value;

/// A problem with an input file: which file, which line (1-based, 0 for the whole file), what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", if *.line > 0 { format!(":{}", .line) } else { String::new() })]
#[non_exhaustive]
pub struct InputError {
    /// The file name as given.
    pub file: String,
    /// The line number (1-based), or 0.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

fn err(file: &str, line: usize, message: impl Into<String>) -> InputError {
    InputError {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Parses a points CSV (see the module docs); `file` names it in errors.
pub fn parse_points(text: &str, file: &str) -> Result<Vec<Measurement>, InputError> {
    let mut header: Option<(usize, usize, usize, usize, Option<usize>, usize)> = None;
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let Some((ix, iy, iz, iface, iw, ncols)) = header else {
            let find = |name: &str| cells.iter().position(|c| c.eq_ignore_ascii_case(name));
            let (Some(x), Some(y), Some(z), Some(f)) =
                (find("x"), find("y"), find("z"), find("face"))
            else {
                return Err(err(file, line, format!("the header must name the columns x,y,z,face (and optionally weight); got '{l}'")));
            };
            header = Some((x, y, z, f, find("weight"), cells.len()));
            continue;
        };
        if cells.len() != ncols {
            return Err(err(
                file,
                line,
                format!(
                    "expected {ncols} comma-separated values as in the header, got {}",
                    cells.len()
                ),
            ));
        }
        let num = |k: usize, name: &str| -> Result<f64, InputError> {
            let v: f64 = cells[k]
                .parse()
                .map_err(|_| err(file, line, format!("{name} '{}' is not a number", cells[k])))?;
            if !v.is_finite() {
                return Err(err(
                    file,
                    line,
                    format!("{name} is {v}; coordinates and weights must be finite"),
                ));
            }
            Ok(v)
        };
        let point = Vector3::new(num(ix, "x")?, num(iy, "y")?, num(iz, "z")?);
        let face = cells[iface].to_string();
        if face.is_empty() {
            return Err(err(file, line, "the face column is empty"));
        }
        let weight = match iw {
            Some(k) => {
                let w = num(k, "weight")?;
                if w <= 0.0 {
                    return Err(err(file, line, format!("weight {w} must be positive")));
                }
                w
            }
            None => 1.0,
        };
        out.push(Measurement::new(point, face).with_weight(weight));
    }
    if header.is_none() {
        return Err(err(
            file,
            0,
            "no header line x,y,z,face found (the file is empty or all comments)",
        ));
    }
    Ok(out)
}

/// Reads the `transform` field of a pose JSON (see the module docs).
pub fn parse_pose(text: &str, file: &str) -> Result<SE3<f64>, InputError> {
    let v: Value = serde_json::from_str(text)
        .map_err(|e| err(file, e.line(), format!("invalid JSON: {e}")))?;
    let t = v
        .get("transform")
        .ok_or_else(|| err(file, 0, "no 'transform' field (a 4×4 matrix of rows)"))?;
    let rows = t
        .as_array()
        .filter(|r| r.len() == 4)
        .ok_or_else(|| err(file, 0, "'transform' must be an array of 4 rows"))?;
    let mut m = Matrix4::zeros();
    for (i, r) in rows.iter().enumerate() {
        let r = r
            .as_array()
            .filter(|r| r.len() == 4)
            .ok_or_else(|| err(file, 0, format!("'transform' row {i} must have 4 numbers")))?;
        for (j, x) in r.iter().enumerate() {
            m[(i, j)] = x.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                err(
                    file,
                    0,
                    format!("'transform'[{i}][{j}] is not a finite number"),
                )
            })?;
        }
    }
    SE3::try_from_homogeneous(&m, 1e-6)
        .map_err(|e| err(file, 0, format!("'transform' is not a rigid motion: {e}")))
}

/// The 4×4 rows of a pose, for JSON output.
pub fn pose_json(g: &SE3<f64>) -> Value {
    let m = g.to_homogeneous();
    Value::Array(
        (0..4)
            .map(|i| Value::Array((0..4).map(|j| serde_json::json!(m[(i, j)])).collect()))
            .collect(),
    )
}
