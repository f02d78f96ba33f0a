//! `cas report --model M --points P --transform RESULT.json --out report.html [--confidence C]
//! [--title T]`: the inspection report of a result as one self-contained HTML page
//! ([`crate::report`]). `RESULT.json` is any JSON object with a `transform` (4×4 rows, model →
//! machine), such as the output of `cas localize --json`; its `algorithm`, `iterations` and
//! `status`, when present, go into the page's summary. The points may be a scan without faces
//! (PLY, XYZ, a CSV without a face column): each is then at the face of the result's
//! `assignment` (as `cas localize --json` prints it for a scan), or else its nearest face at the
//! pose; the result's `outliers` (indices) are shown apart and left out of the statistics.

use super::streams::{Failure, Streams};
use crate::io::files::{import_options, load_model, load_scan_points, read_file};
use crate::io::parse_pose;
use crate::report::Report;
use localize::Problem;

/// The arguments of `cas report`.
#[derive(clap::Args)]
pub struct Args {
    /// The model and the points (a model file's `gdt` section is read by `cas gdt` when
    /// --spec is not given).
    #[command(flatten)]
    input: super::args::Inputs,
    /// The result with the pose: a JSON object with a `transform` field (4×4 rows).
    #[arg(long)]
    transform: String,
    /// The HTML file to write.
    #[arg(long, default_value = "report.html")]
    out: String,
    /// Confidence of the reliability bounds.
    #[arg(long, default_value_t = 0.99)]
    confidence: f64,
    /// The page's title (default: the model's name).
    #[arg(long)]
    title: Option<String>,
    /// A GD&T specification to evaluate and show (as `cas gdt --spec`).
    #[arg(long)]
    spec: Option<String>,
    /// Also write the results as a QIF 3.0 document (the points at their faces, the pose, the
    /// GD&T results of --spec).
    #[arg(long, value_name = "FILE")]
    qif: Option<String>,
}

/// Runs `cas report`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    if !(a.confidence > 0.0 && a.confidence < 1.0) {
        return Err(Failure::input(format!(
            "--confidence {}: must lie strictly between 0 and 1 (e.g. 0.99)",
            a.confidence
        )));
    }
    let model = load_model(
        &a.input.model,
        &import_options(a.input.solid.as_deref(), a.input.skip_unsupported),
    )?;
    let points = load_scan_points(&a.input.points, None)?;
    let text = read_file(&a.transform)?;
    let pose = parse_pose(&text, &a.transform)?;
    // The summary fields of a `cas localize --json` result, when present (the pose file may be
    // any object with a transform).
    let result: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| format!("Inspection report: {}", model.name()));
    let problem = Problem::new(model, &points)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let (problem, outliers) = split_outliers(problem, &pose, &result, &a)?;
    let run = match (
        result["algorithm"].as_str(),
        result["iterations"].as_u64(),
        result["status"].as_str(),
    ) {
        (Some(alg), Some(it), Some(st)) => Some(Run {
            algorithm: alg,
            iterations: it as usize,
            status: st,
            history: &[],
        }),
        _ => None,
    };
    let options = [
        ("command", "cas report".to_string()),
        ("model", a.input.model.clone()),
        ("points", a.input.points.clone()),
        ("transform", a.transform.clone()),
        ("confidence", a.confidence.to_string()),
    ];
    let evaluated = match &a.spec {
        Some(path) => {
            let spec = crate::io::files::read_spec(path)?;
            let r = tolerance::gdt::evaluate(problem.model(), &points, &spec)
                .map_err(|e| Failure::input(e.to_string()))?;
            Some((spec, r))
        }
        None => None,
    };
    if let Some(out) = &a.qif {
        let model = problem.model();
        let mut ins = crate::qif::Inspection::new("cas report")
            .with_model(model, &a.input.model)
            .with_points(
                points.iter().map(|m| m.point).collect(),
                super::qif::face_indices(model, &points),
            )
            .with_pose(pose);
        if let Some((spec, r)) = &evaluated {
            ins = ins.with_gdt(spec, r);
        }
        super::qif::write_file(out, &ins)?;
    }
    let (gdt, sizes) = match evaluated {
        Some((_, r)) => (r.controls, r.sizes),
        None => (Vec::new(), Vec::new()),
    };
    write_page(
        &a.out,
        &title,
        &problem,
        &pose,
        run,
        Bounds::Compute(a.confidence),
        &options,
        (&gdt, &sizes),
        outliers,
        io,
    )?;
    Ok(0)
}

