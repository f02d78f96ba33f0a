//! `cas`: the computer-aided setup command line.
//!
//! - `cas demo [--workpiece NAME] [--seed S] [--noise SIGMA] [--stylus-radius R] [--out DIR]
//!   [--json]`: the computer-aided setup on a simulated machine, with its report and plots.
//! - `cas probe-plan --model M --face ID --grid NxM [--init POSE.json]`: planned probe points.
//! - `cas toolpath --transform RESULT.json --in PART.nc --out PART_MACHINE.nc [--chord-tol T]
//!   [--decimals D]`: a part program in the machine frame.
//! - `cas hybrid --model M --points P [--method ls|minimax] [--init POSE.json] [--json]`: hybrid
//!   localization/envelopment (status satisfactory, out_of_tolerance, insufficient_allowance or
//!   infeasible; exit 0 for each: they are results).
//! - `cas inspect --model M --points P [--method ls|minimax] [--json]`: zones of the finished
//!   faces.
//! - `cas model --list` lists the catalog models; `cas model NAME` prints one as JSON.
//! - `cas localize --model MODEL.json --points POINTS.csv [--algorithm …] [--init INIT.json]
//!   [--global] [--max-iterations N] [--tolerance DELTA] [--json] [--contact-face FACE
//!   [--table-height Z]] [--ball-radius A] [--symmetry auto|none]` localizes measured points (in
//!   2.5D with a contact face; on SE(3)/G0 with tsl, fsl, stsl, sfsl).
//!
//! With `--confidence C` the result gains the error bounds (`reliability`) and the tolerance
//! zones of the finished faces (`faces`); `--require-translation D` and `--require-rotation-deg
//! A` make a result whose bounds (either method) exceed the requirement exit with status 3.
//!
//! Bad input exits with status 2 and a one-line message on stderr naming the file, line and
//! problem. A run that diverges or is degenerate is a result (exit 0, `status` says so).

use clap::{Parser, Subcommand};
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{localize, LocalizeOptions, LocalizeResult, Problem, RelativeTest};
use machine::demo::{report_json, report_text, run_demo, write_outputs, DemoOptions};
use machine::io::{parse_points, parse_pose, pose_json};
use machine::pipeline::{Stage, StageObserver};
use machine::plan::{face_plan, Sampling};
use machine::toolpath::cl::transform_cl;
use machine::toolpath::gcode::transform_gcode;
use machine::toolpath::ToolpathOptions;
use serde_json::json;
use serde_json::Value;
use std::process::ExitCode;
use surfaces::{catalog, Model};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions, SymmetricResult, Symmetry};
use tolerance::{reliability, tolerance_zones, FaceZone, Reliability};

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

