//! The one run of `cas localize`: every algorithm (regular, 2.5D, symmetric) on labelled,
//! unlabelled or mixed points, with the weighting stage, a lock and a time limit, from the start,
//! `--init` or the best start of a global search.

use super::args::Args;
use crate::cli::args::SymmetryArg;
use crate::cli::streams::Failure;
use crate::io::files::load_pose;
use lie::SE3;
use localize::global::{global_localize, GlobalOptions};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::{localize, LocalizeOptions, LocalizeResult, Problem, Regular, RelativeTest};
use symmetric::{symmetric_localize, Localizer, SymmetricOptions, SymmetricResult, Symmetry};

/// What the global search found (`--global`).
pub(super) struct Search {
    /// Distinct solutions of the search (pose, RMS), best first; empty for labelled points.
    pub(super) candidates: Vec<(SE3<f64>, f64)>,
    /// Another distinct pose fits as well as the best (a scan of a symmetric part).
    pub(super) ambiguous: bool,
    /// dim G0 of the whole model (scans).
    pub(super) g0_dim: Option<usize>,
    /// Starts tried.
    pub(super) starts: usize,
}

/// The fit of a run.
pub(super) struct Fitted {
    /// The run of the executor (for symmetric algorithms the pose is the coset representative and
    /// the free twists include G0).
    pub(super) result: LocalizeResult,
    /// Symmetric algorithms: the coset result.
    pub(super) symmetric: Option<SymmetricResult>,
    /// `--global`: the search.
    pub(super) search: Option<Search>,
}

/// Runs the localization the arguments ask for on `problem`.
pub(super) fn fit(
    a: &Args,
    problem: &Problem,
    options: &LocalizeOptions,
    observer: &mut dyn localize::Observer,
) -> Result<Fitted, Failure> {
    let algorithm = a.algorithm.0;
    let failed = |e: localize::Error| Failure::input(format!("{}: {e}", a.input.points));
    let unlabelled = !problem.unlabelled().is_empty();
    let planar = planar(a, problem, algorithm, unlabelled)?;
    if a.global && a.init.is_some() {
        return Err(Failure::input(
            "--global searches every orientation: it takes no --init",
        ));
    }
    let (start, search) = if a.global {
        let (s, found) = global_start(a, problem, options, planar.as_ref())?;
        (s, Some(found))
    } else {
        let start = match &a.init {
            Some(path) => load_pose(path)?,
            None => match &planar {
                Some(p) => p.frame.initial_pose(problem),
                None if unlabelled => centroid_start(problem),
                None => problem.initial_pose(),
            },
        };
        (start, None)
    };
    if let Localizer::Symmetric(alg) = algorithm {
        // The library's defaults (the paper's two-sided relative test), with the user's δ1,
        // iteration limit, weighting, lock and time limit.
        let local = options.clone().with_relative_test(RelativeTest::Change);
        let o = SymmetricOptions::new()
            .with_local(local)
            .with_symmetry(match a.symmetry {
                SymmetryArg::None => Symmetry::None,
                SymmetryArg::Auto => Symmetry::Auto,
            })
            .with_ball_radius(a.ball_radius);
        let r = symmetric_localize(problem, alg, &start, &o, Some(observer))
            .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
        let mut result = r.run.clone();
        result.pose = r.representative;
        result.free_twists = r.free_twists.clone();
        return Ok(Fitted {
            result,
            symmetric: Some(r),
            search,
        });
    }
    let mut strategy: Box<dyn localize::UpdateStrategy> = match (planar, algorithm) {
        (Some(p), _) => Box::new(p),
        (None, Localizer::Regular(r)) => r.strategy(),
        (None, other) => return Err(Failure::input(format!("unknown algorithm '{other}'"))),
    };
    let result =
        localize(problem, strategy.as_mut(), &start, options, Some(observer)).map_err(failed)?;
    Ok(Fitted {
        result,
        symmetric: None,
        search,
    })
}

/// The 2.5D strategy of `--contact-face`, if given.
fn planar(
    a: &Args,
    problem: &Problem,
    algorithm: Localizer,
    unlabelled: bool,
) -> Result<Option<Planar>, Failure> {
    let Some(face) = &a.contact_face else {
        return Ok(None);
    };
    if unlabelled {
        return Err(Failure::input(format!(
            "{}: points without a face do not combine with --contact-face (the contact face is found from the labelled points); label the points or drop the option",
            a.input.points
        )));
    }
    let kind = match algorithm {
        Localizer::Regular(Regular::Variational) => PlanarKind::Variational,
        Localizer::Regular(Regular::Tangent) => PlanarKind::Tangent,
        Localizer::Regular(Regular::HongTan) => PlanarKind::HongTan,
        other => {
            return Err(Failure::input(format!(
                "--contact-face: 2.5D localization has the variational, tangent and hong-tan updates, not '{other}'; for a symmetric part on a table use --lock z,rx,ry --lock-frame machine"
            )))
        }
    };
    let frame = PlanarFrame::new(problem, face, a.table_height)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    Ok(Some(Planar::new(kind, frame)))
}

/// The best start of the global search: least squares from many orientations (the weighting
/// stage and the lock apply to the run from the best, not to the search).
fn global_start(
    a: &Args,
    problem: &Problem,
    options: &LocalizeOptions,
    planar: Option<&Planar>,
) -> Result<(SE3<f64>, Search), Failure> {
    let failed = |e: localize::Error| Failure::input(format!("{}: {e}", a.input.points));
    let mut search_options = options.clone();
    search_options.weighting = None;
    search_options.lock = None;
    // The search runs the chosen regular update (Hong-Tan for the symmetric algorithms).
    let mut strategy: Box<dyn localize::UpdateStrategy> = match (planar, a.algorithm.0) {
        (Some(p), _) => Box::new(p.clone()),
        (None, Localizer::Regular(r)) => r.strategy(),
        (None, _) => Regular::HongTan.strategy(),
    };
    if problem.unlabelled().is_empty() {
        let g = GlobalOptions::new().with_local(search_options);
        let found = global_localize(problem, strategy.as_mut(), &g).map_err(failed)?;
        return Ok((
            found.best.pose,
            Search {
                candidates: Vec::new(),
                ambiguous: false,
                g0_dim: None,
                starts: found.tried,
            },
        ));
    }
    let g = localize::localize_scan_global(
        problem.model(),
        &problem.measurements(),
        strategy.as_mut(),
        &search_options,
        100,
    )
    .map_err(failed)?;
    Ok((
        g.best.fit.pose,
        Search {
            candidates: g.candidates,
            ambiguous: g.ambiguous,
            g0_dim: Some(g.g0_dim),
            starts: g.starts,
        },
    ))
}

/// Without a start for points without faces: no rotation, the points' centroid on the model's
/// (the mean of its bounded faces' mid-points). A scan far from that needs --init or --global.
fn centroid_start(problem: &Problem) -> SE3<f64> {
    let mids: Vec<nalgebra::Vector3<f64>> = problem
        .model()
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
    SE3::from_parts(
        lie::SO3::identity(),
        centre(problem.points()) - centre(&mids),
    )
}
