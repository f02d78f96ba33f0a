//! The points CSV of `cas`: a header naming the columns `x,y,z,face` and optionally `weight`
//! (any order, case-insensitive), then one row per measured point in the machine frame. Read
//! through [`Table`] (byte-order mark, CRLF, quotes, comments and spaces forgiven); a bad value is
//! an error naming the line, the column and what is expected. The columns that `cas probe-plan`
//! writes besides (`nx,ny,nz` and `start_x,start_y,start_z`) are read past; any other column
//! name is an error, so that a misspelled `weight` is not silently dropped. For `cas localize`
//! ([`parse_scan_points`]) the `face` column may be absent or empty: those points are unlabelled.

use super::error::{check_coordinate, InputError};
use super::table::{separator_hint, show, Table};
use localize::Measurement;
use nalgebra::Vector3;

/// Parses a points CSV; `file` names it in errors. Every point must name its face.
pub fn parse_points(text: &str, file: &str) -> Result<Vec<Measurement>, InputError> {
    read_points(text, file, false)
}

/// Parses a points CSV whose `face` column may be missing or empty in places: such points are
/// unlabelled (an empty `face`), assigned to their nearest face by `cas localize`.
pub fn parse_scan_points(text: &str, file: &str) -> Result<Vec<Measurement>, InputError> {
    read_points(text, file, true)
}

fn read_points(text: &str, file: &str, unlabelled: bool) -> Result<Vec<Measurement>, InputError> {
    let table = Table::read(text, file)?;
    let find = |name: &str| table.column(name);
    let iface = find("face");
    let (Some(ix), Some(iy), Some(iz), true) = (
        find("x"),
        find("y"),
        find("z"),
        iface.is_some() || unlabelled,
    ) else {
        return Err(InputError::new(
            file,
            table.header_line,
            format!(
                "the header must name the columns x,y,z,face (and optionally weight); got '{}'{}",
                show(&table.header.join(",")),
                separator_hint(&table.header.join(","))
            ),
        ));
    };
    let iw = find("weight");
    table.check_columns(file, &["x", "y", "z", "face", "weight"])?;
    let mut out = Vec::with_capacity(table.rows.len());
    let mut lines = Vec::with_capacity(table.rows.len());
    for (line, cells) in &table.rows {
        let line = *line;
        let point = coordinates(cells, [ix, iy, iz], file, line)?;
        let face = iface.map(|k| cells[k].clone()).unwrap_or_default();
        if face.is_empty() && !unlabelled {
            return Err(InputError::new(
                file,
                line,
                format!(
                    "column {} (face) is empty; only cas localize takes points without a face (it assigns each to its nearest face)",
                    iface.map_or(0, |k| k + 1)
                ),
            ));
        }
        let weight = match iw {
            Some(k) => {
                let w = number(cells, k, "weight", file, line)?;
                if !(w > 0.0 && w <= localize::MAX_WEIGHT) {
                    return Err(InputError::new(
                        file,
                        line,
                        format!(
                            "column {} (weight): {} must be positive and at most {:e} (weights are relative)",
                            k + 1,
                            surfaces::limits::short(w),
                            localize::MAX_WEIGHT
                        ),
                    ));
                }
                w
            }
            None => 1.0,
        };
        out.push(Measurement::new(point, face).with_weight(weight));
        lines.push(line);
    }
    // Weights are relative: a ratio beyond the conditioning limit loses the lighter points in
    // the rounding of the normal equations (a wrong pose, not an error, if let through).
    let by_weight = |a: &usize, b: &usize| out[*a].weight.total_cmp(&out[*b].weight);
    if let (Some(h), Some(l)) = (
        (0..out.len()).max_by(by_weight),
        (0..out.len()).min_by(by_weight),
    ) {
        if out[h].weight > localize::MAX_WEIGHT * out[l].weight {
            return Err(InputError::new(
                file,
                lines[l],
                format!(
                    "weight {} is {} times lighter than the weight {} on line {}; beyond {:e} the lighter points are lost in rounding: rescale the weights or drop the lighter points",
                    surfaces::limits::short(out[l].weight),
                    surfaces::limits::short(out[h].weight / out[l].weight),
                    surfaces::limits::short(out[h].weight),
                    lines[h],
                    localize::MAX_WEIGHT
                ),
            ));
        }
    }
    Ok(out)
}

/// The finite number in column `k` (named `name` in errors) of a row at `line`.
pub(crate) fn number(
    cells: &[String],
    k: usize,
    name: &str,
    file: &str,
    line: usize,
) -> Result<f64, InputError> {
    let at = |m: String| InputError::new(file, line, format!("column {} ({name}): {m}", k + 1));
    let v: f64 = cells[k]
        .parse()
        .map_err(|_| at(format!("'{}' is not a number", show(&cells[k]))))?;
    if !v.is_finite() {
        return Err(at(format!("{v}: coordinates and weights must be finite")));
    }
    Ok(v)
}

/// The point in columns (x, y, z) of a row, each a number within the machine range.
pub(crate) fn coordinates(
    cells: &[String],
    columns: [usize; 3],
    file: &str,
    line: usize,
) -> Result<Vector3<f64>, InputError> {
    let mut point = Vector3::zeros();
    for (axis, (k, name)) in columns.into_iter().zip(["x", "y", "z"]).enumerate() {
        let v = number(cells, k, name, file, line)?;
        check_coordinate(v)
            .map_err(|m| InputError::new(file, line, format!("column {} ({name}): {m}", k + 1)))?;
        point[axis] = v;
    }
    Ok(point)
}
