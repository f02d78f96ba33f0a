//! `cas localize --model M --points P.csv [--algorithm A] [--init POSE.json] [--global]
//! [--max-iterations N] [--tolerance δ] [--json] [--contact-face F [--table-height Z]]
//! [--ball-radius α] [--symmetry auto|none] [--confidence C] [--require-translation D]
//! [--require-rotation-deg A] [--robust KERNEL[:SCALE] [--robust-constant C]] [--trim F]
//! [--max-distance D] [--format csv|xyz|ply] [--report R.html]`: localizes measured points (in 2.5D with a contact face; on
//! SE(3)/G0 with tsl, fsl, stsl, sfsl). With `--confidence` the result gains the error bounds
//! (`reliability`) and the tolerance zones of the finished faces (`faces`); a requirement that
//! a bound exceeds makes the exit status 3. With `--robust`, `--trim` or `--max-distance` the fit is
//! robust ([`localize::robust`]): the result gains `robust` (kernel, scale, rounds, kept,
//! outliers, weights), `outliers` (indices), and the bounds are those of the kept points with
//! their robust weights. Points without a face add `assignment` (the face of every point).

use super::args::{AlgorithmArg, SymmetryArg};
use super::output::{LocalizeJson, ReliabilityJson, RobustJson};
use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{load_model, load_pose, load_scan_points};
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{
    localize, robust_localize, Kernel, LocalizeOptions, LocalizeResult, Problem, Regular,
    RelativeTest, RobustOptions, Status,
};
use serde_json::Value;
use std::fmt::Write as _;
use symmetric::{symmetric_localize, Localizer, SymmetricOptions, SymmetricResult, Symmetry};
use tolerance::{reliability, tolerance_zones, FaceZone, Reliability};

/// The arguments of `cas localize`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: super::args::Inputs,
    /// The update strategy.
    #[arg(long, default_value = "hong-tan")]
    algorithm: AlgorithmArg,
    /// Symmetric localization (tsl, fsl, stsl, sfsl): the ball radius α of the
    /// ball-constrained step, in model units (the largest RMS displacement of the points per
    /// iteration); with fsl it gives FSL with bound constraints. Default for sfsl: half the
    /// RMS distance of the points from their centroid.
    #[arg(long, allow_hyphen_values = true)]
    ball_radius: Option<f64>,
    /// Symmetric localization: `auto` derives G0 from the measured faces; `none` localizes on
    /// all of SE(3) and reports the symmetric motions as degenerate.
    #[arg(long, value_enum, default_value = "auto")]
    symmetry: SymmetryArg,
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
    /// Also write the inspection report of the result to this HTML file (as `cas report`).
    #[arg(long)]
    report: Option<String>,
    /// Robust estimation by iteratively reweighted least squares with this M-estimator,
    /// `KERNEL[:SCALE]`: huber, cauchy, tukey or geman-mcclure, with the scale s in model units
    /// (default: the MAD of the residuals each round), e.g. `tukey:0.01` (regular algorithms).
    #[arg(long)]
    robust: Option<String>,
    /// The kernel's tuning constant c (default: 1.345, 2.3849, 4.6851, 2.0).
    #[arg(long, allow_hyphen_values = true)]
    robust_constant: Option<f64>,
    /// Keep this fraction (0 < f ≤ 1) of the points with the smallest distances (partial
    /// overlap).
    #[arg(long, allow_hyphen_values = true)]
    trim: Option<f64>,
    /// Exclude the points farther than this from their faces (a distance gate).
    #[arg(long, allow_hyphen_values = true)]
    max_distance: Option<f64>,
    /// The points file's format (default: from its extension; .ply and .xyz/.asc scans have no
    /// faces, and each point is assigned to its nearest face).
    #[arg(long, value_enum)]
    format: Option<super::args::FormatArg>,
}

/// The reliability request.
struct Check {
    confidence: Option<f64>,
    translation: Option<f64>,
    rotation_deg: Option<f64>,
}

/// The reliability and the zones of a result (`None` inside: no bound could be formed).
struct Extra {
    reliability: Option<Reliability>,
    zones: Vec<FaceZone>,
    met: bool,
}

