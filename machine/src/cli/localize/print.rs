//! The result of a run on the streams: the JSON document or the text, and the report page.

use super::args::Args;
use super::check::{reliability_json, Extra};
use super::fit::Search;
use crate::cli::output::{LocalizeJson, RobustJson};
use crate::cli::streams::{print, print_json, Failure, Streams};
use localize::{LocalizeResult, Problem, Status};
use std::fmt::Write as _;
use symmetric::SymmetricResult;

/// `--report`: the page of the result, with the bounds already computed for `--confidence`, or
/// at 0.99 without it (none for a diverged run). `measured` is the problem as read: the page
/// counts the points at the faces the fit ended with, but for its outliers (shown apart).
pub(super) fn page(
    a: &Args,
    measured: &Problem,
    r: &LocalizeResult,
    extra: Option<&Extra>,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let Some(out) = &a.report else {
        return Ok(());
    };
    let mut factors = r.weights.clone();
    for &i in &r.outliers {
        if let Some(f) = factors.get_mut(i) {
            *f = 0.0;
        }
    }
    let kept = measured
        .labelled_as(&r.faces, Some(&factors))
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let problem = &kept;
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
        (&[], &[]),
        outlier_points(measured.points(), r),
        io,
    )
}

/// `--qif`: the result as a QIF document: each point at the face the fit ended with, its
/// residual as its deviation, the pose, and the run's status, algorithm, iterations and
/// bounds as attributes.
pub(super) fn qif(
    a: &Args,
    measured: &Problem,
    r: &LocalizeResult,
    extra: Option<&Extra>,
) -> Result<(), Failure> {
    let Some(out) = &a.qif else {
        return Ok(());
    };
    let mut ins = crate::qif::Inspection::new("cas localize")
        .with_model(measured.model(), &a.input.model)
        .with_points(
            measured.points().to_vec(),
            r.faces.iter().map(|&f| Some(f)).collect(),
        )
        .with_deviations(r.residuals.clone())
        .with_pose(r.pose)
        .with_attribute("status", r.status.as_str())
        .with_attribute("algorithm", &r.algorithm)
        .with_attribute("iterations", r.iterations)
        .with_attribute("rms", r.rms());
    if let Some(rel) = extra.and_then(|e| e.reliability.as_ref()) {
        ins = ins
            .with_attribute("confidence", rel.confidence)
            .with_attribute("translation_bound", rel.f_test.translation_bound)
            .with_attribute("rotation_bound_deg", rel.f_test.rotation_bound.to_degrees());
    }
    crate::cli::qif::write_file(out, &ins)
}

/// The points a weighted fit left out, as the report shows them: in the model frame, at the
/// face the fit ended with, with their residual there.
fn outlier_points(
    measured: &[nalgebra::Vector3<f64>],
    r: &LocalizeResult,
) -> Vec<crate::report::ReportPoint> {
    r.outliers
        .iter()
        .filter_map(|&i| {
            Some(crate::report::ReportPoint::new(
                r.pose.inverse_act_point(measured.get(i)?),
                *r.faces.get(i)?,
                *r.residuals.get(i)?,
            ))
        })
        .collect()
}

/// What a run prints besides the result itself.
pub(super) struct Extras<'a> {
    /// The bounds and zones (`--confidence`).
    pub(super) check: Option<&'a Extra>,
    /// The weighting stage's fields (`--robust`, `--trim`, `--max-distance`).
    pub(super) robust: Option<RobustJson<'a>>,
    /// Points without faces: the model, for the face ids of the assignment.
    pub(super) assignment: Option<&'a surfaces::Model>,
    /// `--global`: the search.
    pub(super) search: Option<&'a Search>,
    /// `--lock`: the locked motions and their frame.
    pub(super) lock: Option<(&'a [String], &'static str)>,
    /// Why the converged pose is not to be trusted (outliers, units): the exit status is 4.
    pub(super) warnings: &'a [String],
}

