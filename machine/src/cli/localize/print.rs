//! The result of a run on the streams: the JSON document or the text, and the report page.

use super::args::Args;
use super::check::{reliability_json, Extra};
use crate::cli::output::{LocalizeJson, RobustJson};
use crate::cli::streams::{print, print_json, Failure, Streams};
use localize::{LocalizeResult, Problem, Status};
use std::fmt::Write as _;
use symmetric::SymmetricResult;

/// `--report`: the page of the result, with the bounds already computed for `--confidence`, or
/// at 0.99 without it (none for a diverged run).
pub(super) fn page(
    a: &Args,
    problem: &Problem,
    r: &LocalizeResult,
    extra: Option<&Extra>,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let Some(out) = &a.report else {
        return Ok(());
    };
    use crate::cli::report::{write_page, Bounds, Run};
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

/// [`report`] with the robust estimation's fields.
pub(super) fn report_robust(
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
pub(super) fn report(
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
            reliability: reliability_json(extra),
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
                crate::cli::output::tolerance_verdict(z.within_tolerance)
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
