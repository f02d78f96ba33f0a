//! Points that do not name their face (a scan): each is assigned to the nearest face of the
//! whole model at the current pose, and the assignment is re-decided at every iteration, as ICP
//! re-decides its correspondences. Labelled and unlabelled points mix in one problem (a
//! measurement with an empty `face` is unlabelled).
//!
//! The loop: assign (the nearest face of g⁻¹y by the faces' bounding-volume hierarchy,
//! [`homing::bvh`]), take one iteration of the strategy on that assignment through the executor
//! (its acceptance rule keeps the step a descent for the assignment it was made for), and repeat
//! until the assignment stops changing and the step is below the executor's tolerance; then the
//! fixed assignment is run to convergence and checked once more (a change starts the loop
//! again). Each re-assignment can only lower Σ w d² (every point moves to a face at least as
//! near), and each accepted step lowers it for the assignment: the objective decreases
//! monotonically and the assignment, a finite choice, settles.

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
    /// Assignment rounds (iterations with a re-assignment).
    pub rounds: usize,
    /// The labelled problem of the final assignment (for bounds and zones).
    pub problem: Problem,
}

/// Localizes `measurements` (an empty `face` marks an unlabelled point) on `model` from
/// `initial` with `strategy`.
pub fn localize_unlabelled(
    model: &Model,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &LocalizeOptions,
) -> Result<UnlabelledResult> {
    let homing = homing::ModelHoming::new(model);
    unlabelled_with(
        model,
        &homing,
        measurements,
        strategy,
        initial,
        options,
        5,
        None,
    )
    .map(|s| s.result)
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

/// Robust localization of points that may omit their face: at every iteration the points are
/// re-assigned to their nearest faces, their residuals r_i give the scale and the weights of
/// `options` (kernel, trim, gate: [`crate::robust`]), and one step of `strategy` is taken on
/// the kept points with those weights, as robust ICP re-decides correspondences and weights
/// together; when assignment and pose settle, the weights are frozen and the fit run to
/// convergence, then checked once more.
pub fn robust_localize_unlabelled(
    model: &Model,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &RobustOptions,
) -> Result<RobustScanResult> {
    options.validate()?;
    let homing = homing::ModelHoming::new(model);
    let s = unlabelled_with(
        model,
        &homing,
        measurements,
        strategy,
        initial,
        &options.local,
        5,
        Some(options),
    )?;
    let (residuals, weights, scale) = s
        .robust
        .ok_or(Error::Internal("the robust fit ended without its weights"))?;
    let outliers = crate::robust::outliers_of(&weights);
    let pose = s.result.fit.pose;
    Ok(RobustScanResult {
        robust: RobustResult {
            fit: s.result.fit,
            pose,
            residuals,
            weights,
            outliers,
            scale,
            rounds: s.result.rounds,
            problem: s.result.problem,
        },
        assignment: s.result.assignment,
        counts: s.result.counts,
    })
}

/// What [`unlabelled_with`] ends with: the result, and for a robust run every point's residual
/// and relative weight at the final pose, and the scale.
struct Settled {
    result: UnlabelledResult,
    robust: Option<(Vec<f64>, Vec<f64>, f64)>,
}

/// [`localize_unlabelled`] with the model's foot-point solvers already built; with `robust`,
/// the points are re-weighted at every iteration as well.
#[allow(clippy::too_many_arguments)]
fn unlabelled_with(
    model: &Model,
    homing: &homing::ModelHoming,
    measurements: &[Measurement],
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &LocalizeOptions,
    settle_rounds: usize,
    robust: Option<&RobustOptions>,
) -> Result<Settled> {
    let labelled: Vec<Option<usize>> = measurements
        .iter()
        .enumerate()
        .map(|(i, m)| {
            if m.face.is_empty() {
                Ok(None)
            } else {
                crate::problem::face_of(model, i, &m.face).map(Some)
            }
        })
        .collect::<Result<_>>()?;
    let unl: Vec<usize> = (0..measurements.len())
        .filter(|&i| labelled[i].is_none())
        .collect();
    let lab: Vec<usize> = (0..measurements.len())
        .filter(|&i| labelled[i].is_some())
        .collect();
    // The labelled points alone (their residuals, for the robust weights).
    let lab_problem = if robust.is_some() && !lab.is_empty() {
        let ms: Vec<Measurement> = lab.iter().map(|&i| measurements[i].clone()).collect();
        Some(Problem::with_homing(model.clone(), homing.clone(), &ms)?)
    } else {
        None
    };
    // The face of every point at `pose`, and every point's signed distance (to that face).
    // `previous`: the assignment at the last pose, tried first for each point.
    let assign = |pose: &SE3<f64>, previous: Option<&[usize]>| -> Result<(Vec<usize>, Vec<f64>)> {
        let q: Vec<_> = unl
            .iter()
            .map(|&i| pose.inverse_act_point(&measurements[i].point))
            .collect();
        let hints: Option<Vec<usize>> = previous.map(|a| unl.iter().map(|&i| a[i]).collect());
        let near = homing.nearest_faces_hinted(&q, hints.as_deref())?;
        let mut a: Vec<usize> = labelled.iter().map(|l| l.unwrap_or(0)).collect();
        let mut r = vec![0.0; measurements.len()];
        for (k, &i) in unl.iter().enumerate() {
            a[i] = near[k].0;
            r[i] = near[k].1.signed_distance;
        }
        if let Some(p) = &lab_problem {
            let (_, feet) = p.feet_at(pose)?;
            for (k, &i) in lab.iter().enumerate() {
                r[i] = feet[k].signed_distance;
            }
        }
        Ok((a, r))
    };
    let scale_floor = 1e-12 * model.size().max(1e-300);
    let weigh = |r: &[f64]| -> Option<(Vec<f64>, f64)> {
        robust.map(|o| {
            let s = crate::robust::scale_of(r, o, scale_floor);
            (crate::robust::weights_of(r, o, s), s)
        })
    };
    let mut pose = *initial;
    let (mut a, mut r) = assign(&pose, None)?;
    // Every point on its first face, validated once; the problems of later assignments and
    // weights are made from it.
    let base = {
        let ms: Vec<Measurement> = measurements
            .iter()
            .zip(&a)
            .map(|(m, &f)| {
                let mut m = m.clone();
                m.face = model.faces()[f].id().to_string();
                m
            })
            .collect();
        Problem::with_homing(model.clone(), homing.clone(), &ms)?
    };
    let problem_of = |a: &[usize], w: Option<&[f64]>| -> Result<Problem> {
        base.reassigned(a, w).map_err(|e| match w {
            Some(w) => Error::TooFewKept {
                kept: w.iter().filter(|&&x| x > 1e-12).count(),
                of: measurements.len(),
                cause: Box::new(e),
            },
            None => e,
        })
    };
    let mut w = weigh(&r);
    let mut rounds = 0;
    let step_options = {
        let mut o = options.clone();
        o.max_iterations = 1;
        o
    };
    for round in 0..settle_rounds {
        // Iterations with a re-assignment (and a re-weighting) each.
        let mut stable = 0;
        for _ in 0..options.max_iterations {
            let p = problem_of(&a, w.as_ref().map(|(w, _)| w.as_slice()))?;
            let step = localize(&p, strategy, &pose, &step_options, None)?;
            let moved = pose.error_to(&step.pose);
            pose = step.pose;
            rounds += 1;
            let (b, rb) = assign(&pose, Some(&a))?;
            let same = b == a;
            a = b;
            r = rb;
            w = weigh(&r);
            stable = if same { stable + 1 } else { 0 };
            let small = moved.rotation < 1e-9 && moved.translation < 1e-9 * p.length_scale();
            if stable >= 2 && small {
                break;
            }
            if same && small {
                break;
            }
        }
        // The fixed assignment (and weights) to convergence, then one more check.
        let p = problem_of(&a, w.as_ref().map(|(w, _)| w.as_slice()))?;
        let fit = localize(&p, strategy, &pose, options, None)?;
        pose = fit.pose;
        let (b, rb) = assign(&pose, Some(&a))?;
        // The last round of a bounded search (the coarse pass) reports where it got to.
        let last = round + 1 == settle_rounds && settle_rounds < 5;
        if b == a || last {
            let mut counts: Vec<(String, usize)> = Vec::new();
            for (f, face) in model.faces().iter().enumerate() {
                let n = a.iter().filter(|&&x| x == f).count();
                if n > 0 {
                    counts.push((face.id().to_string(), n));
                }
            }
            let robust = weigh(&rb).map(|(w, s)| (rb, w, s));
            return Ok(Settled {
                result: UnlabelledResult {
                    fit,
                    assignment: a,
                    counts,
                    rounds,
                    problem: p,
                },
                robust,
            });
        }
        a = b;
        r = rb;
        w = weigh(&r);
    }
    Err(Error::AssignmentUnsettled { rounds: 5 })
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
/// then the fine fit of every point from the best. Distinct near-best solutions make the result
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
    let mut results: Vec<(SE3<f64>, f64)> = Vec::new();
    for r in &rotations {
        if let Ok(u) = unlabelled_with(
            model,
            &homing,
            &sub,
            strategy,
            &with_centroids(*r),
            &coarse,
            1,
            None,
        ) {
            results.push((u.result.fit.pose, u.result.fit.rms()));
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
    let mut candidates: Vec<(SE3<f64>, f64)> = Vec::new();
    for (g, rms) in &results {
        if candidates.iter().all(|(c, _)| distinct(c, g)) {
            candidates.push((*g, *rms));
        }
    }
    let best_rms = candidates[0].1;
    let ambiguous = candidates
        .iter()
        .skip(1)
        .any(|(_, rms)| *rms <= 1.05 * best_rms + 1e-12 * scale);
    let best = unlabelled_with(
        model,
        &homing,
        measurements,
        strategy,
        &candidates[0].0,
        options,
        5,
        None,
    )?
    .result;
    Ok(GlobalScanResult {
        best,
        candidates,
        ambiguous,
        g0_dim: g0.dim(),
        starts: rotations.len(),
    })
}
