//! `cas inspect --model M --points P [--method ls|minimax] [--json]`: form and profile zones of
//! the finished faces after the matching localization (least squares, or minimum zone).

use super::args::MethodArg;
use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{load_model, load_points};
use envelope::hybrid::Method;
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
}

#[derive(Serialize)]
struct InspectJson<'a> {
    method: &'static str,
    transform: SE3<f64>,
    faces: &'a [FaceZone],
}

/// Runs `cas inspect`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let m = load_model(&a.input.model)?;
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
    let ls = symmetric_localize(
        &problem,
        Algorithm::Sfsl,
        &problem.initial_pose(),
        &SymmetricOptions::default(),
        None,
    )
    .map_err(|e| Failure::input(e.to_string()))?;
    if ls.run.status == localize::Status::Diverged {
        return Err(Failure::input(format!(
            "{}: the least-squares fit of the finished faces diverged after {} iterations; its zones would mean nothing",
            a.input.points, ls.run.iterations
        )));
    }
    let method = a.method.0;
    let (pose, zones) = if method == Method::Minimax {
        tolerance::minimum_zones(&problem, &ls.representative)
            .map_err(|e| Failure::input(e.to_string()))?
    } else {
        (
            ls.representative,
            tolerance_zones(&problem, &ls.representative)
                .map_err(|e| Failure::input(e.to_string()))?,
        )
    };
    if a.json {
        return print_json(
            io,
            &InspectJson {
                method: method.as_str(),
                transform: pose,
                faces: &zones,
            },
        )
        .map(|_| 0);
    }
    let mut s = String::new();
    let _ = writeln!(s, "method      {}", method.as_str());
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
    Ok(0)
}