impl Check {
    fn from_args(a: &Args) -> Result<Self, Failure> {
        for (name, v) in [
            ("--require-translation", a.require_translation),
            ("--require-rotation-deg", a.require_rotation_deg),
        ] {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    return Err(Failure::input(format!(
                        "{name} {x}: the requirement must be a positive number"
                    )));
                }
            }
        }
        let confidence = match a.confidence {
            Some(c) if !(c > 0.0 && c < 1.0) => {
                return Err(Failure::input(format!(
                    "--confidence {c}: it must lie strictly between 0 and 1 (e.g. 0.99)"
                )));
            }
            Some(c) => Some(c),
            None if a.require_translation.is_some() || a.require_rotation_deg.is_some() => {
                Some(0.99)
            }
            None => None,
        };
        Ok(Self {
            confidence,
            translation: a.require_translation,
            rotation_deg: a.require_rotation_deg,
        })
    }

    fn evaluate(
        &self,
        problem: &Problem,
        r: &LocalizeResult,
        g0: &lie::Subalgebra<f64>,
    ) -> Result<Option<Extra>, Failure> {
        let Some(c) = self.confidence else {
            return Ok(None);
        };
        // A diverged run has no error bounds: its pose is not a localization.
        let rel = if r.status == Status::Diverged {
            None
        } else {
            Some(
                reliability(problem, &r.pose, g0, c)
                    .map_err(|e| Failure::input(format!("cannot bound the errors: {e}")))?,
            )
        };
        let zones = tolerance_zones(problem, &r.pose).map_err(|e| Failure::input(e.to_string()))?;
        let met = match &rel {
            Some(rel) => {
                let worst_t = rel
                    .f_test
                    .translation_bound
                    .max(rel.covariance.bounds.translation_bound);
                let worst_r = rel
                    .f_test
                    .rotation_bound
                    .max(rel.covariance.bounds.rotation_bound)
                    .to_degrees();
                self.translation.is_none_or(|d| worst_t <= d)
                    && self.rotation_deg.is_none_or(|a| worst_r <= a)
            }
            None => self.translation.is_none() && self.rotation_deg.is_none(),
        };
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

/// Runs `cas localize`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let check = Check::from_args(&a)?;
    let algorithm = a.algorithm.0;
    let symmetric_algorithm = match algorithm {
        Localizer::Symmetric(s) => Some(s),
        _ => None,
    };
    if symmetric_algorithm.is_none() && a.ball_radius.is_some() {
        return Err(Failure::input(format!(
            "--ball-radius applies to the symmetric algorithms fsl and sfsl, not '{algorithm}'"
        )));
    }
    if symmetric_algorithm.is_some()
        && (a.robust.is_some() || a.trim.is_some() || a.max_distance.is_some())
    {
        return Err(Failure::input(format!(
            "--algorithm {algorithm}: robust estimation (--robust, --trim, --max-distance) runs with the regular algorithms (variational, tangent, icp, menq, hong-tan)"
        )));
    }
    if symmetric_algorithm.is_some() && (a.global || a.contact_face.is_some()) {
        return Err(Failure::input(format!(
            "--algorithm {algorithm}: symmetric localization does not take --global or --contact-face; use a regular algorithm (variational, tangent, icp, menq, hong-tan) for those"
        )));
    }
    let model = load_model(&a.input.model)?;
    let measurements = load_scan_points(&a.input.points, a.format)?;
    if measurements.iter().any(|m| m.face.is_empty()) {
        return unlabelled(&a, &model, &measurements, &check, io);
    }
    let problem = Problem::new(model, &measurements)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let planar = match &a.contact_face {
        None => None,
        Some(face) => {
            let kind = match algorithm {
                Localizer::Regular(Regular::Variational) => PlanarKind::Variational,
                Localizer::Regular(Regular::Tangent) => PlanarKind::Tangent,
                Localizer::Regular(Regular::HongTan) => PlanarKind::HongTan,
                other => return Err(Failure::input(format!("--contact-face: 2.5D localization has the variational, tangent and hong-tan updates, not '{other}'"))),
            };
            let frame = PlanarFrame::new(&problem, face, a.table_height)
                .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
            Some(Planar::new(kind, frame))
        }
    };
    let options = local_options(&a)?;
    let start = match &a.init {
        Some(path) => load_pose(path)?,
        None => planar.as_ref().map_or_else(
            || problem.initial_pose(),
            |p| p.frame.initial_pose(&problem),
        ),
    };
    if let Some(alg) = symmetric_algorithm {
        // The library's defaults (the paper's two-sided relative test), with the user's δ1 and
        // iteration limit: the command line and `symmetric_localize` take the same path.
        let mut local = SymmetricOptions::default().local;
        local.max_iterations = options.max_iterations;
        local.relative_decrease = options.relative_decrease;
        let o = SymmetricOptions::new()
            .with_local(local.with_relative_test(RelativeTest::Change))
            .with_symmetry(match a.symmetry {
                SymmetryArg::None => Symmetry::None,
                SymmetryArg::Auto => Symmetry::Auto,
            })
            .with_ball_radius(a.ball_radius);
        let r = symmetric_localize(&problem, alg, &start, &o, None)
            .map_err(|e| Failure::input(e.to_string()))?;
        let mut result = r.run.clone();
        result.pose = r.representative;
        result.free_twists = r.free_twists.clone();
        let g0 = match a.symmetry {
            SymmetryArg::None => lie::Subalgebra::trivial(problem.length_scale())
                .map_err(|e| Failure::input(e.to_string()))?,
            SymmetryArg::Auto => problem.symmetry().clone(),
        };
        let extra = check.evaluate(&problem, &result, &g0)?;
        report(io, &result, a.json, Some(&r), extra.as_ref(), None)?;
        page(&a, &problem, &result, extra.as_ref(), io)?;
        return Ok(check.exit_code(extra.as_ref()));
    }
    let mut strategy: Box<dyn localize::UpdateStrategy> = match (&planar, algorithm) {
        (Some(p), _) => Box::new(p.clone()),
        (None, Localizer::Regular(r)) => r.strategy(),
        (None, other) => return Err(Failure::input(format!("unknown algorithm '{other}'"))),
    };
    let mut result: LocalizeResult = if a.global {
        let g = GlobalOptions::new().with_local(options.clone());
        global_localize(&problem, strategy.as_mut(), &g)
            .map_err(|e| Failure::input(e.to_string()))?
            .best
    } else {
        localize(&problem, strategy.as_mut(), &start, &options, None)
            .map_err(|e| Failure::input(e.to_string()))?
    };
    let robust = match robust_options(&a, &options)? {
        None => None,
        Some(ro) => {
            // From the global fit when there is one, else from the start.
            let from = if a.global { result.pose } else { start };
            let r = robust_localize(&problem, strategy.as_mut(), &from, &ro)
                .map_err(|e| Failure::input(e.to_string()))?;
            result = r.fit.clone();
            result.pose = r.pose;
            result.residuals = r.residuals.clone();
            Some((r, ro.kernel))
        }
    };
    let bounds_problem = robust.as_ref().map_or(&problem, |(r, _)| &r.problem);
    let extra = check.evaluate(bounds_problem, &result, problem.symmetry())?;
    let robust_json = robust.as_ref().map(|(r, k)| RobustJson {
        kernel: k.map(|k| k.as_str()),
        scale: r.scale,
        rounds: r.rounds,
        kept: r.problem.len(),
        outliers: &r.outliers,
        weights: &r.weights,
        bounds_from: "the kept points with their robust weights (treated as known)",
    });
    report_robust(io, &result, a.json, extra.as_ref(), robust_json)?;
    page(&a, &problem, &result, extra.as_ref(), io)?;
    Ok(check.exit_code(extra.as_ref()))
}

