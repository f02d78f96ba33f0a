//! `cas report --model M --points P --transform RESULT.json --out report.html [--confidence C]
//! [--title T]`: the inspection report of a result as one self-contained HTML page
//! ([`crate::report`]). `RESULT.json` is any JSON object with a `transform` (4×4 rows, model →
//! machine), such as the output of `cas localize --json`; its `algorithm`, `iterations` and
//! `status`, when present, go into the page's summary.

use super::streams::{Failure, Streams};
use crate::io::files::{import_options, load_model, load_points, read_file};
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
    let points = load_points(&a.input.points)?;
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
    let gdt = match &a.spec {
        Some(path) => {
            let spec = crate::io::files::read_spec(path)?;
            tolerance::gdt::evaluate(problem.model(), &points, &spec)
                .map_err(|e| Failure::input(e.to_string()))?
                .controls
        }
        None => Vec::new(),
    };
    write_page(
        &a.out,
        &title,
        &problem,
        &pose,
        run,
        Bounds::Compute(a.confidence),
        &options,
        &gdt,
        io,
    )?;
    Ok(0)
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
/// `--report` of `cas localize` and `cas hybrid`, and `cas report`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_page(
    out: &str,
    title: &str,
    problem: &Problem,
    pose: &lie::SE3<f64>,
    run: Option<Run<'_>>,
    bounds: Bounds<'_>,
    options: &[(&str, String)],
    gdt: &[tolerance::gdt::ControlResult],
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let mut report =
        Report::new(title, problem, pose).map_err(|e| Failure::input(e.to_string()))?;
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
    report = report.with_gdt(gdt);
    let html = report.to_html();
    std::fs::write(out, &html).map_err(|e| Failure::input(format!("{out}: cannot write: {e}")))?;
    let _ = writeln!(
        io.err,
        "cas: wrote the report {out} ({} points, {} bytes)",
        problem.len(),
        html.len()
    );
    Ok(())
}
