//! Points that do not name their face (a scan): the executor's correspondence stage assigns
//! each the nearest face of the whole model at every trial pose, as ICP re-decides its
//! correspondences ([`crate::localize`]). Labelled and unlabelled points mix in one problem (a
//! measurement with an empty `face` is unlabelled). Each re-assignment can only lower
//! Σ w d² (every point moves to a face at least as near), and each accepted step lowers it:
//! the objective decreases monotonically and the assignment, a finite choice, settles. These
//! functions run the executor once and gather the assignment; robust weights are its
//! weighting stage.

use crate::error::{Error, Result};
use crate::{
    localize, LocalizeOptions, LocalizeResult, Measurement, Problem, RobustOptions, RobustResult,
    UpdateStrategy,
};
use lie::{SE3, SO3};
use surfaces::Model;

/// The result of [`localize_unlabelled`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct UnlabelledResult {
    /// The final localization (on the final assignment).
    pub fit: LocalizeResult,
    /// The face index of every point (labelled points keep theirs).
    pub assignment: Vec<usize>,
    /// (face id, number of points) of every face that received points, in model order.
    pub counts: Vec<(String, usize)>,
    /// Iterations of the run (each re-decides the assignment of the unlabelled points).
    pub rounds: usize,
    /// The labelled problem of the final assignment (for bounds and zones).
    pub problem: Problem,
}

impl UnlabelledResult {
    /// The result of a run of the executor on a problem with unlabelled points.
    pub fn of(problem: &Problem, fit: LocalizeResult) -> Result<Self> {
        let counts = Self::counts_of(problem.model(), &fit.faces);
        let labelled = problem.labelled_as(&fit.faces, None)?;
        Ok(Self {
            assignment: fit.faces.clone(),
            counts,
            rounds: fit.iterations,
            problem: labelled,
            fit,
        })
    }
}

impl UnlabelledResult {
    /// (face id, number of points) of every face of `model` that received points of the
    /// assignment `faces`, in model order.
    pub fn counts_of(model: &Model, faces: &[usize]) -> Vec<(String, usize)> {
        let mut n = vec![0usize; model.faces().len()];
        for &f in faces {
            if let Some(c) = n.get_mut(f) {
                *c += 1;
            }
        }
        model
            .faces()
            .iter()
            .zip(n)
            .filter(|(_, c)| *c > 0)
            .map(|(f, c)| (f.id().to_string(), c))
            .collect()
    }
}

/// Localizes `measurements` (an empty `face` marks an unlabelled point) on `model` from
/// `initial` with `strategy`: one run of the executor.
pub fn localize_unlabelled(
    model: &Model,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &LocalizeOptions,
) -> Result<UnlabelledResult> {
    let problem = Problem::new(model.clone(), measurements)?;
    let fit = localize(&problem, strategy, initial, options, None)?;
    UnlabelledResult::of(&problem, fit)
}

/// The result of [`robust_localize_unlabelled`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct RobustScanResult {
    /// The robust fit: the last localization of the kept points with their robust weights, the
    /// final pose, every point's residual and relative weight, the outliers, the scale, the
    /// reweighting iterations (`rounds`) and the weighted problem of the kept points.
    pub robust: RobustResult,
    /// The face index of every point at the final pose (labelled points keep theirs).
    pub assignment: Vec<usize>,
    /// (face id, number of points) of every face that received points, in model order.
    pub counts: Vec<(String, usize)>,
}

/// Robust localization of points that may omit their face: one run of the executor with its
/// correspondence stage (the nearest faces, re-decided at every trial pose) and the weighting
/// stage of `options` (kernel, trim, gate, the scale annealed to a given one:
/// [`crate::weighting`]), as robust ICP re-decides correspondences and weights together.
pub fn robust_localize_unlabelled(
    model: &Model,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &RobustOptions,
) -> Result<RobustScanResult> {
    options.validate()?;
    let problem = Problem::new(model.clone(), measurements)?;
    let fit = localize(&problem, strategy, initial, &options.executor(), None)?;
    let assignment = fit.faces.clone();
    let counts = UnlabelledResult::counts_of(model, &assignment);
    Ok(RobustScanResult {
        robust: RobustResult::of(&problem, fit)?,
        assignment,
        counts,
    })
}

/// The result of [`localize_scan_global`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct GlobalScanResult {
    /// The fine fit of every point from the best start.
    pub best: UnlabelledResult,
    /// The distinct solutions of the coarse pass (pose, residual RMS on the subsample), best
    /// first: poses that differ by more than the model's symmetry G0 allows.
    pub candidates: Vec<(SE3<f64>, f64)>,
    /// True when another distinct pose fits the subsample within 5% of the best RMS: the scan
    /// cannot decide the pose (a part with a discrete symmetry, or a scan of a symmetric region).
    pub ambiguous: bool,
    /// dim G0 of the whole model: the motions no scan can determine (the result is then a coset).
    pub g0_dim: usize,
    /// Starts tried.
    pub starts: usize,
}