/// `--report`: the page of the result, with the bounds already computed for `--confidence`, or
/// at 0.99 without it (none for a diverged run).
fn page(
    a: &Args,
    problem: &Problem,
    r: &LocalizeResult,
    extra: Option<&Extra>,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let Some(out) = &a.report else {
        return Ok(());
    };
    use super::report::{write_page, Bounds, Run};
    let bounds = match (r.status, extra.and_then(|e| e.reliability.as_ref())) {
        (Status::Diverged, _) => Bounds::None("none: the run diverged"),
        (_, Some(rel)) => Bounds::Given(rel),
        (_, None) => Bounds::Compute(a.confidence.unwrap_or(0.99)),
    };
    let options = [
        ("command", "cas localize".to_string()),
        ("model", a.input.model.clone()),
        ("points", a.input.points.clone()),
        ("algorithm", r.algorithm.clone()),
        ("init", a.init.clone().unwrap_or_else(|| "default".into())),
        ("global", a.global.to_string()),
    ];
    write_page(
        out,
        &format!("Localization report: {}", problem.model().name()),
        problem,
        &r.pose,
        Some(Run {
            algorithm: &r.algorithm,
            iterations: r.iterations,
            status: r.status.as_str(),
            history: &r.objective_history,
        }),
        bounds,
        &options,
        &[],
        io,
    )
}

