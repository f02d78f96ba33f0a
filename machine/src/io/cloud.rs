//! Points without faces, as `cas fit` takes them: either
//!
//! - a CSV whose header names the columns `x,y,z` (any order, case-insensitive), optionally
//!   `face` (then `--face` selects the rows of one face) and the probe-plan columns
//!   `nx,ny,nz,start_x,start_y,start_z` (read past); a `weight` column is refused — the element
//!   fits weigh every point alike, and a weight silently ignored would be a weight lost; or
//! - plain XYZ/ASC text: three numbers per line (or six: x y z and a probe direction I J K,
//!   checked and not used yet) separated by spaces, tabs or commas, `#` comments
//!   and blank lines skipped, and optionally a first line holding only the count of points (the
//!   NIST ATS `.ds` files), which must then equal the count.
//!
//! A file is CSV when its first line that is not blank or a comment has a field that is not a
//! number (a header).

use super::error::{check_coordinate, InputError};
use super::points::coordinates;
use super::table::{separator_hint, show, strip_bom, Table};
use nalgebra::Vector3;

/// Whether `line` is a CSV header: one of its fields is not a number (`nan` and `inf` are
/// numbers here, so that such data is refused as not finite rather than read as a header).
fn is_header(line: &str) -> bool {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .any(|t| t.parse::<f64>().is_err())
}

/// Whether the text starts with a header (its first line that is not blank or a comment has a
/// field that is not a number); a CSV without one is numbers only, read as XYZ text.
pub fn has_header(text: &str) -> bool {
    strip_bom(text)
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(is_header)
}

/// Whether the text is a CSV whose header names a `face` column (labelled points).
pub fn has_face_column(text: &str) -> bool {
    strip_bom(text)
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(|l| {
            is_header(l)
                && l.split(|c: char| c == ',' || c.is_whitespace())
                    .any(|t| t.trim().eq_ignore_ascii_case("face"))
        })
}

/// Parses points without faces; `file` names it in errors; `face` keeps only that face's rows
/// (the file must then have a face column).
pub fn parse_cloud(
    text: &str,
    file: &str,
    face: Option<&str>,
) -> Result<Vec<Vector3<f64>>, InputError> {
    let text = strip_bom(text);
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'));
    match first {
        Some(l) if is_header(l) => csv_cloud(text, file, face),
        _ => {
            if face.is_some() {
                return Err(InputError::new(
                    file,
                    0,
                    "--face needs a CSV with a face column; this file is plain XYZ",
                ));
            }
            xyz(text, file)
        }
    }
}

fn csv_cloud(text: &str, file: &str, face: Option<&str>) -> Result<Vec<Vector3<f64>>, InputError> {
    let table = Table::read(text, file)?;
    let find = |name: &str| table.column(name);
    let (Some(ix), Some(iy), Some(iz)) = (find("x"), find("y"), find("z")) else {
        return Err(InputError::new(
            file,
            table.header_line,
            format!(
                "the header must name the columns x,y,z (and optionally face); got '{}'{}",
                show(&table.header.join(",")),
                separator_hint(&table.header.join(","))
            ),
        ));
    };
    if let Some(k) = find("weight") {
        return Err(InputError::new(
            file,
            table.header_line,
            format!(
                "column {} (weight): element fits weigh every point alike; remove the column (or drop the points you would weigh down)",
                k + 1
            ),
        ));
    }
    table.check_columns(file, &["x", "y", "z", "face"])?;
    let iface = find("face");
    if face.is_some() && iface.is_none() {
        return Err(InputError::new(
            file,
            table.header_line,
            "--face selects rows by the face column, and this file has none",
        ));
    }
    // Rows of several faces and no --face: one element through all of them is no answer, and a
    // scan read as XYZ would lose its labels.
    if let (None, Some(k)) = (face, iface) {
        let mut names: Vec<&str> = Vec::new();
        for (_, cells) in &table.rows {
            if !names.contains(&cells[k].as_str()) {
                names.push(&cells[k]);
            }
        }
        if names.len() > 1 {
            let shown: Vec<String> = names.iter().take(4).map(|n| show(n)).collect();
            return Err(InputError::new(
                file,
                table.header_line,
                format!(
                    "the face column names {} faces ({}{}): give --face ID to take one of them (cas fit), or leave out --format xyz so the labels are read (cas localize, cas deviations)",
                    names.len(),
                    shown.join(", "),
                    if names.len() > 4 { ", …" } else { "" }
                ),
            ));
        }
    }
    let mut out = Vec::with_capacity(table.rows.len());
    for (line, cells) in &table.rows {
        if let (Some(want), Some(k)) = (face, iface) {
            if cells[k] != want {
                continue;
            }
        }
        out.push(coordinates(cells, [ix, iy, iz], file, *line)?);
    }
    if out.is_empty() {
        if let Some(want) = face {
            return Err(InputError::new(
                file,
                0,
                format!("no row has face '{}'", show(want)),
            ));
        }
    }
    Ok(out)
}

