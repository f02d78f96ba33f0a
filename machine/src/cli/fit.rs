//! `cas fit --element E --points P [--method ls|minimax|inscribed|circumscribed] [--face F]
//! [--json]`: a geometric element with free size fitted to points ([`tolerance::elements`]):
//! its parameters, size, form error (peak to valley of the residuals), RMS and, for a Gaussian
//! fit, standard uncertainties. Exit status 4 when the fit did not converge (the iteration limit
//! or no descent of a zone fit), 0 otherwise (a degenerate fit names its free parameters).
//!
//! The points: a CSV with columns x,y,z (face optional; `--face` keeps one face's rows) or plain
//! XYZ text such as the NIST ATS `.ds` files ([`crate::io::parse_cloud`]).
//!
//! JSON keys (pinned): `element`, `method`, `points` (the count), `point` (line, plane,
//! cylinder, cone: on the line, plane or axis, the projection of the points' centroid, as NIST
//! places it), `center` (circle, sphere, torus), `direction` (line; cylinder and cone axis, the
//! cone's toward its wider end), `normal` (plane, circle, torus), `diameter` (circle, sphere,
//! cylinder), `radius` (cone: at `point`), `half_angle_deg` (cone), `major_radius` and
//! `minor_radius` (torus), `rms`, `form_error`, `uncertainty` (an object with the same
//! parameter keys, or null for fits other than least squares and for degenerate data),
//! `iterations`, `status` (converged, max_iterations, no_descent, degenerate), `reason` (the
//! status or the test that ended a converged fit) and `free` (the parameter keys the points do
//! not determine to first order: a 3-D line fitted to points in one plane gives `point` and
//! `direction`, with status `degenerate`).

use super::args::{ElementArg, FitMethodArg};
use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::read_file;
use crate::io::parse_cloud;
use serde_json::{Map, Value};
use std::fmt::Write as _;
use tolerance::elements::{fit, ElementFit, ElementKind};

/// The arguments of `cas fit`.
#[derive(clap::Args)]
pub struct Args {
    /// The element: line (3-D), line2d, plane, circle (3-D, in its least-squares plane),
    /// circle2d, sphere, cylinder, cone or torus.
    #[arg(long)]
    element: ElementArg,
    /// The points: CSV with columns x,y,z (face optional), XYZ text (three numbers a line, or
    /// six with I J K; a NIST ATS .ds file) or PLY.
    #[arg(long)]
    points: String,
    /// The points file's format (default: from its extension).
    #[arg(long, value_enum)]
    format: Option<super::args::FormatArg>,
    /// ls (Gaussian), minimax (Chebyshev, the minimum zone), inscribed (maximum inscribed:
    /// holes) or circumscribed (minimum circumscribed: shafts); the last two for circles,
    /// spheres and cylinders.
    #[arg(long, default_value = "ls")]
    method: FitMethodArg,
    /// Fit only the rows of this face (the CSV must have a face column).
    #[arg(long)]
    face: Option<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the fitted element as a QIF 3.0 measured feature with its points.
    #[arg(long, value_name = "FILE")]
    qif: Option<String>,
}

/// The reported parameters of an element: (key, how many numbers, factor from the values of
/// [`tolerance::elements::Element::parameters`]), in that order.
fn layout(kind: ElementKind) -> &'static [(&'static str, usize, f64)] {
    const DEG: f64 = 180.0 / core::f64::consts::PI;
    match kind {
        ElementKind::Line2 | ElementKind::Line3 => &[("point", 3, 1.0), ("direction", 3, 1.0)],
        ElementKind::Plane => &[("point", 3, 1.0), ("normal", 3, 1.0)],
        ElementKind::Circle2 | ElementKind::Circle3 => {
            &[("center", 3, 1.0), ("normal", 3, 1.0), ("diameter", 1, 1.0)]
        }
        ElementKind::Sphere => &[("center", 3, 1.0), ("diameter", 1, 1.0)],
        ElementKind::Cylinder => &[
            ("point", 3, 1.0),
            ("direction", 3, 1.0),
            ("diameter", 1, 1.0),
        ],
        ElementKind::Cone => &[
            ("point", 3, 1.0),
            ("direction", 3, 1.0),
            ("radius", 1, 1.0),
            ("half_angle_deg", 1, DEG),
        ],
        ElementKind::Torus => &[
            ("center", 3, 1.0),
            ("normal", 3, 1.0),
            ("major_radius", 1, 1.0),
            ("minor_radius", 1, 1.0),
        ],
        _ => &[],
    }
}

