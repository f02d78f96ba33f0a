//! Points that name their faces.

use super::args::Args;
use super::check::{local_options, robust_options, Check};
use super::print::{page, report, report_robust};
use crate::cli::args::SymmetryArg;
use crate::cli::output::RobustJson;
use crate::cli::streams::{Failure, Streams};
use crate::io::files::load_pose;
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{localize, robust_localize, LocalizeResult, Problem, Regular, RelativeTest};
use symmetric::{symmetric_localize, Localizer, SymmetricOptions, Symmetry};

/// `cas localize` with points that name their faces: regular, 2.5D (a contact face),
/// symmetric or global, plain or robust.
pub(super) fn run(
    a: &Args,
    model: surfaces::Model,
    measurements: &[localize::Measurement],
    check: &Check,
    io: &mut Streams<'_>,
) -> Result<u8, Failure> {
    let algorithm = a.algorithm.0;
    let symmetric_algorithm = match algorithm {
        Localizer::Symmetric(s) => Some(s),
        _ => None,
    };
    let problem = Problem::new(model, measurements)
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
    let options = local_options(a)?;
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
        page(a, &problem, &result, extra.as_ref(), io)?;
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
    let robust = match robust_options(a, &options)? {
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
    page(a, &problem, &result, extra.as_ref(), io)?;
    Ok(check.exit_code(extra.as_ref()))
}
