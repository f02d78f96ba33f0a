//! `cas`: the computer-aided setup command line.
//!
//! - `cas model --list` lists the catalog models; `cas model NAME` prints one as JSON.
//! - `cas localize --model MODEL.json --points POINTS.csv [--algorithm …] [--init INIT.json]
//!   [--global] [--max-iterations N] [--tolerance DELTA] [--json] [--contact-face FACE
//!   [--table-height Z]] [--ball-radius A] [--symmetry auto|none]` localizes measured points (in
//!   2.5D with a contact face; on SE(3)/G0 with tsl, fsl, stsl, sfsl).
//!
//! Bad input exits with status 2 and a one-line message on stderr naming the file, line and
//! problem. A run that diverges or is degenerate is a result (exit 0, `status` says so).

use clap::{Parser, Subcommand};
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{localize, LocalizeOptions, LocalizeResult, Problem, RelativeTest};
use machine::io::{parse_points, parse_pose, pose_json};
use serde_json::json;
use std::process::ExitCode;
use surfaces::{catalog, Model};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions, SymmetricResult, Symmetry};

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
        #[arg(long, default_value = "hong-tan", value_parser = ["variational", "tangent", "icp", "menq", "hong-tan", "tsl", "fsl", "stsl", "sfsl"])]
        algorithm: String,
        /// Symmetric localization (tsl, fsl, stsl, sfsl): the ball radius α of the
        /// ball-constrained step, in model units (the largest RMS displacement of the points per
        /// iteration); with fsl it gives FSL with bound constraints. Default for sfsl: half the
        /// RMS distance of the points from their centroid.
        #[arg(long, allow_hyphen_values = true)]
        ball_radius: Option<f64>,
        /// Symmetric localization: `auto` derives G0 from the measured faces; `none` localizes on
        /// all of SE(3) and reports the symmetric motions as degenerate.
        #[arg(long, default_value = "auto", value_parser = ["auto", "none"])]
        symmetry: String,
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
            ball_radius,
            symmetry,
        } => {
            let symmetric_algorithm = Algorithm::from_name(&algorithm);
            if symmetric_algorithm.is_none() && ball_radius.is_some() {
                return Err(Failure(
                    2,
                    format!("--ball-radius applies to the symmetric algorithms fsl and sfsl, not '{algorithm}'"),
                ));
            }
            if symmetric_algorithm.is_some() && (global || contact_face.is_some()) {
                return Err(Failure(
                    2,
                    format!("--algorithm {algorithm}: symmetric localization does not take --global or --contact-face; use a regular algorithm (variational, tangent, icp, menq, hong-tan) for those"),
                ));
            }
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
            if let Some(alg) = symmetric_algorithm {
                let o = SymmetricOptions {
                    local: LocalizeOptions {
                        relative_test: RelativeTest::Change,
                        ..options
                    },
                    symmetry: if symmetry == "none" {
                        Symmetry::None
                    } else {
                        Symmetry::Auto
                    },
                    ball_radius,
                    ..SymmetricOptions::default()
                };
                let r = symmetric_localize(&problem, alg, &start, &o, None)
                    .map_err(|e| Failure(2, e.to_string()))?;
                let result = LocalizeResult {
                    pose: r.representative,
                    free_twists: r.free_twists.clone(),
                    ..r.run.clone()
                };
                report(&result, json, Some(&r));
                return Ok(());
            }
            let strategy: Box<dyn localize::UpdateStrategy> = match &planar {
                Some(p) => Box::new(p.clone()),
                None => localize::strategies::by_name(&algorithm)
                    .ok_or_else(|| Failure(2, format!("unknown algorithm '{algorithm}'")))?,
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
            report(&result, json, None);
            Ok(())
        }
    }
}

/// Prints a result; `symmetric` adds the coset fields (the last iterate, dim G0).
fn report(r: &LocalizeResult, as_json: bool, symmetric: Option<&SymmetricResult>) {
    let free: Vec<[f64; 6]> = r
        .free_twists
        .iter()
        .map(|t| {
            let x = t.to_vector();
            [x[0], x[1], x[2], x[3], x[4], x[5]]
        })
        .collect();
    if as_json {
        let mut out = json!({
            "transform": pose_json(&r.pose),
            "algorithm": r.algorithm,
            "status": r.status.as_str(),
            "iterations": r.iterations,
            "objective": r.objective(),
            "rms": r.rms(),
            "free_twists": free,
            "residuals": r.residuals,
        });
        if let Some(s) = symmetric {
            out["g0_dim"] = json!(s.g0().dim());
            out["last_iterate"] = json!(pose_json(&s.run.pose));
        }
        println!("{out}");
        return;
    }
    let (yaw, pitch, roll) = r.pose.rotation().yaw_pitch_roll();
    let p = r.pose.translation();
    println!("algorithm   {}", r.algorithm);
    if let Some(s) = symmetric {
        println!(
            "symmetry    dim G0 = {}: the pose is a coset; the transform is its representative",
            s.g0().dim()
        );
    }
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
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
                || matches!(
                    e.kind(),
                    ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
                )
            {
                let _ = e.print();
                return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
            }
            // One line: clap's first line, without its "error: " prefix.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("cas: {first} (see cas --help)");
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(code, message)) => {
            eprintln!("cas: {message}");
            ExitCode::from(code)
        }
    }
}