/// The parameter groups of `values` (ordered as [`layout`]) as (key, numbers).
fn groups(kind: ElementKind, values: &[f64]) -> Vec<(&'static str, Vec<f64>)> {
    let mut at = 0;
    layout(kind)
        .iter()
        .map(|(key, n, factor)| {
            let v = values[at..at + n].iter().map(|x| x * factor).collect();
            at += n;
            (*key, v)
        })
        .collect()
}

fn json_group(v: &[f64]) -> Value {
    if v.len() == 1 {
        Value::from(v[0])
    } else {
        Value::from(v.to_vec())
    }
}

/// The JSON object of a fit.
pub fn fit_json(kind: ElementKind, count: usize, r: &ElementFit) -> Value {
    let mut o = Map::new();
    o.insert("element".into(), kind.as_str().into());
    o.insert("method".into(), r.method.as_str().into());
    o.insert("points".into(), count.into());
    for (key, v) in groups(kind, &r.element.parameters()) {
        o.insert(key.into(), json_group(&v));
    }
    o.insert("rms".into(), r.rms.into());
    o.insert("form_error".into(), r.form_error.into());
    let uncertainty = match &r.uncertainty {
        Some(u) => Value::Object(
            groups(kind, u)
                .into_iter()
                .map(|(k, v)| (k.to_string(), json_group(&v)))
                .collect(),
        ),
        None => Value::Null,
    };
    o.insert("uncertainty".into(), uncertainty);
    o.insert("iterations".into(), r.iterations.into());
    o.insert("status".into(), r.status.as_str().into());
    o.insert("reason".into(), r.status.reason().into());
    o.insert("free".into(), free_groups(kind, &r.free_parameters).into());
    Value::Object(o)
}

/// The parameter groups (keys of [`layout`]) holding any of the free parameter indices.
fn free_groups(kind: ElementKind, free: &[usize]) -> Vec<&'static str> {
    let mut at = 0;
    layout(kind)
        .iter()
        .filter_map(|(key, n, _)| {
            let hit = free.iter().any(|i| (at..at + n).contains(i));
            at += n;
            hit.then_some(*key)
        })
        .collect()
}

/// Runs `cas fit`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let kind = a.element.0;
    let method = a.method.0;
    crate::io::budget::check_points_file(&a.points)?;
    let points = match super::args::FormatArg::of(&a.points, a.format) {
        super::args::FormatArg::Ply => {
            if a.face.is_some() {
                return Err(Failure::input(format!(
                    "{}: --face needs a CSV with a face column; a PLY scan has none",
                    a.points
                )));
            }
            let bytes = std::fs::read(&a.points)
                .map_err(|e| Failure::input(format!("{}: cannot read: {e}", a.points)))?;
            crate::io::parse_ply(&bytes, &a.points)?
        }
        _ => parse_cloud(&read_file(&a.points)?, &a.points, a.face.as_deref())?,
    };
    let r = fit(kind, &points, method).map_err(|e| Failure::input(format!("{}: {e}", a.points)))?;
    let code = super::verdict::exit_status(super::verdict::settled(r.status), true);
    if let Some(out) = &a.qif {
        let ins = crate::qif::Inspection::new("cas fit")
            .with_attribute("method", r.method.as_str())
            .with_attribute("status", r.status.as_str())
            .with_element(kind, &r, points.clone());
        super::qif::write_file(out, &ins)?;
    }
    if a.json {
        return print_json(io, &fit_json(kind, points.len(), &r)).map(|_| code);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} ({}) of {} points",
        kind.as_str(),
        method.as_str(),
        points.len()
    );
    let unc = r.uncertainty.as_ref().map(|u| groups(kind, u));
    for (i, (key, v)) in groups(kind, &r.element.parameters())
        .into_iter()
        .enumerate()
    {
        let show = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.9}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let pm = unc
            .as_ref()
            .map(|u| format!("  ± {}", show(&u[i].1)))
            .unwrap_or_default();
        let _ = writeln!(s, "  {key:<15}{}{pm}", show(&v));
    }
    let _ = writeln!(s, "  {:<15}{:.9}", "form_error", r.form_error);
    let _ = writeln!(s, "  {:<15}{:.9}", "rms", r.rms);
    let _ = writeln!(
        s,
        "  {:<15}{} ({})",
        "status",
        r.status.as_str(),
        r.status.reason()
    );
    if !r.free_parameters.is_empty() {
        let _ = writeln!(
            s,
            "  undetermined to first order by these points: {} (no uncertainty is given)",
            free_groups(kind, &r.free_parameters).join(", ")
        );
    }
    print(io, &s)?;
    Ok(code)
}
