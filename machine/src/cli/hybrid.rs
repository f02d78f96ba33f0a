//! `cas hybrid --model M --points P [--method ls|minimax] [--envelopment balanced|surface|stock]
//! [--init POSE.json] [--json]`: hybrid localization/envelopment (status satisfactory,
//! out_of_tolerance, insufficient_allowance or infeasible). Exit status (after printing, the
//! policy of every subcommand): 0 satisfactory, 3 for the other three, 4 when a stage did not
//! converge (its optimum is not certified).
//!
//! Every iterative stage (fit, minimum zone, machinability, envelopment, satisfactory
//! transformation) is listed with how it ended: JSON `stages` (stage, status, reason, iterations,
//! almost_solved) and `converged` (every stage converged); the text names a stage that did
//! not. `--max-iterations N` limits every stage.

use super::args::{EnvelopmentArg, MethodArg};
use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{import_options, load_model, load_points, load_pose};
use envelope::hybrid::{hybrid_with_options, FaceReport, HybridOptions, HybridResult};
use envelope::strategies::EnvelopmentObjective;
use lie::{Twist, SE3};
use localize::Problem;
use serde::Serialize;
use std::fmt::Write as _;

/// The arguments of `cas hybrid`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: super::args::Inputs,
    /// ls (least squares and envelopment) or minimax (minimum zone and machinability).
    #[arg(long, default_value = "ls")]
    method: MethodArg,
    /// What the least-squares envelopment minimizes: the balanced stock (default; does not
    /// depend on where the points were probed), the printed Σ d² (thesis eq. 4.12), or the
    /// squared stock beyond the allowances.
    #[arg(long, default_value = "balanced")]
    envelopment: EnvelopmentArg,
    /// Initial pose: a JSON object with a `transform` field.
    #[arg(long)]
    init: Option<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the inspection report of the result to this HTML file (as `cas report`).
    #[arg(long)]
    report: Option<String>,
    /// The most iterations of every stage (default: each stage's own limit).
    #[arg(long, value_parser = clap::value_parser!(usize))]
    max_iterations: Option<usize>,
}

/// A face of `cas hybrid --json`: the library's report with its limit named by the role
/// (`tolerance` for a finished face, `allowance` for an unfinished one).
#[derive(Serialize)]
struct FaceJson<'a> {
    id: &'a str,
    role: &'static str,
    points: usize,
    min: f64,
    max: f64,
    zone: Option<f64>,
    met: Option<bool>,
    #[serde(flatten)]
    limit: Limit,
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum Limit {
    Tolerance(Option<f64>),
    Allowance(Option<f64>),
}

impl<'a> From<&'a FaceReport> for FaceJson<'a> {
    fn from(f: &'a FaceReport) -> Self {
        Self {
            id: &f.id,
            role: f.role.as_str(),
            points: f.points,
            min: f.min,
            max: f.max,
            zone: f.zone,
            met: f.met,
            limit: if f.role == surfaces::Role::Finished {
                Limit::Tolerance(f.limit)
            } else {
                Limit::Allowance(f.limit)
            },
        }
    }
}

#[derive(Serialize)]
struct HybridJson<'a> {
    representative: SE3<f64>,
    transform: SE3<f64>,
    status: &'static str,
    method: &'static str,
    envelopment: &'static str,
    free_twists: &'a [Twist<f64>],
    faces: Vec<FaceJson<'a>>,
    min_clearance: Option<f64>,
    violated: &'a [String],
    stages: Vec<super::output::StageJson>,
    converged: bool,
}

/// Runs `cas hybrid`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let m = load_model(
        &a.input.model,
        &import_options(a.input.solid.as_deref(), a.input.skip_unsupported),
    )?;
    let measurements = load_points(&a.input.points)?;
    let problem = Problem::new(m, &measurements)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let start = match &a.init {
        Some(path) => load_pose(path)?,
        None => problem.initial_pose(),
    };
    let objective: EnvelopmentObjective = a.envelopment.0;
    let mut options = HybridOptions::default().with_objective(objective);
    if let Some(n) = a.max_iterations {
        if n == 0 {
            return Err(Failure::input(
                "--max-iterations 0: every stage needs at least one iteration".to_string(),
            ));
        }
        options = options.with_max_iterations(n);
    }
    let r = hybrid_with_options(&problem, a.method.0, &start, &options)
        .map_err(|e| Failure::input(e.to_string()))?;
    let code = super::verdict::exit_status(
        r.stages.iter().all(|s| super::verdict::settled(s.status)),
        r.status == envelope::hybrid::HybridStatus::Satisfactory,
    );
    if let Some(out) = &a.report {
        use super::report::{write_page, Bounds, Run};
        let options = [
            ("command", "cas hybrid".to_string()),
            ("model", a.input.model.clone()),
            ("points", a.input.points.clone()),
            ("method", a.method.0.as_str().to_string()),
            ("envelopment", objective.as_str().to_string()),
        ];
        let iterations = r.stages.iter().map(|s| s.iterations).sum();
        write_page(
            out,
            &format!("Hybrid localization report: {}", problem.model().name()),
            &problem,
            &r.pose,
            Some(Run {
                algorithm: &format!("hybrid ({})", a.method.0.as_str()),
                iterations,
                status: r.status.as_str(),
                history: &[],
            }),
            Bounds::None("not computed for hybrid localization (the envelopment constraints are not part of the F-test or covariance model)"),
            &options,
            (&[], &[]),
            Vec::new(),
            io,
        )?;
    }
    if a.json {
        return print_json(
            io,
            &HybridJson {
                representative: r.representative,
                transform: r.pose,
                status: r.status.as_str(),
                method: a.method.0.as_str(),
                envelopment: objective.as_str(),
                free_twists: &r.free_twists,
                faces: r.faces.iter().map(FaceJson::from).collect(),
                min_clearance: r.min_clearance,
                violated: &r.violated,
                stages: r.stages.iter().map(Into::into).collect(),
                converged: r.converged(),
            },
        )
        .map(|_| code);
    }
    print(io, &text(&r))?;
    Ok(code)
}

fn text(r: &HybridResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "status      {}", r.status.as_str());
    for st in &r.stages {
        let _ = writeln!(
            s,
            "stage       {:<28} {} after {} iterations{}",
            st.stage,
            st.status.reason(),
            st.iterations,
            if st.status.is_converged() {
                ""
            } else {
                "  (NOT CONVERGED: its optimum is not certified)"
            }
        );
    }
    let p = r.pose.translation();
    let (y, pi, ro) = r.pose.rotation().yaw_pitch_roll();
    let _ = writeln!(
        s,
        "transform   yaw {:.6}°  pitch {:.6}°  roll {:.6}°  p = ({:.6}, {:.6}, {:.6})",
        y.to_degrees(),
        pi.to_degrees(),
        ro.to_degrees(),
        p.x,
        p.y,
        p.z
    );
    if let Some(c) = r.min_clearance {
        let _ = writeln!(s, "clearance   smallest stock beyond the allowance {c:.6}");
    }
    for f in &r.faces {
        let _ = writeln!(
            s,
            "face {:<14} {:<10} {:>4} points  [{:+.6}, {:+.6}]{}{}",
            f.id,
            f.role.as_str(),
            f.points,
            f.min,
            f.max,
            f.zone.map_or(String::new(), |z| format!("  zone {z:.6}")),
            match f.met {
                Some(true) => "  ok",
                Some(false) => "  NOT MET",
                None => "",
            }
        );
    }
    s
}