/// The robust options of the arguments, if any was asked for.
fn robust_options(a: &Args, local: &LocalizeOptions) -> Result<Option<RobustOptions>, Failure> {
    if a.robust.is_none() && a.trim.is_none() && a.max_distance.is_none() {
        if a.robust_constant.is_some() {
            return Err(Failure::input("--robust-constant needs --robust KERNEL"));
        }
        return Ok(None);
    }
    let (kernel, scale) = match a.robust.as_deref() {
        None => (None, None),
        Some(text) => {
            let (name, scale) = match text.split_once(':') {
                None => (text, None),
                Some((n, s)) => (
                    n,
                    Some(s.parse::<f64>().map_err(|_| {
                        Failure::input(format!(
                            "--robust {text}: the scale after ':' is not a number (e.g. tukey:0.01)"
                        ))
                    })?),
                ),
            };
            let k = name
                .parse::<Kernel>()
                .map_err(|e| Failure::input(format!("--robust: {e}")))?;
            (Some(k), scale)
        }
    };
    let mut o = RobustOptions::new(kernel).with_local(local.clone());
    o.constant = a.robust_constant;
    o.scale = scale;
    o.trim = a.trim;
    o.gate = a.max_distance;
    Ok(Some(o))
}

/// [`report`] with the robust estimation's fields.
fn report_robust(
    io: &mut Streams<'_>,
    r: &LocalizeResult,
    as_json: bool,
    extra: Option<&Extra>,
    robust: Option<RobustJson<'_>>,
) -> Result<(), Failure> {
    if let (false, Some(rj)) = (as_json, &robust) {
        report(io, r, false, None, extra, None)?;
        let s = format!(
            "robust      {} kernel, scale {:.6}, {} rounds, {} points kept, {} outliers{}\n",
            rj.kernel.unwrap_or("no"),
            rj.scale,
            rj.rounds,
            rj.kept,
            rj.outliers.len(),
            if extra.is_some() {
                "; the bounds are those of the kept points with their robust weights"
            } else {
                ""
            }
        );
        return print(io, &s);
    }
    report(io, r, as_json, None, extra, robust)
}

/// Prints a result; `symmetric` adds the coset fields (the last iterate, dim G0).
fn report(
    io: &mut Streams<'_>,
    r: &LocalizeResult,
    as_json: bool,
    symmetric: Option<&SymmetricResult>,
    extra: Option<&Extra>,
    robust: Option<RobustJson<'_>>,
) -> Result<(), Failure> {
    if as_json {
        let doc = LocalizeJson {
            transform: r.pose,
            algorithm: &r.algorithm,
            status: r.status.as_str(),
            reason: r.status.reason(),
            iterations: r.iterations,
            objective: r.objective(),
            rms: r.rms(),
            free_twists: &r.free_twists,
            residuals: &r.residuals,
            g0_dim: symmetric.map(|s| s.g0().dim()),
            last_iterate: symmetric.map(|s| s.run.pose),
            reliability: extra.and_then(|e| {
                e.reliability.as_ref().map(|rel| ReliabilityJson {
                    reliability: rel,
                    requirements_met: e.met,
                })
            }),
            faces: extra.map(|e| e.zones.as_slice()),
            outliers: robust.as_ref().map(|r| r.outliers),
            robust,
        };
        return print_json(io, &doc);
    }
    let mut s = String::new();
    let (yaw, pitch, roll) = r.pose.rotation().yaw_pitch_roll();
    let p = r.pose.translation();
    let _ = writeln!(s, "algorithm   {}", r.algorithm);
    if let Some(sym) = symmetric {
        let _ = writeln!(
            s,
            "symmetry    dim G0 = {}: the pose is a coset; the transform is its representative",
            sym.g0().dim()
        );
    }
    let _ = writeln!(
        s,
        "status      {} after {} iterations",
        r.status.as_str(),
        r.iterations
    );
    let _ = writeln!(
        s,
        "rotation    yaw {:.6}°  pitch {:.6}°  roll {:.6}°",
        yaw.to_degrees(),
        pitch.to_degrees(),
        roll.to_degrees()
    );
    let _ = writeln!(s, "translation ({:.6}, {:.6}, {:.6})", p.x, p.y, p.z);
    let _ = writeln!(
        s,
        "rms         {:.6}  (objective {:.3e}, {} points)",
        r.rms(),
        r.objective(),
        r.residuals.len()
    );
    for t in &r.free_twists {
        let _ = writeln!(
            s,
            "free twist  v = ({:+.4}, {:+.4}, {:+.4})  ω = ({:+.4}, {:+.4}, {:+.4})",
            t.v.x, t.v.y, t.v.z, t.omega.x, t.omega.y, t.omega.z
        );
    }
    if let Some(e) = extra {
        match &e.reliability {
            Some(rel) => {
                let _ = writeln!(
                    s,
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
                    let _ = writeln!(
                        s,
                        "  {name:<10} translation ≤ {:.6}  rotation ≤ {:.6}°",
                        b.translation_bound,
                        b.rotation_bound.to_degrees()
                    );
                }
            }
            None => {
                let _ = writeln!(
                    s,
                    "reliability none: the run diverged, its pose has no bounds"
                );
            }
        }
        for z in &e.zones {
            let _ = writeln!(
                s,
                "face {:<12} {:>4} points  deviation [{:+.6}, {:+.6}]  form {:.6}  profile {:.6}{}",
                z.id,
                z.points,
                z.min,
                z.max,
                z.form_zone,
                z.profile_zone,
                super::output::tolerance_verdict(z.within_tolerance)
            );
        }
        if !e.met {
            let _ = writeln!(
                s,
                "requirement NOT met: a bound exceeds the required accuracy (exit status 3)"
            );
        }
    }
    print(io, &s)
}

