//! Cutter-location (CL) data as CSV: a header with `x,y,z` and optionally `i,j,k` (the tool
//! axis); `#` comments. Points are mapped by g, axes rotated by R.

use super::{ToolpathError, ToolpathOptions};
use lie::SE3;
use nalgebra::Vector3;

/// The CL file in the machine frame.
pub fn transform_cl(
    text: &str,
    pose: &SE3<f64>,
    options: &ToolpathOptions,
) -> Result<String, ToolpathError> {
    options.validate().map_err(|e| ToolpathError {
        line: 0,
        message: e.to_string(),
    })?;
    let mut out = String::new();
    let mut header: Option<Vec<String>> = None;
    let d = options.decimals;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            out.push_str(raw);
            out.push('\n');
            continue;
        }
        let Some(h) = &header else {
            let cols: Vec<String> = t
                .split(',')
                .map(|c| c.trim().to_ascii_lowercase())
                .collect();
            let ok = cols.len() >= 3 && cols[..3] == ["x", "y", "z"];
            let axis = cols.len() == 3 || (cols.len() == 6 && cols[3..] == ["i", "j", "k"]);
            if !(ok && axis) {
                return Err(ToolpathError {
                    line,
                    message: format!("CL header '{t}': expected x,y,z or x,y,z,i,j,k"),
                });
            }
            out.push_str(raw);
            out.push('\n');
            header = Some(cols);
            continue;
        };
        let vals: Vec<f64> = t
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| ToolpathError {
                line,
                message: format!("'{t}' is not a row of numbers"),
            })?;
        if vals.len() != h.len() || vals.iter().any(|v| !v.is_finite()) {
            return Err(ToolpathError {
                line,
                message: format!("expected {} finite numbers", h.len()),
            });
        }
        let p = pose.act_point(&Vector3::new(vals[0], vals[1], vals[2]));
        let mut fields = vec![
            format!("{:.d$}", p.x),
            format!("{:.d$}", p.y),
            format!("{:.d$}", p.z),
        ];
        if vals.len() == 6 {
            let axis = Vector3::new(vals[3], vals[4], vals[5]);
            if !(axis.norm() > 1e-9) {
                return Err(ToolpathError {
                    line,
                    message: "the tool axis (i, j, k) is zero: give its direction".into(),
                });
            }
            let a = pose.rotation().act(&axis);
            fields.extend([
                format!("{:.6}", a.x),
                format!("{:.6}", a.y),
                format!("{:.6}", a.z),
            ]);
        }
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    Ok(out)
}