/// Prints a result with its extras: one JSON object, or the text.
pub(super) fn report_all(
    io: &mut Streams<'_>,
    r: &LocalizeResult,
    as_json: bool,
    symmetric: Option<&SymmetricResult>,
    x: Extras<'_>,
) -> Result<(), Failure> {
    if as_json {
        let mut doc = serde_json::to_value(document(r, symmetric, x.check, x.robust))
            .map_err(|e| Failure(1, format!("cannot write the result as JSON: {e}")))?;
        if let Some(model) = x.assignment {
            let faces: Vec<&str> = r.faces.iter().map(|&f| model.faces()[f].id()).collect();
            let counts: std::collections::BTreeMap<String, usize> =
                localize::UnlabelledResult::counts_of(model, &r.faces)
                    .into_iter()
                    .collect();
            doc["assignment"] = serde_json::json!(faces);
            doc["assignment_counts"] = serde_json::json!(counts);
            doc["assignment_rounds"] = r.iterations.into();
        }
        if let Some(g) = x.search {
            let candidates: Vec<serde_json::Value> = g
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
        if let Some((locked, frame)) = x.lock {
            doc["lock"] = serde_json::json!({"locked": locked, "frame": frame});
        }
        doc["warnings"] = serde_json::json!(x.warnings);
        return print_json(io, &doc);
    }
    report(io, r, false, symmetric, x.check, None)?;
    let mut s = String::new();
    if let Some(rj) = &x.robust {
        let _ = writeln!(
            s,
            "robust      {} kernel, scale {:.6}, {} levels, {} points kept, {} outliers{}",
            rj.kernel.unwrap_or("no"),
            rj.scale,
            rj.rounds,
            rj.kept,
            rj.outliers.len(),
            if x.check.is_some() {
                "; the bounds are those of the kept points with their robust weights"
            } else {
                ""
            }
        );
    }
    if let Some(model) = x.assignment {
        s += "assignment  ";
        for (k, n) in localize::UnlabelledResult::counts_of(model, &r.faces) {
            let _ = write!(s, "{k}: {n}  ");
        }
        let _ = writeln!(s, "({} rounds)", r.iterations);
    }
    if let Some((locked, frame)) = x.lock {
        let _ = writeln!(
            s,
            "lock        {} fixed in the {frame} frame",
            locked.join(", ")
        );
    }
    if let Some(g) = x.search.filter(|g| g.ambiguous) {
        let _ = writeln!(
            s,
            "AMBIGUOUS   other poses fit the scan as well (a symmetry of the part, or of the region scanned): this pose is one of {} candidates; see --json global.candidates",
            g.candidates.len()
        );
    }
    for w in x.warnings {
        let _ = writeln!(s, "WARNING     {w} (exit status 4)");
    }
    print(io, &s)
}

/// The JSON document of a result.
fn document<'a>(
    r: &'a LocalizeResult,
    symmetric: Option<&SymmetricResult>,
    extra: Option<&'a Extra>,
    robust: Option<RobustJson<'a>>,
) -> LocalizeJson<'a> {
    LocalizeJson {
        transform: r.pose,
        algorithm: &r.algorithm,
        status: r.status.as_str(),
        reason: r.status.reason(),
        iterations: r.iterations,
        objective: r.objective(),
        rms: r.rms(),
        inlier_rms: robust.is_some().then(|| r.inlier_rms()),
        free_twists: &r.free_twists,
        residuals: &r.residuals,
        g0_dim: symmetric.map(|s| s.g0().dim()),
        last_iterate: symmetric.map(|s| s.run.pose),
        reliability: reliability_json(extra),
        faces: extra.map(|e| e.zones.as_slice()),
        outliers: robust.as_ref().map(|r| r.outliers),
        robust,
    }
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
        return print_json(io, &document(r, symmetric, extra, robust));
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
    if !r.outliers.is_empty() {
        let _ = writeln!(
            s,
            "inliers rms {:.6}  ({} points kept, {} outliers left out)",
            r.inlier_rms(),
            r.residuals.len() - r.outliers.len(),
            r.outliers.len()
        );
    }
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