fn xyz(text: &str, file: &str) -> Result<Vec<Vector3<f64>>, InputError> {
    let mut out = Vec::new();
    let mut count: Option<(usize, usize)> = None;
    let mut seen_data = false;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .collect();
        if !seen_data && fields.len() == 1 {
            let n: usize = fields[0].parse().map_err(|_| {
                InputError::new(
                    file,
                    line,
                    format!(
                        "'{}' is neither a point (x y z) nor a count of points",
                        show(fields[0])
                    ),
                )
            })?;
            count = Some((n, line));
            seen_data = true;
            continue;
        }
        seen_data = true;
        if fields.len() != 3 && fields.len() != 6 {
            return Err(InputError::new(
                file,
                line,
                format!(
                    "{} numbers; a point is three (x y z), or six with its probe direction (x y z i j k)",
                    fields.len()
                ),
            ));
        }
        for (f, name) in fields.iter().skip(3).zip(["i", "j", "k"]) {
            if !f.parse::<f64>().is_ok_and(f64::is_finite) {
                return Err(InputError::new(
                    file,
                    line,
                    format!("{name}: '{}' is not a finite number", show(f)),
                ));
            }
        }
        let mut p = Vector3::zeros();
        for (axis, (f, name)) in fields.iter().take(3).zip(["x", "y", "z"]).enumerate() {
            let v: f64 = f.parse().map_err(|_| {
                InputError::new(file, line, format!("{name}: '{}' is not a number", show(f)))
            })?;
            if !v.is_finite() {
                return Err(InputError::new(
                    file,
                    line,
                    format!("{name}: {v}: coordinates must be finite"),
                ));
            }
            check_coordinate(v).map_err(|m| InputError::new(file, line, format!("{name}: {m}")))?;
            p[axis] = v;
        }
        out.push(p);
    }
    if let Some((n, line)) = count {
        if n != out.len() {
            return Err(InputError::new(
                file,
                line,
                format!(
                    "the count line says {n} points, but the file has {}",
                    out.len()
                ),
            ));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nist_ds_files_and_csv_read_alike() {
        let ds = "3\n1.5 2 3\n\t4,5 6\n# c\n-7e1 8 9\n";
        let csv = "X,y,z,face\n1.5,2,3,a\n4,5,6,b\n-70,8,9,a\n";
        let want = vec![
            Vector3::new(1.5, 2.0, 3.0),
            Vector3::new(4.0, 5.0, 6.0),
            Vector3::new(-70.0, 8.0, 9.0),
        ];
        assert_eq!(parse_cloud(ds, "p.ds", None).unwrap(), want);
        // Rows of two faces without --face: refused, naming them.
        let e = parse_cloud(csv, "p.csv", None).unwrap_err().to_string();
        assert!(
            e.contains("names 2 faces (a, b)") && e.contains("--face"),
            "{e}"
        );
        let one = "x,y,z,face\n1.5,2,3,a\n-70,8,9,a\n";
        assert_eq!(
            parse_cloud(one, "p.csv", None).unwrap(),
            vec![want[0], want[2]]
        );
        assert_eq!(
            parse_cloud(csv, "p.csv", Some("a")).unwrap(),
            vec![want[0], want[2]]
        );
    }

    #[test]
    fn bad_clouds_name_the_line() {
        let cases = [
            ("4\n1 2 3\n", "p.ds:1", "says 4 points"),
            ("1 2 3\n1 2\n", "p.ds:2", "2 numbers"),
            ("1 2 3\n1 2 nan\n", "p.ds:2", "finite"),
            ("1 2 3\n1 2 x3\n", "p.ds:2", "not a number"),
            ("x,y,z,weight\n1,2,3,1\n", "p.csv:1", "weigh"),
            ("x,y,zz\n1,2,3\n", "p.csv:1", "x,y,z"),
            ("x,y,z,fcae\n1,2,3,a\n", "p.csv:1", "misspelled"),
            ("1 2 3\n1 2 1e12\n", "p.ds:2", "range"),
        ];
        for (text, at, what) in cases {
            let file = at.split(':').next().unwrap();
            let e = parse_cloud(text, file, None).unwrap_err().to_string();
            assert!(e.starts_with(at) && e.contains(what), "{text:?}: {e}");
        }
        let e = parse_cloud("x,y,z,face\n1,2,3,a\n", "p.csv", Some("b")).unwrap_err();
        assert!(e.to_string().contains("no row has face 'b'"), "{e}");
        let e = parse_cloud("1 2 3\n", "p.ds", Some("b")).unwrap_err();
        assert!(e.to_string().contains("--face"), "{e}");
    }
}