/// Localizes a scan from an arbitrary orientation without a start pose: a coarse pass on at most
/// 256 of the points from the principal-axis alignments of the scan with the model (4 proper
/// rotations), the 16 orientations of thesis Table 2.1 and an SO(3) cover of `cover`
/// orientations (each with the centroids matched), every one through [`localize_unlabelled`];
/// then the near-best solutions (RMS within twice the best) refined on the subsample, and the
/// fine fit of every point from the best. Distinct near-best solutions make the result
/// `ambiguous` rather than a guess.
pub fn localize_scan_global(
    model: &Model,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    options: &LocalizeOptions,
    cover: usize,
) -> Result<GlobalScanResult> {
    use nalgebra::{Matrix3, Vector3};
    if measurements.len() < 3 {
        return Err(Error::TooFewPoints {
            got: measurements.len(),
            needed: 3,
        });
    }
    let k = measurements.len().div_ceil(256);
    let sub: Vec<Measurement> = measurements.iter().step_by(k).cloned().collect();
    // The model's surface samples (a grid on each bounded face) for its centroid and axes.
    let mut xs: Vec<Vector3<f64>> = Vec::new();
    for f in model.faces() {
        let d = f.domain();
        if !(d.u.min.is_finite()
            && d.u.max.is_finite()
            && d.v.min.is_finite()
            && d.v.max.is_finite())
        {
            continue;
        }
        for i in 0..9 {
            for j in 0..9 {
                let p = f.point(
                    d.u.min + d.u.length() * (i as f64 + 0.5) / 9.0,
                    d.v.min + d.v.length() * (j as f64 + 0.5) / 9.0,
                );
                if p.iter().all(|x| x.is_finite()) {
                    xs.push(p);
                }
            }
        }
    }
    let ys: Vec<Vector3<f64>> = sub.iter().map(|m| m.point).collect();
    let moments = |v: &[Vector3<f64>]| {
        let c = v.iter().sum::<Vector3<f64>>() / v.len().max(1) as f64;
        let mut s = Matrix3::zeros();
        for x in v {
            s += (x - c) * (x - c).transpose();
        }
        (c, s.symmetric_eigen().eigenvectors)
    };
    let (ybar, ey) = moments(&ys);
    let (xbar, ex) = if xs.is_empty() {
        (Vector3::zeros(), Matrix3::identity())
    } else {
        moments(&xs)
    };
    let with_centroids = |r: SO3<f64>| SE3::from_parts(r, ybar - r.act(&xbar));
    let mut rotations: Vec<SO3<f64>> = Vec::new();
    for (s1, s2) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let mut m = Matrix3::from_diagonal(&Vector3::new(s1, s2, 1.0));
        let mut r = ey * m * ex.transpose();
        if r.determinant() < 0.0 {
            m[(2, 2)] = -1.0;
            r = ey * m * ex.transpose();
        }
        rotations.push(SO3::from_matrix_unchecked(r));
    }
    rotations.extend(
        crate::global::table_2_1().iter().map(|(a, b, g)| {
            SO3::from_yaw_pitch_roll(a.to_radians(), b.to_radians(), g.to_radians())
        }),
    );
    rotations.extend(crate::global::so3_cover(cover));
    let coarse = {
        let mut o = options.clone();
        o.max_iterations = o.max_iterations.min(20);
        o
    };
    let homing = homing::ModelHoming::new(model);
    let sub_problem = Problem::with_homing(model.clone(), homing.clone(), &sub)?;
    let mut results: Vec<(SE3<f64>, f64)> = Vec::new();
    for r in &rotations {
        if let Ok(fit) = localize(&sub_problem, strategy, &with_centroids(*r), &coarse, None) {
            results.push((fit.pose, fit.rms()));
        }
    }
    if results.is_empty() {
        return Err(Error::NoStart("no start of the global search converged"));
    }
    results.sort_by(|a, b| a.1.total_cmp(&b.1));
    let scale = model.size().max(1e-9);

    let all: Vec<usize> = (0..model.faces().len()).collect();
    let g0 = crate::measured_symmetry(model, &all, scale).map_err(Error::Metric)?;
    // Distinct solutions: the relative motion has a part outside G0.
    let distinct = |a: &SE3<f64>, b: &SE3<f64>| {
        let xi = (a.inverse() * *b).log();
        let rest = xi - g0.project(&xi);
        rest.omega.norm() + rest.v.norm() / scale > 1e-4
    };
    let dedup = |sorted: &[(SE3<f64>, f64)]| {
        let mut out: Vec<(SE3<f64>, f64)> = Vec::new();
        for (g, rms) in sorted {
            if out.iter().all(|(c, _)| distinct(c, g)) {
                out.push((*g, *rms));
            }
        }
        out
    };
    let mut candidates = dedup(&results);
    // The distinct near-best solutions refined on the subsample with the full options: coarse
    // runs into one basin stop at different points after 20 iterations, and two of them would
    // pass for distinct poses that fit as well (an asymmetric part called ambiguous).
    let near = 2.0 * candidates[0].1 + 1e-9 * scale;
    for c in candidates.iter_mut().filter(|c| c.1 <= near) {
        if let Ok(fit) = localize(&sub_problem, strategy, &c.0, options, None) {
            if fit.rms() <= c.1 {
                *c = (fit.pose, fit.rms());
            }
        }
    }
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    let candidates = dedup(&candidates);
    let best_rms = candidates[0].1;
    let ambiguous = candidates
        .iter()
        .skip(1)
        .any(|(_, rms)| *rms <= 1.05 * best_rms + 1e-12 * scale);
    let problem = Problem::with_homing(model.clone(), homing, measurements)?;
    let fit = localize(&problem, strategy, &candidates[0].0, options, None)?;
    let best = UnlabelledResult::of(&problem, fit)?;
    Ok(GlobalScanResult {
        best,
        candidates,
        ambiguous,
        g0_dim: g0.dim(),
        starts: rotations.len(),
    })
}
