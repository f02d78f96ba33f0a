//! `cas inspect --model M --points P [--method ls|minimax] [--json]`: form and profile zones of
//! the finished faces after the matching localization (least squares, or minimum zone).
//!
//! JSON keys: `method`, `transform`, `faces`, `stages` (the least-squares fit and, for
//! minimax, the minimum zone: stage, status, reason, iterations, almost_solved) and `converged`
//! (every stage converged, or is degenerate in motions the zones do not depend on; a minimum
//! zone that did not converge leaves its zones an upper bound). The text
//! names a stage that did not converge. `--max-iterations N` limits each stage. Exit status
//! (after printing): 3 when a face's profile zone exceeds its tolerance, 4 when a stage did not
//! converge, 0 otherwise.

use super::args::MethodArg;
use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{import_options, load_model, load_points};
use envelope::engine::SlpOptions;
use envelope::hybrid::{Method, StageRun};
use lie::SE3;
use localize::Problem;
use serde::Serialize;
use std::fmt::Write as _;
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};
use tolerance::{tolerance_zones, FaceZone};

/// The arguments of `cas inspect`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: super::args::Inputs,
    /// ls or minimax.
    #[arg(long, default_value = "ls")]
    method: MethodArg,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// The most iterations of each stage (default: each stage's own limit).
    #[arg(long, value_parser = clap::value_parser!(usize))]
    max_iterations: Option<usize>,
}

#[derive(Serialize)]
struct InspectJson<'a> {
    method: &'static str,
    transform: SE3<f64>,
    faces: &'a [FaceZone],
    stages: Vec<super::output::StageJson>,
    converged: bool,
}

/// Whether a stage's result may be used as it is: converged, or degenerate (a fit that leaves
/// motions free the zones do not depend on).
fn settled(s: &StageRun) -> bool {
    super::verdict::settled(s.status)
}

/// Runs `cas inspect`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let m = load_model(
        &a.input.model,
        &import_options(a.input.solid.as_deref(), a.input.skip_unsupported),
    )?;
    let finished: Vec<localize::Measurement> = load_points(&a.input.points)?
        .into_iter()
        .filter(|p| {
            m.face(&p.face)
                .map(|f| f.role() == surfaces::Role::Finished)
                .unwrap_or(true)
        })
        .collect();
    let problem = Problem::new(m, &finished)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    if a.max_iterations == Some(0) {
        return Err(Failure::input(
            "--max-iterations 0: every stage needs at least one iteration".to_string(),
        ));
    }
    let mut so = SymmetricOptions::default();
    let mut slp = SlpOptions::default();
    if let Some(n) = a.max_iterations {
        so.local = so.local.with_max_iterations(n);
        slp = slp.with_max_iterations(n);
    }
    let ls = symmetric_localize(
        &problem,
        Algorithm::Sfsl,
        &problem.initial_pose(),
        &so,
        None,
    )
    .map_err(|e| Failure::input(e.to_string()))?;
    let mut stages = vec![StageRun::new(
        "least-squares fit",
        ls.run.status,
        ls.run.iterations,
    )];
    if ls.run.status == localize::Status::Diverged {
        return Err(Failure::input(format!(
            "{}: the least-squares fit of the finished faces diverged after {} iterations; its zones would mean nothing",
            a.input.points, ls.run.iterations
        )));
    }
    let method = a.method.0;
    let (pose, zones) = if method == Method::Minimax {
        let (fit, zones) = tolerance::minimum_zone_fit(&problem, &ls.representative, &slp)
            .map_err(|e| Failure::input(e.to_string()))?;
        stages.push(StageRun::new("minimum zone", fit.status, fit.iterations));
        (fit.pose, zones)
    } else {
        (
            ls.representative,
            tolerance_zones(&problem, &ls.representative)
                .map_err(|e| Failure::input(e.to_string()))?,
        )
    };
    let code = super::verdict::exit_status(
        stages.iter().all(settled),
        zones.iter().all(|z| z.within_tolerance != Some(false)),
    );
    if a.json {
        return print_json(
            io,
            &InspectJson {
                method: method.as_str(),
                transform: pose,
                faces: &zones,
                stages: stages.iter().map(Into::into).collect(),
                converged: stages.iter().all(settled),
            },
        )
        .map(|_| code);
    }
    let mut s = String::new();
    let _ = writeln!(s, "method      {}", method.as_str());
    for st in &stages {
        let _ = writeln!(
            s,
            "stage       {:<18} {} after {} iterations{}",
            st.stage,
            st.status.reason(),
            st.iterations,
            if settled(st) { "" } else { "  (NOT CONVERGED)" }
        );
    }
    for z in &zones {
        let _ = writeln!(
            s,
            "face {:<14} {:>4} points  form {:.6}  profile {:.6}{}",
            z.id,
            z.points,
            z.form_zone,
            z.profile_zone,
            super::output::tolerance_verdict(z.within_tolerance)
        );
    }
    print(io, &s)?;
    Ok(code)
}