/// The points labelled (a scan's by the result's `assignment`, or by their nearest faces at
/// `pose`) less the result's `outliers`, and the outliers as the page shows them.
fn split_outliers(
    problem: Problem,
    pose: &lie::SE3<f64>,
    result: &serde_json::Value,
    a: &Args,
) -> Result<(Problem, Vec<crate::report::ReportPoint>), Failure> {
    let failed = |e: localize::Error| Failure::input(format!("{}: {e}", a.input.points));
    let n = problem.len();
    let faces: Vec<usize> = if problem.unlabelled().is_empty() {
        problem.faces().to_vec()
    } else {
        match result["assignment"].as_array() {
            Some(ids) => {
                if ids.len() != n {
                    return Err(Failure::input(format!(
                        "{}: its assignment has {} faces for the {n} points of {}: give the result of these points",
                        a.transform,
                        ids.len(),
                        a.input.points
                    )));
                }
                ids.iter()
                    .enumerate()
                    .map(|(i, id)| {
                        let id = id.as_str().unwrap_or_default();
                        problem.model().face_index(id).ok_or_else(|| {
                            Failure::input(format!(
                                "{}: assignment[{i}] names no face of the model: '{id}'",
                                a.transform
                            ))
                        })
                    })
                    .collect::<Result<_, _>>()?
            }
            None => {
                let q: Vec<_> = problem
                    .points()
                    .iter()
                    .map(|y| pose.inverse_act_point(y))
                    .collect();
                problem.assigned_feet(&q, None, &[]).map_err(failed)?.0
            }
        }
    };
    let labelled = problem.labelled_as(&faces, None).map_err(failed)?;
    let mut out: Vec<usize> = match result.get("outliers") {
        None | Some(serde_json::Value::Null) => Vec::new(),
        Some(serde_json::Value::Array(v)) => v
            .iter()
            .map(|x| {
                x.as_u64()
                    .map(|i| i as usize)
                    .filter(|&i| i < n)
                    .ok_or_else(|| {
                        Failure::input(format!(
                            "{}: outliers holds {x}, not the index of one of the {n} points of {}",
                            a.transform, a.input.points
                        ))
                    })
            })
            .collect::<Result<_, _>>()?,
        Some(other) => {
            return Err(Failure::input(format!(
                "{}: outliers must be a list of point indices, not {other}",
                a.transform
            )))
        }
    };
    out.sort_unstable();
    out.dedup();
    if out.is_empty() {
        return Ok((labelled, Vec::new()));
    }
    let (q, feet) = labelled.feet_at(pose).map_err(failed)?;
    let shown = out
        .iter()
        .map(|&i| crate::report::ReportPoint::new(q[i], faces[i], feet[i].signed_distance))
        .collect();
    let factors: Vec<f64> = (0..n)
        .map(|i| {
            if out.binary_search(&i).is_ok() {
                0.0
            } else {
                1.0
            }
        })
        .collect();
    let kept = labelled
        .labelled_as(&faces, Some(&factors))
        .map_err(failed)?;
    Ok((kept, shown))
}

/// What the page says of the run that produced the pose.
pub(crate) struct Run<'a> {
    pub(crate) algorithm: &'a str,
    pub(crate) iterations: usize,
    pub(crate) status: &'a str,
    pub(crate) history: &'a [f64],
}

/// The reliability bounds of the page.
pub(crate) enum Bounds<'a> {
    /// Computed at this confidence.
    Compute(f64),
    /// Already computed.
    Given(&'a tolerance::Reliability),
    /// None, for this reason.
    None(&'a str),
}

/// Writes the report page of `problem` at `pose` to `out` and says so on stderr (the
/// `--report` of `cas localize` and `cas hybrid`, and `cas report`); `outliers` (the points a
/// robust fit left out, not in `problem`) are shown apart.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_page(
    out: &str,
    title: &str,
    problem: &Problem,
    pose: &lie::SE3<f64>,
    run: Option<Run<'_>>,
    bounds: Bounds<'_>,
    options: &[(&str, String)],
    gdt: (
        &[tolerance::gdt::ControlResult],
        &[tolerance::gdt::SizeResult],
    ),
    outliers: Vec<crate::report::ReportPoint>,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let n_out = outliers.len();
    let mut report = Report::new(title, problem, pose)
        .map_err(|e| Failure::input(e.to_string()))?
        .with_outliers(outliers);
    if let Some(r) = run {
        report = report
            .with_run(r.algorithm, r.iterations, r.status)
            .with_convergence(r.algorithm, r.history);
    }
    report = match bounds {
        Bounds::Compute(c) => match tolerance::reliability(problem, pose, problem.symmetry(), c) {
            Ok(rel) => report.with_reliability(rel),
            Err(e) => report.with_reliability_note(&format!("no bounds: {e}")),
        },
        Bounds::Given(rel) => report.with_reliability(rel.clone()),
        Bounds::None(why) => report.with_reliability_note(why),
    };
    for (k, v) in options {
        report = report.with_option(k, v);
    }
    report = report.with_gdt(gdt.0).with_sizes(gdt.1);
    let html = report.to_html();
    std::fs::write(out, &html).map_err(|e| Failure::input(format!("{out}: cannot write: {e}")))?;
    let _ = writeln!(
        io.err,
        "cas: wrote the report {out} ({} points{}, {} bytes)",
        problem.len(),
        if n_out > 0 {
            format!(" and {n_out} outliers")
        } else {
            String::new()
        },
        html.len()
    );
    Ok(())
}
