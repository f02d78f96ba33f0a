//! Points that do not name their faces: each is assigned to its nearest face at the current
//! pose, re-decided every iteration ([`localize::unlabelled`]).

use super::args::Args;
use super::check::{local_options, reliability_json, robust_options, Check, Extra};
use super::print::report_robust;
use crate::cli::output::{LocalizeJson, RobustJson};
use crate::cli::streams::{print, print_json, Failure, Streams};
use crate::io::files::load_pose;
use localize::{LocalizeResult, Problem};
use serde_json::Value;
use std::fmt::Write as _;
use symmetric::Localizer;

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
pub(super) fn run(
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
        None => centroid_start(model, measurements),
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
        (None, None) => {
            return Err(Failure(
                1,
                "internal error: neither a plain nor a robust fit ran (please report)".into(),
            ))
        }
    };
    let mut result = r.fit.clone();
    // The residuals of every point (the fit's problem holds them all, in order; a robust fit's
    // holds the kept points: the robust result has every point's).
    result.residuals = match &robust {
        Some(rs) => rs.robust.residuals.clone(),
        None => r.fit.residuals.clone(),
    };
    let extra = check.evaluate(r.problem, &result, r.problem.symmetry())?;
    let printed = Printed {
        settled: &r,
        result: &result,
        robust: robust.as_ref(),
        robust_options: robust_opts.as_ref(),
        global: global.as_ref(),
        extra: extra.as_ref(),
    };
    print_result(a, model, &printed, io)?;
    Ok(check.exit_code(extra.as_ref()))
}

/// Without a start: no rotation, the points' centroid on the model's (the mean of its bounded
/// faces' mid-points). A scan far from that needs --init.
fn centroid_start(
    model: &surfaces::Model,
    measurements: &[localize::Measurement],
) -> lie::SE3<f64> {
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

/// What an unlabelled run prints.
struct Printed<'a> {
    settled: &'a Settled<'a>,
    result: &'a LocalizeResult,
    robust: Option<&'a localize::RobustScanResult>,
    robust_options: Option<&'a localize::RobustOptions>,
    global: Option<&'a localize::GlobalScanResult>,
    extra: Option<&'a Extra>,
}

/// The result of an unlabelled run: the JSON document (with the assignment and the global
/// search) or the text.
fn print_result(
    a: &Args,
    model: &surfaces::Model,
    p: &Printed<'_>,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    let (r, result, robust, robust_opts, global, extra) = (
        p.settled,
        p.result,
        p.robust,
        p.robust_options,
        p.global,
        p.extra,
    );
    let ambiguous = global.is_some_and(|g| g.ambiguous);
    let robust_json = robust.map(|rs| RobustJson {
        kernel: robust_opts.and_then(|o| o.kernel).map(|k| k.as_str()),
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
            reliability: reliability_json(extra),
            faces: extra.map(|e| e.zones.as_slice()),
            outliers: robust_json.as_ref().map(|r| r.outliers),
            robust: robust_json,
        })
        .map_err(|e| Failure(1, format!("cannot write the result as JSON: {e}")))?;
        doc["assignment"] = serde_json::json!(faces);
        doc["assignment_counts"] = serde_json::json!(counts);
        doc["assignment_rounds"] = r.rounds.into();
        if let Some(g) = global {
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
        report_robust(io, result, false, extra, robust_json)?;
        let mut s = String::from("assignment  ");
        for (k, n) in r.counts {
            let _ = write!(s, "{k}: {n}  ");
        }
        let _ = writeln!(s, "({} rounds)", r.rounds);
        if ambiguous {
            let _ = writeln!(
                s,
                "AMBIGUOUS   other poses fit the scan as well (the part's symmetry): this pose is one of {} candidates; see --json global.candidates",
                global.map_or(0, |g| g.candidates.len())
            );
        }
        print(io, &s)?;
    }
    Ok(())
}
