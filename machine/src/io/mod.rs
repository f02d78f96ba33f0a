//! The file formats of the `cas` command line.
//!
//! - Points CSV ([`parse_points`]): a header with the columns `x,y,z,face` and optionally
//!   `weight` (any order, case-insensitive); coordinates in the machine frame. Read by the `csv`
//!   crate ([`table::Table`]): a byte-order mark, CRLF, quoted fields, `#` comment lines, blank
//!   lines and spaces around fields are accepted; anything else is an error naming the line and
//!   the column.
//! - Points without faces ([`parse_cloud`], for `cas fit`): the same CSV with `face`
//!   optional, or plain XYZ text (the NIST ATS `.ds` files).
//! - Pose JSON ([`parse_pose`]): any JSON object with a `transform` field, the 4×4 homogeneous
//!   matrix (rows) of the pose y = R x + p (the output of `cas localize --json` is such an
//!   object).
//!
//! Coordinates beyond [`MAX_COORDINATE`] in magnitude are refused: no machine measures there, and
//! such values only come from corrupted files.

pub mod cloud;
pub mod ply;
mod points;
pub mod step;
pub mod table;

pub use cloud::parse_cloud;
pub use ply::{parse_ply, write_ply};
pub use points::{parse_points, parse_scan_points};

use lie::SE3;
use nalgebra::Matrix4;
use serde_json::Value;

/// The largest coordinate accepted from a file, in model units (10⁹: a kilometre in mm, beyond
/// every machine tool and CMM).
pub const MAX_COORDINATE: f64 = 1e9;

/// A coordinate within ±[`MAX_COORDINATE`], or the reason it is not.
pub fn check_coordinate(v: f64) -> Result<f64, String> {
    if v.abs() <= MAX_COORDINATE {
        Ok(v)
    } else {
        Err(format!(
            "{v} is beyond any machine's range (|coordinate| ≤ {MAX_COORDINATE:e} model units); the file is corrupted or in other units"
        ))
    }
}

/// A problem with an input file: which file, which line (1-based, 0 for the whole file), what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", if *.line > 0 { format!(":{}", .line) } else { String::new() })]
#[non_exhaustive]
pub struct InputError {
    /// The file name as given.
    pub file: String,
    /// The line number (1-based), or 0.
    pub line: usize,
    /// What is wrong (with the column when it is one value).
    pub message: String,
}

impl InputError {
    /// An error of `file` at `line` (0: the whole file).
    pub fn new(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }
}

fn err(file: &str, line: usize, message: impl Into<String>) -> InputError {
    InputError::new(file, line, message)
}

/// Reads the `transform` field of a pose JSON (see the module docs).
pub fn parse_pose(text: &str, file: &str) -> Result<SE3<f64>, InputError> {
    let v: Value = serde_json::from_str(table::strip_bom(text))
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
            if j == 3 {
                check_coordinate(m[(i, j)])
                    .map_err(|e| err(file, 0, format!("'transform'[{i}][3]: {e}")))?;
            }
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
