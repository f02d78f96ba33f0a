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
use crate::{localize, LocalizeOptions, LocalizeResult, Measurement, Problem, UpdateStrategy};
use lie::SE3;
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
    let labelled: Vec<Option<usize>> = measurements
        .iter()
        .enumerate()
        .map(|(i, m)| {
            if m.face.is_empty() {
                Ok(None)
            } else {
                model
                    .face_index(&m.face)
                    .map(Some)
                    .ok_or_else(|| Error::UnknownFace {
                        index: i,
                        face: m.face.clone(),
                        available: model
                            .faces()
                            .iter()
                            .map(|f| f.id())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            }
        })
        .collect::<Result<_>>()?;
    let unl: Vec<usize> = (0..measurements.len())
        .filter(|&i| labelled[i].is_none())
        .collect();
    let assign = |pose: &SE3<f64>| -> Result<Vec<usize>> {
        let q: Vec<_> = unl
            .iter()
            .map(|&i| pose.inverse_act_point(&measurements[i].point))
            .collect();
        let near = homing
            .nearest_faces(&q)
            .map_err(|e| Error::Setup(format!("nearest faces: {e}")))?;
        let mut a: Vec<usize> = labelled.iter().map(|l| l.unwrap_or(0)).collect();
        for (k, &i) in unl.iter().enumerate() {
            a[i] = near[k].0;
        }
        Ok(a)
    };
    let problem_of = |a: &[usize]| -> Result<Problem> {
        let ms: Vec<Measurement> = measurements
            .iter()
            .zip(a)
            .map(|(m, &f)| {
                let mut m = m.clone();
                m.face = model.faces()[f].id().to_string();
                m
            })
            .collect();
        Problem::with_homing(model.clone(), homing.clone(), &ms)
    };
    let mut pose = *initial;
    let mut a = assign(&pose)?;
    let mut rounds = 0;
    let step_options = {
        let mut o = options.clone();
        o.max_iterations = 1;
        o
    };
    for _ in 0..5 {
        // Iterations with a re-assignment each.
        let mut stable = 0;
        for _ in 0..options.max_iterations {
            let p = problem_of(&a)?;
            let r = localize(&p, strategy, &pose, &step_options, None)?;
            let moved = pose.error_to(&r.pose);
            pose = r.pose;
            rounds += 1;
            let b = assign(&pose)?;
            let same = b == a;
            a = b;
            stable = if same { stable + 1 } else { 0 };
            let small = moved.rotation < 1e-9 && moved.translation < 1e-9 * p.length_scale();
            if stable >= 2 && small {
                break;
            }
            if same && small {
                break;
            }
        }
        // The fixed assignment to convergence, then one more check.
        let p = problem_of(&a)?;
        let fit = localize(&p, strategy, &pose, options, None)?;
        pose = fit.pose;
        let b = assign(&pose)?;
        if b == a {
            let mut counts: Vec<(String, usize)> = Vec::new();
            for (f, face) in model.faces().iter().enumerate() {
                let n = a.iter().filter(|&&x| x == f).count();
                if n > 0 {
                    counts.push((face.id().to_string(), n));
                }
            }
            return Ok(UnlabelledResult {
                fit,
                assignment: a,
                counts,
                rounds,
                problem: p,
            });
        }
        a = b;
    }
    Err(Error::Setup(
        "the nearest-face assignment of the unlabelled points did not settle in 5 rounds of the fit; give a closer start (--init) or label more points".into(),
    ))
}
