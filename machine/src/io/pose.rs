//! Pose JSON: any JSON object with a `transform` field, the 4×4 homogeneous matrix (rows) of
//! the pose y = R x + p, read through `lie`'s validating `Deserialize` for [`SE3`] (a rotation
//! block orthonormal within 1e-6, a last row (0, 0, 0, 1)); the output of `cas localize --json`
//! is such an object.

use super::error::{check_coordinate, err, InputError};
use super::table::strip_bom;
use lie::SE3;
use serde::Deserialize;
use serde_json::Value;

/// The one field of a pose file that is read; the others are the rest of a result.
#[derive(Deserialize)]
struct PoseDoc {
    transform: SE3<f64>,
}

/// Reads the `transform` field of a pose JSON (see the module docs).
pub fn parse_pose(text: &str, file: &str) -> Result<SE3<f64>, InputError> {
    let v: Value = serde_json::from_str(strip_bom(text))
        .map_err(|e| err(file, e.line(), format!("invalid JSON: {e}")))?;
    if v.get("transform").is_none() {
        return Err(err(file, 0, "no 'transform' field (a 4×4 matrix of rows)"));
    }
    let doc: PoseDoc = serde_path_to_error::deserialize(&v).map_err(|e| {
        err(
            file,
            0,
            format!(
                "'{}': {} (a 4×4 matrix of rows of finite numbers, a rigid motion)",
                e.path(),
                e.inner()
            ),
        )
    })?;
    for (i, x) in doc.transform.translation().iter().enumerate() {
        check_coordinate(*x).map_err(|e| err(file, 0, format!("'transform'[{i}][3]: {e}")))?;
    }
    Ok(doc.transform)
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
