//! `cas`: the computer-aided setup command line.
//!
//! - `cas model --list` lists the catalog models; `cas model NAME` prints one as JSON.
//! - `cas localize --model MODEL.json --points POINTS.csv [--algorithm …] [--init INIT.json]
//!   [--global] [--max-iterations N] [--tolerance DELTA] [--json] [--contact-face FACE
//!   [--table-height Z]]` localizes measured points (in 2.5D with a contact face).
//!
//! Bad input exits with status 2 and a one-line message on stderr naming the file, line and
//! problem. A run that diverges or is degenerate is a result (exit 0, `status` says so).

use clap::{Parser, Subcommand};
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{localize, LocalizeOptions, LocalizeResult, Problem};
use machine::io::{parse_points, parse_pose, pose_json};
use serde_json::json;
use std::process::ExitCode;
use surfaces::{catalog, Model};

#[derive(Parser)]
#[command(
    name = "cas",
    version,
    about = "Computer-aided setup: workpiece localization against exact CAD surfaces"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a catalog model as JSON, or list the catalog.
    Model {
        /// The catalog model to print.
        name: Option<String>,
        /// List the catalog models.
        #[arg(long)]
        list: bool,
    },
    /// Localize measured points against a model.
    Localize {
        /// The model JSON file (or the name of a catalog model).
        #[arg(long)]
        model: String,
        /// The measured points: CSV with columns x,y,z,face and optionally weight.
        #[arg(long)]
        points: String,
        /// The update strategy.
        #[arg(long, default_value = "hong-tan", value_parser = ["variational", "tangent", "icp", "menq", "hong-tan"])]
        algorithm: String,
        /// Initial pose: a JSON object with a `transform` field (4×4 rows).
        #[arg(long)]
        init: Option<String>,
        /// Global localization from the starts of thesis Table 2.1 and an SO(3) cover.
        #[arg(long)]
        global: bool,
        /// Maximum number of iterations.
        #[arg(long)]
        max_iterations: Option<usize>,
        /// δ1: stop when the relative decrease of the objective falls below it.
        #[arg(long)]
        tolerance: Option<f64>,
        /// Print exactly one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// 2.5D localization (thesis Chapter 5): the plane face resting on the table; the
        /// algorithm must then be variational, tangent or hong-tan.
        #[arg(long)]
        contact_face: Option<String>,
        /// The machine z of the table surface, for 2.5D localization.
        #[arg(long, default_value_t = 0.0)]
        table_height: f64,
    },
}

/// A failure to report: exit status and one-line message.
struct Failure(u8, String);

fn input(path: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| Failure(2, format!("{path}: cannot read: {e}")))
}

fn load_model(arg: &str) -> Result<Model, Failure> {
    if !std::path::Path::new(arg).exists() && catalog::NAMES.contains(&arg) {
        return Model::catalog(arg).map_err(|e| Failure(2, format!("{arg}: {e}")));
    }
    Model::from_json_str(&input(arg)?).map_err(|e| Failure(2, format!("{arg}: {e}")))
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Model { list: true, .. } => {
            for n in catalog::NAMES {
                println!("{n}");
            }
            Ok(())
        }
        Command::Model {
            name: Some(name), ..
        } => {
            let json = catalog::json(&name).map_err(|e| Failure(2, e.to_string()))?;
            println!("{json}");
            Ok(())
        }
        Command::Model { .. } => Err(Failure(2, "cas model: give a model name or --list".into())),
        Command::Localize {
            model,
            points,
            algorithm,
            init,
            global,
            max_iterations,
            tolerance,
            json,
            contact_face,
            table_height,
        } => {
            let m = load_model(&model)?;
            let measurements =
                parse_points(&input(&points)?, &points).map_err(|e| Failure(2, e.to_string()))?;
            let problem =
                Problem::new(m, &measurements).map_err(|e| Failure(2, format!("{points}: {e}")))?;
            let planar = match &contact_face {
                None => None,
                Some(face) => {
                    let kind = match algorithm.as_str() {
                        "variational" => PlanarKind::Variational,
                        "tangent" => PlanarKind::Tangent,
                        "hong-tan" => PlanarKind::HongTan,
                        other => return Err(Failure(2, format!("--contact-face: 2.5D localization has the variational, tangent and hong-tan updates, not '{other}'"))),
                    };
                    let frame = PlanarFrame::new(&problem, face, table_height)
                        .map_err(|e| Failure(2, format!("{points}: {e}")))?;
                    Some(Planar { kind, frame })
                }
            };
            let strategy: Box<dyn localize::UpdateStrategy> = match &planar {
                Some(p) => Box::new(p.clone()),
                None => localize::strategies::by_name(&algorithm)
                    .ok_or_else(|| Failure(2, format!("unknown algorithm '{algorithm}'")))?,
            };
            let mut options = LocalizeOptions::default();
            if let Some(n) = max_iterations {
                options.max_iterations = n;
            }
            if let Some(t) = tolerance {
                options.relative_decrease = t;
            }
            options.validate().map_err(|e| Failure(2, e.to_string()))?;
            let start = match &init {
                Some(path) => {
                    parse_pose(&input(path)?, path).map_err(|e| Failure(2, e.to_string()))?
                }
                None => planar.as_ref().map_or_else(
                    || problem.initial_pose(),
                    |p| p.frame.initial_pose(&problem),
                ),
            };
            let result: LocalizeResult = if global {
                let g = GlobalOptions {
                    local: options,
                    ..Default::default()
                };
                global_localize(&problem, strategy.as_ref(), &g)
                    .map_err(|e| Failure(2, e.to_string()))?
                    .best
            } else {
                localize(&problem, strategy.as_ref(), &start, &options, None)
                    .map_err(|e| Failure(2, e.to_string()))?
            };
            report(&result, json);
            Ok(())
        }
    }
}

fn report(r: &LocalizeResult, as_json: bool) {
    let free: Vec<[f64; 6]> = r
        .free_twists
        .iter()
        .map(|t| {
            let x = t.to_vector();
            [x[0], x[1], x[2], x[3], x[4], x[5]]
        })
        .collect();
    if as_json {
        let out = json!({
            "transform": pose_json(&r.pose),
            "algorithm": r.algorithm,
            "status": r.status.as_str(),
            "iterations": r.iterations,
            "objective": r.objective(),
            "rms": r.rms(),
            "free_twists": free,
            "residuals": r.residuals,
        });
        println!("{out}");
        return;
    }
    let (yaw, pitch, roll) = r.pose.rotation().yaw_pitch_roll();
    let p = r.pose.translation();
    println!("algorithm   {}", r.algorithm);
    println!(
        "status      {} after {} iterations",
        r.status.as_str(),
        r.iterations
    );
    println!(
        "rotation    yaw {:.6}°  pitch {:.6}°  roll {:.6}°",
        yaw.to_degrees(),
        pitch.to_degrees(),
        roll.to_degrees()
    );
    println!("translation ({:.6}, {:.6}, {:.6})", p.x, p.y, p.z);
    println!(
        "rms         {:.6}  (objective {:.3e}, {} points)",
        r.rms(),
        r.objective(),
        r.residuals.len()
    );
    for t in &free {
        println!(
            "free twist  v = ({:+.4}, {:+.4}, {:+.4})  ω = ({:+.4}, {:+.4}, {:+.4})",
            t[0], t[1], t[2], t[3], t[4], t[5]
        );
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(code, message)) => {
            eprintln!("cas: {message}");
            ExitCode::from(code)
        }
    }
}