// One value per run: the size difference between the variants costs nothing.
#[allow(clippy::large_enum_variant)]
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
    /// The computer-aided setup on a simulated machine: a workpiece clamped at a hidden pose,
    /// probed, localized with stylus compensation, its bounds checked (adaptive probing), and
    /// its sample toolpath transformed.
    Demo {
        /// The catalog workpiece.
        #[arg(long, default_value = "turbine-blade")]
        workpiece: String,
        /// The seed of the hidden pose, the operator's guess and the noise.
        #[arg(long, default_value_t = 2026)]
        seed: u64,
        /// Probe noise σ (mm).
        #[arg(long, default_value_t = 0.002)]
        noise: f64,
        /// Stylus ball radius (mm).
        #[arg(long, default_value_t = 1.0)]
        stylus_radius: f64,
        /// Directory for report.json, deviations.svg, convergence.svg and the toolpath.
        #[arg(long, default_value = "cas-demo-out")]
        out: String,
        /// Print report.json on stdout instead of the readable report.
        #[arg(long)]
        json: bool,
    },
    /// Plan probe points on a face: CSV of points, outward normals and approach starts (machine
    /// frame by --init, model frame without).
    ProbePlan {
        /// The model JSON file (or a catalog model name).
        #[arg(long)]
        model: String,
        /// The face id.
        #[arg(long)]
        face: String,
        /// The grid, e.g. 4x3.
        #[arg(long)]
        grid: String,
        /// The pose estimate: a JSON object with a `transform` field.
        #[arg(long)]
        init: Option<String>,
        /// Approach clearance outside the material.
        #[arg(long, default_value_t = 5.0)]
        clearance: f64,
    },
    /// Rewrite a part program (G-code, or CL data as .csv) in the machine frame of a result.
    Toolpath {
        /// A JSON object with a `transform` field (e.g. the output of cas localize --json).
        #[arg(long)]
        transform: String,
        /// The program in the model frame.
        #[arg(long = "in")]
        input: String,
        /// Where to write the program in the machine frame.
        #[arg(long)]
        out: String,
        /// Chordal tolerance of linearized arcs (program units).
        #[arg(long, default_value_t = 0.001)]
        chord_tol: f64,
        /// Decimals of the coordinates written.
        #[arg(long, default_value_t = 4)]
        decimals: usize,
    },
    /// Hybrid localization/envelopment of a partially machined part (thesis Fig. 4.3,
    /// Algorithm 12): fit the finished faces, keep every unfinished face's allowance, check
    /// tolerances.
    Hybrid {
        /// The model JSON file (or a catalog model name); roles, allowances and tolerances come
        /// from it.
        #[arg(long)]
        model: String,
        /// The measured points (CSV as for cas localize).
        #[arg(long)]
        points: String,
        /// ls (least squares and envelopment) or minimax (minimum zone and machinability).
        #[arg(long, default_value = "ls", value_parser = ["ls", "minimax"])]
        method: String,
        /// Initial pose: a JSON object with a `transform` field.
        #[arg(long)]
        init: Option<String>,
        /// Print exactly one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Form and profile zones of the finished faces after the matching localization
    /// (least squares or minimum zone).
    Inspect {
        /// The model JSON file (or a catalog model name).
        #[arg(long)]
        model: String,
        /// The measured points (CSV as for cas localize); points on unfinished faces are ignored.
        #[arg(long)]
        points: String,
        /// ls or minimax.
        #[arg(long, default_value = "ls", value_parser = ["ls", "minimax"])]
        method: String,
        /// Print exactly one JSON object on stdout.
        #[arg(long)]
        json: bool,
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
        /// Report the reliability of the result at this confidence (0 < C < 1, e.g. 0.99): the
        /// thesis's F-test bounds and the covariance bounds of the translation and rotation
        /// errors, and the least-squares tolerance zones of the finished faces.
        #[arg(long)]
        confidence: Option<f64>,
        /// Exit with status 3 (after printing the result) when a translation bound exceeds this
        /// (model units); implies --confidence 0.99 unless given.
        #[arg(long)]
        require_translation: Option<f64>,
        /// Exit with status 3 (after printing the result) when a rotation bound exceeds this
        /// (degrees); implies --confidence 0.99 unless given.
        #[arg(long)]
        require_rotation_deg: Option<f64>,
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

/// The reliability request of `cas localize`.
struct Check {
    confidence: Option<f64>,
    translation: Option<f64>,
    rotation_deg: Option<f64>,
}

/// The reliability and the zones of a result.
struct Extra {
    reliability: Reliability,
    zones: Vec<FaceZone>,
    met: bool,
}

impl Check {
    fn evaluate(
        &self,
        problem: &Problem,
        r: &LocalizeResult,
        g0: &lie::Subalgebra<f64>,
    ) -> Result<Option<Extra>, Failure> {
        let Some(c) = self.confidence else {
            return Ok(None);
        };
        let rel = reliability(problem, &r.pose, g0, c)
            .map_err(|e| Failure(2, format!("cannot bound the errors: {e}")))?;
        let zones = tolerance_zones(problem, &r.pose).map_err(|e| Failure(2, e.to_string()))?;
        let worst_t = rel
            .f_test
            .translation_bound
            .max(rel.covariance.bounds.translation_bound);
        let worst_r = rel
            .f_test
            .rotation_bound_deg
            .max(rel.covariance.bounds.rotation_bound_deg);
        let met = self.translation.is_none_or(|d| worst_t <= d)
            && self.rotation_deg.is_none_or(|a| worst_r <= a);
        Ok(Some(Extra {
            reliability: rel,
            zones,
            met,
        }))
    }

    fn exit_code(&self, extra: Option<&Extra>) -> u8 {
        match extra {
            Some(e) if !e.met => 3,
            _ => 0,
        }
    }
}

/// A finite number, or null (an unbounded error).
fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn bounds_json(b: &tolerance::Bounds) -> Value {
    json!({
        "translation_bound": num(b.translation_bound),
        "rotation_bound_deg": num(b.rotation_bound_deg),
        "worst_translation_direction": b.worst_translation_direction.as_slice(),
        "worst_rotation_axis": b.worst_rotation_axis.as_slice(),
    })
}

fn extra_json(e: &Extra) -> (Value, Value) {
    let r = &e.reliability;
    let mut cov = bounds_json(&r.covariance.bounds);
    let m = &r.covariance.matrix;
    cov["matrix"] = json!((0..6)
        .map(|i| (0..6).map(|j| m[(i, j)]).collect::<Vec<f64>>())
        .collect::<Vec<_>>());
    cov["sigma"] = json!(r.covariance.sigma);
    let rel = json!({
        "confidence": r.confidence,
        "dof": r.dof,
        "determined": r.determined,
        "determined_only": r.determined_only,
        "f_test": bounds_json(&r.f_test),
        "covariance": cov,
        "requirements_met": e.met,
    });
    let faces: Vec<Value> = e
        .zones
        .iter()
        .map(|z| {
            json!({
                "id": z.id, "points": z.points, "min": z.min, "max": z.max,
                "form_zone": z.form_zone, "profile_zone": z.profile_zone,
                "tolerance": z.tolerance, "within_tolerance": z.within_tolerance,
            })
        })
        .collect();
    (rel, Value::Array(faces))
}

fn run(cli: Cli) -> Result<u8, Failure> {
    match cli.command {
        Command::Model { list: true, .. } => {
            for n in catalog::NAMES {
                println!("{n}");
            }
            Ok(0)
        }
        Command::Model {
            name: Some(name), ..
        } => {
            let json = catalog::json(&name).map_err(|e| Failure(2, e.to_string()))?;
            println!("{json}");
            Ok(0)
        }
        Command::Model { .. } => Err(Failure(2, "cas model: give a model name or --list".into())),
        Command::Demo {
            workpiece,
            seed,
            noise,
            stylus_radius,
            out,
            json,
        } => {
            let options = {
                let mut o = DemoOptions::default();
                o.workpiece = workpiece;
                o.seed = seed;
                o.noise = noise;
                o.stylus_radius = stylus_radius;
                o
            };
            struct Progress;
            impl StageObserver for Progress {
                fn stage(&mut self, s: &Stage) {
                    eprintln!(
                        "cas demo: {:<12} done: {} points, {:.1} ms",
                        s.name,
                        s.points,
                        s.seconds * 1e3
                    );
                }
            }
            let run =
                run_demo(&options, Some(&mut Progress)).map_err(|e| Failure(2, e.to_string()))?;
            let files = write_outputs(&run, &options, std::path::Path::new(&out))
                .map_err(|e| Failure(2, format!("{out}: cannot write: {e}")))?;
            if json {
                println!("{}", report_json(&run, &options));
            } else {
                print!("{}", report_text(&run, &options));
                for f in files {
                    println!("  wrote {}", f.display());
                }
            }
            Ok(0)
        }
        Command::Hybrid {
            model,
            points,
            method,
            init,
            json,
        } => {
            let m = load_model(&model)?;
            let measurements =
                parse_points(&input(&points)?, &points).map_err(|e| Failure(2, e.to_string()))?;
            let problem =
                Problem::new(m, &measurements).map_err(|e| Failure(2, format!("{points}: {e}")))?;
            let start = match &init {
                Some(path) => {
                    parse_pose(&input(path)?, path).map_err(|e| Failure(2, e.to_string()))?
                }
                None => problem.initial_pose(),
            };
            let method = envelope::hybrid::Method::from_name(&method)
                .ok_or_else(|| Failure(2, format!("unknown method '{method}'")))?;
            let r = envelope::hybrid::hybrid(&problem, method, &start)
                .map_err(|e| Failure(2, e.to_string()))?;
            let faces: Vec<Value> = r
                .faces
                .iter()
                .map(|f| {
                    let mut v = json!({
                        "id": f.id, "role": f.role.as_str(), "points": f.points,
                        "min": f.min, "max": f.max, "zone": f.zone, "met": f.met,
                    });
                    let key = if f.role == surfaces::Role::Finished {
                        "tolerance"
                    } else {
                        "allowance"
                    };
                    v[key] = json!(f.limit);
                    v
                })
                .collect();
            let free: Vec<Vec<f64>> = r
                .free_twists
                .iter()
                .map(|t| t.to_vector().iter().copied().collect())
                .collect();
            if json {
                println!(
                    "{}",
                    json!({
                        "representative": pose_json(&r.representative),
                        "transform": pose_json(&r.pose),
                        "status": r.status.as_str(),
                        "free_twists": free,
                        "faces": faces,
                        "min_clearance": r.min_clearance,
                        "violated": r.violated,
                    })
                );
            } else {
                println!("status      {}", r.status.as_str());
                let p = r.pose.translation();
                let (y, pi, ro) = r.pose.rotation().yaw_pitch_roll();
                println!(
                    "transform   yaw {:.6}°  pitch {:.6}°  roll {:.6}°  p = ({:.6}, {:.6}, {:.6})",
                    y.to_degrees(),
                    pi.to_degrees(),
                    ro.to_degrees(),
                    p.x,
                    p.y,
                    p.z
                );
                if let Some(c) = r.min_clearance {
                    println!("clearance   smallest stock beyond the allowance {c:.6}");
                }
                for f in &r.faces {
                    println!(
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
            }
            Ok(0)
        }
        Command::Inspect {
            model,
            points,
            method,
            json,
        } => {
            let m = load_model(&model)?;
            let measurements =
                parse_points(&input(&points)?, &points).map_err(|e| Failure(2, e.to_string()))?;
            let finished: Vec<localize::Measurement> = measurements
                .into_iter()
                .filter(|p| {
                    m.face(&p.face)
                        .map(|f| f.role() == surfaces::Role::Finished)
                        .unwrap_or(true)
                })
                .collect();
            let problem =
                Problem::new(m, &finished).map_err(|e| Failure(2, format!("{points}: {e}")))?;
            let ls = symmetric_localize(
                &problem,
                Algorithm::Sfsl,
                &problem.initial_pose(),
                &SymmetricOptions::default(),
                None,
            )
            .map_err(|e| Failure(2, e.to_string()))?;
            let (pose, zones) = if method == "minimax" {
                tolerance::minimum_zones(&problem, &ls.representative)
                    .map_err(|e| Failure(2, e.to_string()))?
            } else {
                (
                    ls.representative,
                    tolerance_zones(&problem, &ls.representative)
                        .map_err(|e| Failure(2, e.to_string()))?,
                )
            };
            if json {
                let faces: Vec<Value> = zones
                    .iter()
                    .map(|z| {
                        json!({
                            "id": z.id, "points": z.points, "min": z.min, "max": z.max,
                            "form_zone": z.form_zone, "profile_zone": z.profile_zone,
                            "tolerance": z.tolerance, "within_tolerance": z.within_tolerance,
                        })
                    })
                    .collect();
                println!(
                    "{}",
                    json!({"method": method, "transform": pose_json(&pose), "faces": faces})
                );
            } else {
                println!("method      {method}");
                for z in &zones {
                    println!(
                        "face {:<14} {:>4} points  form {:.6}  profile {:.6}{}",
                        z.id,
                        z.points,
                        z.form_zone,
                        z.profile_zone,
                        match z.within_tolerance {
                            Some(true) => "  within tolerance",
                            Some(false) => "  OUT OF TOLERANCE",
                            None => "",
                        }
                    );
                }
            }
            Ok(0)
        }
        Command::ProbePlan {
            model,
            face,
            grid,
            init,
            clearance,
        } => {
            let m = load_model(&model)?;
            let index = m
                .face_index(&face)
                .ok_or_else(|| Failure(2, format!("{model}: no face '{face}'")))?;
            let (nu, nv) = grid
                .split_once(['x', 'X'])
                .and_then(|(a, b)| {
                    Some((
                        a.trim().parse::<usize>().ok()?,
                        b.trim().parse::<usize>().ok()?,
                    ))
                })
                .filter(|(a, b)| *a > 0 && *b > 0)
                .ok_or_else(|| {
                    Failure(
                        2,
                        format!("--grid {grid}: expected NxM with positive N and M, e.g. 4x3"),
                    )
                })?;
            if !(clearance > 0.0 && clearance.is_finite()) {
                return Err(Failure(
                    2,
                    format!("--clearance {clearance}: must be a positive number"),
                ));
            }
            let pose = match &init {
                Some(path) => {
                    parse_pose(&input(path)?, path).map_err(|e| Failure(2, e.to_string()))?
                }
                None => lie::SE3::identity(),
            };
            let solvers: Vec<homing::HomeSurface> =
                m.faces().iter().map(homing::HomeSurface::new).collect();
            let plan = face_plan(&m, &solvers, index, Sampling::Grid(nu, nv), 0.1, clearance);
            println!("x,y,z,nx,ny,nz,start_x,start_y,start_z,face");
            for (k, p) in plan.iter().enumerate() {
                let x = pose.act_point(&p.point);
                let n = pose.rotation().act(&p.normal);
                let r = p.request(&pose, 0.0, k);
                println!(
                    "{:.6},{:.6},{:.6},{:.9},{:.9},{:.9},{:.6},{:.6},{:.6},{face}",
                    x.x, x.y, x.z, n.x, n.y, n.z, r.start.x, r.start.y, r.start.z
                );
            }
            Ok(0)
        }
        Command::Toolpath {
            transform,
            input: program,
            out,
            chord_tol,
            decimals,
        } => {
            let pose = parse_pose(&input(&transform)?, &transform)
                .map_err(|e| Failure(2, e.to_string()))?;
            let text = input(&program)?;
            let options = ToolpathOptions::new(chord_tol, decimals);
            let result = if program.to_ascii_lowercase().ends_with(".csv") {
                transform_cl(&text, &pose, &options)
            } else {
                transform_gcode(&text, &pose, &options)
            }
            .map_err(|e| Failure(2, format!("{program}: {e}")))?;
            std::fs::write(&out, result)
                .map_err(|e| Failure(2, format!("{out}: cannot write: {e}")))?;
            Ok(0)
        }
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
            confidence,
            require_translation,
            require_rotation_deg,
        } => {
            for (name, v) in [
                ("--require-translation", require_translation),
                ("--require-rotation-deg", require_rotation_deg),
            ] {
                if let Some(x) = v {
                    if !(x.is_finite() && x > 0.0) {
                        return Err(Failure(
                            2,
                            format!("{name} {x}: the requirement must be a positive number"),
                        ));
                    }
                }
            }
            let confidence = match confidence {
                Some(c) if !(c > 0.0 && c < 1.0) => {
                    return Err(Failure(
                        2,
                        format!(
                            "--confidence {c}: it must lie strictly between 0 and 1 (e.g. 0.99)"
                        ),
                    ));
                }
                Some(c) => Some(c),
                None if require_translation.is_some() || require_rotation_deg.is_some() => {
                    Some(0.99)
                }
                None => None,
            };
            let check = Check {
                confidence,
                translation: require_translation,
                rotation_deg: require_rotation_deg,
            };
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
                let o = SymmetricOptions::new()
                    .with_local(options.clone().with_relative_test(RelativeTest::Change))
                    .with_symmetry(if symmetry == "none" {
                        Symmetry::None
                    } else {
                        Symmetry::Auto
                    })
                    .with_ball_radius(ball_radius);
                let r = symmetric_localize(&problem, alg, &start, &o, None)
                    .map_err(|e| Failure(2, e.to_string()))?;
                let mut result = r.run.clone();
                result.pose = r.representative;
                result.free_twists = r.free_twists.clone();
                let g0 = if symmetry == "none" {
                    lie::Subalgebra::trivial(problem.length_scale())
                        .map_err(|e| Failure(2, e.to_string()))?
                } else {
                    problem.symmetry().clone()
                };
                let extra = check.evaluate(&problem, &result, &g0)?;
                report(&result, json, Some(&r), extra.as_ref());
                return Ok(check.exit_code(extra.as_ref()));
            }
            let mut strategy: Box<dyn localize::UpdateStrategy> = match &planar {
                Some(p) => Box::new(p.clone()),
                None => localize::strategies::by_name(&algorithm)
                    .ok_or_else(|| Failure(2, format!("unknown algorithm '{algorithm}'")))?,
            };
            let result: LocalizeResult = if global {
                let g = {
                    let mut o = GlobalOptions::default();
                    o.local = options;
                    o
                };
                global_localize(&problem, strategy.as_mut(), &g)
                    .map_err(|e| Failure(2, e.to_string()))?
                    .best
            } else {
                localize(&problem, strategy.as_mut(), &start, &options, None)
                    .map_err(|e| Failure(2, e.to_string()))?
            };
            let extra = check.evaluate(&problem, &result, problem.symmetry())?;
            report(&result, json, None, extra.as_ref());
            Ok(check.exit_code(extra.as_ref()))
        }
    }
}

/// Prints a result; `symmetric` adds the coset fields (the last iterate, dim G0).
fn report(
    r: &LocalizeResult,
    as_json: bool,
    symmetric: Option<&SymmetricResult>,
    extra: Option<&Extra>,
) {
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
        if let Some(e) = extra {
            let (rel, faces) = extra_json(e);
            out["reliability"] = rel;
            out["faces"] = faces;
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
    if let Some(e) = extra {
        let rel = &e.reliability;
        println!(
            "reliability {:.1}% confidence, {} degrees of freedom{}",
            100.0 * rel.confidence,
            rel.dof,
            if rel.determined_only {
                " (determined directions only)"
            } else {
                ""
            }
        );
        for (name, b) in [
            ("F-test", &rel.f_test),
            ("covariance", &rel.covariance.bounds),
        ] {
            println!(
                "  {name:<10} translation ≤ {:.6}  rotation ≤ {:.6}°",
                b.translation_bound, b.rotation_bound_deg
            );
        }
        for z in &e.zones {
            println!(
                "face {:<12} {:>4} points  deviation [{:+.6}, {:+.6}]  form {:.6}  profile {:.6}{}",
                z.id,
                z.points,
                z.min,
                z.max,
                z.form_zone,
                z.profile_zone,
                match z.within_tolerance {
                    Some(true) => "  within tolerance",
                    Some(false) => "  OUT OF TOLERANCE",
                    None => "",
                }
            );
        }
        if !e.met {
            println!("requirement NOT met: a bound exceeds the required accuracy (exit status 3)");
        }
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
        Ok(code) => ExitCode::from(code),
        Err(Failure(code, message)) => {
            eprintln!("cas: {message}");
            ExitCode::from(code)
        }
    }
}