/// The fit of an unlabelled run, plain or robust.
struct Settled<'a> {
    fit: &'a LocalizeResult,
    problem: &'a Problem,
    assignment: &'a [usize],
    counts: &'a [(String, usize)],
    rounds: usize,
}

/// `cas localize` with points that do not name their face: each is assigned to its nearest face
/// at the current pose, re-decided every iteration ([`localize::unlabelled`]).
fn unlabelled(
    a: &Args,
    model: &surfaces::Model,
    measurements: &[localize::Measurement],
    check: &Check,
    io: &mut Streams<'_>,
) -> Result<u8, Failure> {
    let Localizer::Regular(alg) = a.algorithm.0 else {
        return Err(Failure::input(format!(
            "{}: points without a face are localized with the regular algorithms (variational, tangent, icp, menq, hong-tan), not {}",
            a.input.points, a.algorithm.0
        )));
    };
    if a.contact_face.is_some() {
        return Err(Failure::input(format!(
            "{}: points without a face do not combine with --contact-face (a contact face is chosen per labelled point); label the points or drop the option",
            a.input.points
        )));
    }
    if a.global && a.init.is_some() {
        return Err(Failure::input(
            "--global searches every orientation: it takes no --init",
        ));
    }
    let options = local_options(a)?;
    let start = match &a.init {
        Some(path) => load_pose(path)?,
        None => {
            // Without a start: no rotation, the points' centroid on the model's (the mean of
            // its bounded faces' mid-points). A scan far from that needs --init.
            let mids: Vec<nalgebra::Vector3<f64>> = model
                .faces()
                .iter()
                .filter_map(|f| {
                    let d = f.domain();
                    let ok = |i: &surfaces::Interval| i.min.is_finite() && i.max.is_finite();
                    (ok(&d.u) && ok(&d.v))
                        .then(|| f.point(0.5 * (d.u.min + d.u.max), 0.5 * (d.v.min + d.v.max)))
                })
                .collect();
            let centre = |v: &[nalgebra::Vector3<f64>]| {
                v.iter().sum::<nalgebra::Vector3<f64>>() / v.len().max(1) as f64
            };
            let pts: Vec<_> = measurements.iter().map(|m| m.point).collect();
            lie::SE3::from_parts(lie::SO3::identity(), centre(&pts) - centre(&mids))
        }
    };
    let mut strategy = alg.strategy();
    let mut global = None;
    let failed = |e: localize::Error| Failure::input(format!("{}: {e}", a.input.points));
    let robust_opts = robust_options(a, &options)?;
    let plain = if a.global {
        let g =
            localize::localize_scan_global(model, measurements, strategy.as_mut(), &options, 100)
                .map_err(failed)?;
        let best = g.best.clone();
        global = Some(g);
        Some(best)
    } else if robust_opts.is_none() {
        Some(
            localize::localize_unlabelled(model, measurements, strategy.as_mut(), &start, &options)
                .map_err(failed)?,
        )
    } else {
        None
    };
    // Robust: from the global pose when there is one, else from the start.
    let robust = match &robust_opts {
        Some(ro) => {
            let from = plain.as_ref().map_or(start, |p| p.fit.pose);
            Some(
                localize::robust_localize_unlabelled(
                    model,
                    measurements,
                    strategy.as_mut(),
                    &from,
                    ro,
                )
                .map_err(failed)?,
            )
        }
        None => None,
    };
    let r = match (&robust, &plain) {
        (Some(rs), _) => Settled {
            fit: &rs.robust.fit,
            problem: &rs.robust.problem,
            assignment: &rs.assignment,
            counts: &rs.counts,
            rounds: rs.robust.rounds,
        },
        (None, Some(p)) => Settled {
            fit: &p.fit,
            problem: &p.problem,
            assignment: &p.assignment,
            counts: &p.counts,
            rounds: p.rounds,
        },
        (None, None) => unreachable!("a plain fit runs when no robust one does"),
    };
    let ambiguous = global.as_ref().is_some_and(|g| g.ambiguous);
    let mut result = r.fit.clone();
    // The residuals of every point (the fit's problem holds them all, in order; a robust fit's
    // holds the kept points: the robust result has every point's).
    result.residuals = match &robust {
        Some(rs) => rs.robust.residuals.clone(),
        None => r.fit.residuals.clone(),
    };
    let extra = check.evaluate(r.problem, &result, r.problem.symmetry())?;
    let robust_json = robust.as_ref().map(|rs| RobustJson {
        kernel: robust_opts
            .as_ref()
            .and_then(|o| o.kernel)
            .map(|k| k.as_str()),
        scale: rs.robust.scale,
        rounds: rs.robust.rounds,
        kept: rs.robust.problem.len(),
        outliers: &rs.robust.outliers,
        weights: &rs.robust.weights,
        bounds_from: "the kept points with their robust weights (treated as known)",
    });
    if a.json {
        let faces: Vec<&str> = r
            .assignment
            .iter()
            .map(|&f| model.faces()[f].id())
            .collect();
        let counts: std::collections::BTreeMap<&str, usize> =
            r.counts.iter().map(|(k, n)| (k.as_str(), *n)).collect();
        let mut doc = serde_json::to_value(LocalizeJson {
            transform: result.pose,
            algorithm: &result.algorithm,
            status: result.status.as_str(),
            reason: result.status.reason(),
            iterations: result.iterations,
            objective: result.objective(),
            rms: result.rms(),
            free_twists: &result.free_twists,
            residuals: &result.residuals,
            g0_dim: None,
            last_iterate: None,
            reliability: extra.as_ref().and_then(|e| {
                e.reliability.as_ref().map(|rel| ReliabilityJson {
                    reliability: rel,
                    requirements_met: e.met,
                })
            }),
            faces: extra.as_ref().map(|e| e.zones.as_slice()),
            outliers: robust_json.as_ref().map(|r| r.outliers),
            robust: robust_json,
        })
        .map_err(|e| Failure(1, format!("cannot write the result as JSON: {e}")))?;
        doc["assignment"] = serde_json::json!(faces);
        doc["assignment_counts"] = serde_json::json!(counts);
        doc["assignment_rounds"] = r.rounds.into();
        if let Some(g) = &global {
            if g.ambiguous {
                doc["status"] = "ambiguous".into();
                doc["reason"] = "ambiguous".into();
            }
            let candidates: Vec<Value> = g
                .candidates
                .iter()
                .take(8)
                .map(|(p, rms)| serde_json::json!({"transform": p, "rms": rms}))
                .collect();
            doc["global"] = serde_json::json!({
                "ambiguous": g.ambiguous,
                "g0_dim": g.g0_dim,
                "starts": g.starts,
                "candidates": candidates,
            });
        }
        print_json(io, &doc)?;
    } else {
        report_robust(io, &result, false, extra.as_ref(), robust_json)?;
        let mut s = String::from("assignment  ");
        for (k, n) in r.counts {
            let _ = write!(s, "{k}: {n}  ");
        }
        let _ = writeln!(s, "({} rounds)", r.rounds);
        if ambiguous {
            let _ = writeln!(
                s,
                "AMBIGUOUS   other poses fit the scan as well (the part's symmetry): this pose is one of {} candidates; see --json global.candidates",
                global.as_ref().map_or(0, |g| g.candidates.len())
            );
        }
        print(io, &s)?;
    }
    Ok(check.exit_code(extra.as_ref()))
}

/// The local options of the arguments (--max-iterations, --tolerance), validated.
fn local_options(a: &Args) -> Result<LocalizeOptions, Failure> {
    let mut options = LocalizeOptions::default();
    if let Some(n) = a.max_iterations {
        options.max_iterations = n;
    }
    if let Some(t) = a.tolerance {
        options.relative_decrease = t;
    }
    options
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    Ok(options)
}
