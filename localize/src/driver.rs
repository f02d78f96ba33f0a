//! The executor (thesis Algorithm 1, generalized after argmin's `Executor`): foot points with g
//! fixed, then a proposal of the strategy with the foot points fixed; the executor decides
//! whether the proposal becomes the next pose ([`Acceptance`]), when to stop, tells observers,
//! applies the degenerate-data policy ([`crate::degeneracy`]) and reports the termination
//! reason.
//!
//! Two optional stages come before each proposal:
//! - **correspondence**: points that name no face ([`Problem::unlabelled`]) are assigned the
//!   nearest face of the model (through its bounding-volume hierarchy, the previous face tried
//!   first) in the same foot-point pass that gives their feet, at every trial pose. The merit
//!   compared is then that of the nearest faces, Σ w min_f d_f², which a re-assignment can
//!   only lower: the run stays a descent. One pass per trial pose: the accepted trial's feet
//!   are the next proposal's.
//! - **weighting** ([`LocalizeOptions::weighting`], [`crate::weighting`]): robust weights fixed
//!   for a *level*, the strategy's steps lowering the weighted surrogate; when the stopping
//!   tests hold, the next level re-weights at the current pose (a given scale annealed down to
//!   its value), until the weights no longer change or a whole level no longer moves the pose.
//!
//! A DOF lock ([`LocalizeOptions::lock`]) restricts every step to the free motions: strategies
//! that honour a subspace solve in it, for the others the executor takes the minimum-norm
//! point-to-plane step in it.

use crate::degeneracy::{point_to_plane_step, undetermined_twists};
use crate::error::{Error, Result};
use crate::options::{Acceptance, LocalizeOptions, RelativeTest};
use crate::problem::Problem;
use crate::result::{ConvergedBy, Iteration, LocalizeResult, Observer, Status, Timings};
use crate::strategy::{Correspondences, Feedback, IterState, MeritKind, Proposal, UpdateStrategy};
use crate::weighting::{outliers_of, Stage};
use homing::FootPoint;
use lie::{Subalgebra, Twist, SE3};
use nalgebra::Vector3;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

/// Backtracking halves the step at most this many times.
const MAX_HALVINGS: usize = 30;

/// A trust-region trial must lower the merit by more than this relative rounding level.
const ROUNDING: f64 = 1e-15;

/// Re-test the rank every this many iterations while the data are regular.
const RETEST_EVERY: usize = 8;

/// The foot points of g⁻¹ y_i and the quantities the strategies need, for one pose.
struct Frame {
    pose: SE3<f64>,
    transformed: Vec<Vector3<f64>>,
    foot_points: Vec<FootPoint>,
    feet: Vec<Vector3<f64>>,
    normals: Vec<Vector3<f64>>,
    /// The face of every point (unlabelled points: their nearest at this pose).
    faces: Vec<usize>,
}

impl Frame {
    fn correspondences<'a>(
        &'a self,
        problem: &'a Problem,
        weights: &'a [f64],
    ) -> Correspondences<'a> {
        Correspondences {
            pose: &self.pose,
            measured: problem.points(),
            transformed: &self.transformed,
            feet: &self.feet,
            normals: &self.normals,
            foot_points: &self.foot_points,
            faces: &self.faces,
            weights,
            length_scale: problem.length_scale(),
        }
    }

    fn residuals(&self) -> Vec<f64> {
        self.foot_points.iter().map(|f| f.signed_distance).collect()
    }
}

struct Workspace<'a> {
    problem: &'a Problem,
    foot_time: Duration,
    passes: usize,
}

impl Workspace<'_> {
    /// The frame of `pose`, warm-started from `previous` (its parameters, and for unlabelled
    /// points their faces tried first).
    fn frame(&mut self, pose: SE3<f64>, previous: Option<&Frame>) -> Result<Frame> {
        let warm: Vec<Option<(f64, f64)>> = previous.map_or_else(Vec::new, |p| {
            p.foot_points.iter().map(|f| Some((f.u, f.v))).collect()
        });
        self.frame_with(pose, &warm, previous.map(|p| p.faces.as_slice()))
    }

    fn frame_with(
        &mut self,
        pose: SE3<f64>,
        warm: &[Option<(f64, f64)>],
        faces: Option<&[usize]>,
    ) -> Result<Frame> {
        let t = Instant::now();
        let transformed: Vec<Vector3<f64>> = self
            .problem
            .points()
            .iter()
            .map(|y| pose.inverse_act_point(y))
            .collect();
        let (faces, foot_points) = self.problem.assigned_feet(&transformed, faces, warm)?;
        let feet = foot_points.iter().map(|f| f.point).collect();
        let normals = foot_points.iter().map(|f| f.normal).collect();
        self.foot_time += t.elapsed();
        self.passes += 1;
        Ok(Frame {
            pose,
            transformed,
            foot_points,
            feet,
            normals,
            faces,
        })
    }
}

fn step_size(a: &SE3<f64>, b: &SE3<f64>, l: f64) -> f64 {
    (a.inverse() * *b).log().norm_with_length(l)
}

/// A frame and the strategy's merit there.
struct Trial {
    frame: Frame,
    merit: f64,
    factor: f64,
}

/// Localizes the problem's points from the initial pose `initial` with `strategy`.
///
/// Each iteration computes the foot points at the current pose, asks the strategy for a
/// proposal, and lets [`LocalizeOptions::acceptance`] (or the strategy's own,
/// [`UpdateStrategy::acceptance`]) decide whether it becomes the next pose. The run stops by the
/// tests of thesis Algorithm 1 (relative decrease δ1, objective floor δ2, step size, iteration
/// limit), by divergence, by the strategy's own termination ([`UpdateStrategy::terminate`]), a
/// time limit or an observer; the result says which ([`Status`]).
///
/// Degenerate data (points that cannot determine every motion, e.g. all on one plane) are
/// detected from the foot points; the run then takes minimum-norm point-to-plane steps, which do
/// not move along the undetermined twists, and ends with [`Status::Degenerate`] and the
/// `free_twists` ([`crate::degeneracy`]).
pub fn localize(
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &LocalizeOptions,
    observer: Option<&mut dyn Observer>,
) -> Result<LocalizeResult> {
    localize_warm(problem, strategy, initial, &[], options, observer)
}

/// The motions a step may take at `pose`: the strategy's subspace and the lock's free motions
/// (at this pose) together; `None` for all of se(3).
fn subspace_at(
    strategy: &dyn UpdateStrategy,
    options: &LocalizeOptions,
    pose: &SE3<f64>,
    l: f64,
) -> Result<Option<Vec<Twist<f64>>>> {
    let own = strategy.subspace().map(<[Twist<f64>]>::to_vec);
    let lock = options.lock.as_ref().map(|k| k.free_at(pose));
    Ok(match (own, lock) {
        (None, None) => None,
        (Some(s), None) | (None, Some(s)) => Some(s),
        (Some(a), Some(b)) => {
            let sa = Subalgebra::span(&a, l).map_err(Error::Metric)?;
            let sb = Subalgebra::span(&b, l).map_err(Error::Metric)?;
            Some(sa.intersection(&sb).map_err(Error::Metric)?.basis())
        }
    })
}

/// The run's record of degenerate data ([`crate::degeneracy`]).
struct Degeneracy {
    free: Vec<Twist<f64>>,
}

impl Degeneracy {
    fn test(
        &mut self,
        frame: &Frame,
        weights: &[f64],
        l: f64,
        rank: f64,
        subspace: Option<&[Twist<f64>]>,
    ) {
        self.free = undetermined_twists(&frame.foot_points, weights, l, rank, subspace);
    }
}

/// [`localize`] with the foot points of the initial pose warm-started from `warm` (the
/// parameters of an earlier run, e.g. [`LocalizeResult::parameters`], one entry per point,
/// `None` for a point without; may be empty): for a pipeline that localizes nearly the same
/// points again and again. A warm start that does not prove itself falls back to the cold
/// search, so the result does not depend on it beyond rounding.
pub fn localize_warm(
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    warm: &[Option<(f64, f64)>],
    options: &LocalizeOptions,
    mut observer: Option<&mut dyn Observer>,
) -> Result<LocalizeResult> {
    options.validate()?;
    if !warm.is_empty() && warm.len() != problem.len() {
        return Err(Error::Mismatch {
            what: "warm starts",
            got: warm.len(),
            expected: format!("{} points", problem.len()),
        });
    }
    let start = Instant::now();
    let l = problem.length_scale();
    let limits = Limits::of(problem, options);
    let acceptance = strategy.acceptance().unwrap_or(options.acceptance);
    let mut ws = Workspace {
        problem,
        foot_time: Duration::ZERO,
        passes: 0,
    };
    let mut update_time = Duration::ZERO;
    let mut cur = ws.frame_with(*initial, warm, None)?;
    // The weighting stage's first level, at the initial residuals.
    let mut stage = options
        .weighting
        .as_ref()
        .map(|w| Stage::new(w, &cur.residuals(), l));
    let mut weights = effective_weights(problem, stage.as_ref());
    check_kept(problem, &cur, stage.as_ref())?;
    strategy.init(&cur.correspondences(problem, &weights))?;
    let kind = strategy.merit_kind();
    let squares = kind == MeritKind::SumOfSquares;
    let mut merit = strategy.merit(&cur.correspondences(problem, &weights));
    let mut previous_merit = None;
    let mut e0 = merit;
    let centroid = problem.centroid();
    let start_centroid = initial.inverse_act_point(&centroid);
    let mut history = vec![merit];
    let mut subspace = subspace_at(strategy, options, &cur.pose, l)?;
    let mut degeneracy = Degeneracy { free: Vec::new() };
    degeneracy.test(
        &cur,
        &weights,
        l,
        options.rank_tolerance,
        subspace.as_deref(),
    );
    let mut status = Status::MaxIterations;
    let mut iterations = 0;
    let mut rejected = 0;
    let mut level_start = cur.pose;
    if !(merit.is_finite()
        && cur
            .foot_points
            .iter()
            .all(|f| f.signed_distance.is_finite()))
    {
        status = Status::Diverged;
    } else if squares && merit <= limits.floor && stage.is_none() {
        status = Status::Converged {
            by: ConvergedBy::ObjectiveFloor,
        };
    }
    while matches!(status, Status::MaxIterations) && iterations < options.max_iterations {
        if let Some(s) = strategy.terminate() {
            status = s;
            break;
        }
        if options.time_limit.is_some_and(|t| start.elapsed() >= t) {
            status = Status::TimeLimit;
            break;
        }
        iterations += 1;
        let t = Instant::now();
        let state = IterState {
            k: iterations,
            merit,
            previous_merit,
            rank_tolerance: options.rank_tolerance,
            length_scale: l,
            elapsed: start.elapsed(),
            subspace: subspace.as_deref(),
        };
        let c = cur.correspondences(problem, &weights);
        let (target, predicted) = propose(
            strategy,
            &c,
            &state,
            !degeneracy.free.is_empty(),
            options.lock.is_some(),
        )?;
        update_time += t.elapsed();
        if !target.to_homogeneous().iter().all(|x| x.is_finite()) {
            status = Status::Diverged;
            break;
        }
        let rounding = ROUNDING * (1.0 + merit.abs());
        let verdict = accept(&mut ws, strategy, acceptance, &cur, merit, target, &weights)?;
        let before_faces = cur.faces.clone();
        let trial = match verdict {
            Verdict::Accept(trial) => trial,
            Verdict::NoDescent(trial_merit) => {
                // No descent along the update: the current pose stays, unproven.
                strategy.feedback(Feedback::new(false, 0.0, merit, trial_merit, predicted));
                status = Status::NoDescent;
                break;
            }
            Verdict::Reject(trial_merit) => {
                rejected += 1;
                strategy.feedback(Feedback::new(false, 0.0, merit, trial_merit, predicted));
                let it = record(
                    iterations,
                    &cur.pose,
                    merit,
                    0.0,
                    0.0,
                    false,
                    &ws,
                    stage.as_ref(),
                    0,
                    strategy,
                    &start,
                );
                if observe(&mut observer, &it) {
                    status = Status::Stopped;
                    break;
                }
                if predicted.is_some_and(|p| p.abs() <= rounding) {
                    status = Status::Converged {
                        by: ConvergedBy::Stationary,
                    };
                    status = finish_level(
                        status,
                        &mut stage,
                        &cur,
                        &mut level_start,
                        l,
                        &mut merit,
                        &mut history,
                        &mut weights,
                        &mut e0,
                        problem,
                        strategy,
                    )?;
                }
                continue;
            }
        };
        strategy.feedback(Feedback::new(
            true,
            trial.factor,
            merit,
            trial.merit,
            predicted,
        ));
        let step = step_size(&cur.pose, &trial.frame.pose, l);
        let previous = merit;
        let reassigned = trial
            .frame
            .faces
            .iter()
            .zip(&before_faces)
            .filter(|(a, b)| a != b)
            .count();
        cur = trial.frame;
        merit = trial.merit;
        previous_merit = Some(previous);
        history.push(merit);
        let it = record(
            iterations,
            &cur.pose,
            merit,
            step,
            trial.factor,
            true,
            &ws,
            stage.as_ref(),
            reassigned,
            strategy,
            &start,
        );
        if observe(&mut observer, &it) {
            status = Status::Stopped;
            break;
        }
        let run = Run {
            merit,
            previous,
            e0,
            step,
            objective: merit,
            pose: &cur.pose,
        };
        if let Some(s) = limits.stop(options, kind, &run, l) {
            status = s;
        }
        if status.is_converged() {
            status = finish_level(
                status,
                &mut stage,
                &cur,
                &mut level_start,
                l,
                &mut merit,
                &mut history,
                &mut weights,
                &mut e0,
                problem,
                strategy,
            )?;
            if !status.is_converged() {
                previous_merit = None;
            }
        }
        subspace = subspace_at(strategy, options, &cur.pose, l)?;
        if !degeneracy.free.is_empty() || iterations % RETEST_EVERY == 0 {
            degeneracy.test(
                &cur,
                &weights,
                l,
                options.rank_tolerance,
                subspace.as_deref(),
            );
        }
    }
    degeneracy.test(
        &cur,
        &weights,
        l,
        options.rank_tolerance,
        subspace.as_deref(),
    );
    if !degeneracy.free.is_empty() && status != Status::Diverged {
        status = Status::Degenerate;
    }
    // A run that ends with the points carried far away has run off (along an unbounded surface),
    // whatever stopped it; one that wandered and came back has not.
    if (cur.pose.inverse_act_point(&centroid) - start_centroid).norm() > limits.far {
        status = Status::Diverged;
    }
    let residuals = cur.residuals();
    // The weights of the final level at the final residuals: the outliers.
    let (final_weights, scale_path) = match &stage {
        Some(s) => (s.weights_at(&residuals), s.path.clone()),
        None => (vec![1.0; residuals.len()], Vec::new()),
    };
    let outliers = if stage.is_some() {
        outliers_of(&final_weights)
    } else {
        Vec::new()
    };
    Ok(LocalizeResult {
        pose: cur.pose,
        status,
        algorithm: strategy.name().to_string(),
        iterations,
        objective_history: history,
        residuals,
        free_twists: degeneracy.free,
        parameters: cur.foot_points.iter().map(|f| (f.u, f.v)).collect(),
        rejected,
        foot_points: cur.foot_points,
        timings: Timings {
            foot_points: ws.foot_time,
            updates: update_time,
            total: start.elapsed(),
        },
        faces: cur.faces,
        weights: final_weights,
        outliers,
        scale_path,
        foot_point_passes: ws.passes,
    })
}

/// The problem's weights times the weighting stage's factors.
fn effective_weights(problem: &Problem, stage: Option<&Stage>) -> Vec<f64> {
    match stage {
        None => problem.weights().to_vec(),
        Some(s) => problem
            .weights()
            .iter()
            .zip(&s.factors)
            .map(|(w, f)| w * f)
            .collect(),
    }
}

/// The points a level keeps must still determine the motions their faces can.
fn check_kept(problem: &Problem, frame: &Frame, stage: Option<&Stage>) -> Result<()> {
    let Some(s) = stage else {
        return Ok(());
    };
    let factors: Vec<f64> = s.factors.clone();
    problem
        .labelled_as(&frame.faces, Some(&factors))
        .map(|_| ())
        .map_err(|e| Error::TooFewKept {
            kept: factors.iter().filter(|&&x| x > 1e-12).count(),
            of: factors.len(),
            cause: Box::new(e),
        })
}

/// The end of a level whose stopping tests held: with a weighting stage, the next level
/// (re-weighted at the current pose) unless the weighting has settled, which resumes the run;
/// otherwise the converged status stands.
#[allow(clippy::too_many_arguments)]
fn finish_level(
    status: Status,
    stage: &mut Option<Stage>,
    cur: &Frame,
    level_start: &mut SE3<f64>,
    l: f64,
    merit: &mut f64,
    history: &mut Vec<f64>,
    weights: &mut Vec<f64>,
    e0: &mut f64,
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
) -> Result<Status> {
    let Some(s) = stage.as_mut() else {
        return Ok(status);
    };
    // A level that no longer moved the pose (after the first) ends the weighting.
    let moved = level_start.error_to(&cur.pose);
    let still = s.path.len() > 1 && moved.rotation < 1e-10 && moved.translation < 1e-10 * l;
    if still || !s.next_level(&cur.residuals()) {
        return Ok(status);
    }
    *level_start = cur.pose;
    *weights = effective_weights(problem, Some(s));
    check_kept(problem, cur, Some(s))?;
    *merit = strategy.merit(&cur.correspondences(problem, weights));
    *e0 = e0.max(*merit);
    history.push(*merit);
    Ok(Status::MaxIterations)
}

#[allow(clippy::too_many_arguments)]
fn record(
    k: usize,
    pose: &SE3<f64>,
    objective: f64,
    step: f64,
    step_factor: f64,
    accepted: bool,
    ws: &Workspace<'_>,
    stage: Option<&Stage>,
    reassigned: usize,
    strategy: &dyn UpdateStrategy,
    start: &Instant,
) -> Iteration {
    Iteration {
        k,
        pose: *pose,
        objective,
        step,
        step_factor,
        accepted,
        foot_point_passes: ws.passes,
        level: stage.map_or(1, |s| s.path.len()),
        scale: stage.map(|s| s.scale),
        reassigned,
        strategy_state: strategy.state(),
        elapsed: start.elapsed(),
    }
}

/// Tells the observer; true when it stops the run.
fn observe(observer: &mut Option<&mut dyn Observer>, it: &Iteration) -> bool {
    observer
        .as_deref_mut()
        .is_some_and(|o| matches!(o.observe(it), ControlFlow::Break(())))
}

/// The stopping thresholds of a run, from the options or the problem's scale.
struct Limits {
    /// The objective floor δ2 (least-squares merits).
    floor: f64,
    /// The step below which the run has converged.
    step: f64,
    /// How far the points' centroid may be carried before the run counts as diverged.
    far: f64,
}

/// What one accepted iteration did, for the stopping tests.
struct Run<'a> {
    merit: f64,
    previous: f64,
    e0: f64,
    step: f64,
    objective: f64,
    pose: &'a SE3<f64>,
}

impl Limits {
    fn of(problem: &Problem, options: &LocalizeOptions) -> Self {
        let l = problem.length_scale();
        let total_weight: f64 = problem.weights().iter().sum();
        Self {
            floor: options
                .objective_floor
                .unwrap_or(total_weight * (1e-12 * l.min(problem.spread())).powi(2)),
            step: options.step_tolerance.unwrap_or(1e-13 * l),
            far: options.divergence_distance.unwrap_or(10.0 * l),
        }
    }

    /// The tests of thesis Algorithm 1 after an accepted step: divergence, objective floor δ2,
    /// step size, relative decrease δ1; `None` to go on.
    fn stop(
        &self,
        options: &LocalizeOptions,
        kind: MeritKind,
        r: &Run<'_>,
        l: f64,
    ) -> Option<Status> {
        let squares = kind == MeritKind::SumOfSquares;
        if !(r.merit.is_finite() && r.objective.is_finite())
            || (squares && r.merit > options.divergence_factor * r.e0.max(self.floor))
            || r.pose.translation().norm() > 1e6 * l
        {
            Some(Status::Diverged)
        } else if squares && r.merit <= self.floor {
            Some(Status::Converged {
                by: ConvergedBy::ObjectiveFloor,
            })
        } else if r.step <= self.step {
            Some(Status::Converged {
                by: ConvergedBy::StepSize,
            })
        } else if relative_test(options, kind, r.previous, r.merit) {
            Some(Status::Converged {
                by: ConvergedBy::RelativeDecrease,
            })
        } else {
            None
        }
    }
}

/// The strategy's proposal at the current frame, or the executor's minimum-norm point-to-plane
/// step (inside the subspace) where the data are degenerate and the strategy does not handle
/// that, where the strategy's own system is singular, or under a lock the strategy does not
/// honour: the target pose and the predicted decrease, if it gives one.
fn propose(
    strategy: &mut dyn UpdateStrategy,
    c: &Correspondences<'_>,
    state: &IterState<'_>,
    degenerate: bool,
    locked: bool,
) -> Result<(SE3<f64>, Option<f64>)> {
    let fallback = || *c.pose * SE3::exp(&point_to_plane_step(c, state.subspace).twist);
    if (degenerate && !strategy.handles_degeneracy()) || (locked && !strategy.honours_subspace()) {
        return Ok((fallback(), None));
    }
    Ok(match strategy.propose(c, state)? {
        Proposal::Pose(g) => (g, None),
        Proposal::Step {
            pose,
            predicted_decrease,
        } => (pose, Some(predicted_decrease)),
        Proposal::Singular => (fallback(), None),
    })
}

/// What the acceptance made of a proposal (one per iteration: its size costs nothing).
#[allow(clippy::large_enum_variant)]
enum Verdict {
    /// The next pose: the trial (after backtracking or a correction).
    Accept(Trial),
    /// The trial (of this merit) is not taken; the current pose stays (trust region).
    Reject(f64),
    /// Backtracking found no descent along the update (the full step's merit).
    NoDescent(f64),
}

/// The acceptance rule on the proposal `target` from the current frame `cur` of merit `merit`:
/// none (every proposal), backtracking (halving the step along the update until the merit does
/// not increase), or a trust region (a strategy's correction of a trial that increased the
/// merit, then a strict decrease beyond rounding).
fn accept(
    ws: &mut Workspace<'_>,
    strategy: &mut dyn UpdateStrategy,
    acceptance: Acceptance,
    cur: &Frame,
    merit: f64,
    target: SE3<f64>,
    weights: &[f64],
) -> Result<Verdict> {
    let problem = ws.problem;
    let mut trial = {
        let frame = ws.frame(target, Some(cur))?;
        let m = strategy.merit(&frame.correspondences(problem, weights));
        Trial {
            frame,
            merit: m,
            factor: 1.0,
        }
    };
    match acceptance {
        Acceptance::None => Ok(Verdict::Accept(trial)),
        Acceptance::Backtracking => {
            if trial.merit <= merit {
                return Ok(Verdict::Accept(trial));
            }
            let dir = (cur.pose.inverse() * target).log();
            let mut factor = 1.0;
            for _ in 0..MAX_HALVINGS {
                factor *= 0.5;
                let frame = ws.frame(cur.pose * SE3::exp(&dir.scale(factor)), Some(cur))?;
                let m = strategy.merit(&frame.correspondences(problem, weights));
                if m <= merit {
                    return Ok(Verdict::Accept(Trial {
                        frame,
                        merit: m,
                        factor,
                    }));
                }
            }
            Ok(Verdict::NoDescent(trial.merit))
        }
        Acceptance::TrustRegion => {
            if trial.merit > merit {
                if let Some(g) = strategy.correct(&trial.frame.correspondences(problem, weights))? {
                    let frame = ws.frame(g, Some(cur))?;
                    let m = strategy.merit(&frame.correspondences(problem, weights));
                    if m < trial.merit {
                        trial = Trial {
                            frame,
                            merit: m,
                            factor: 1.0,
                        };
                    }
                }
            }
            let rounding = ROUNDING * (1.0 + merit.abs());
            let unmoved = trial.frame.pose == cur.pose;
            if trial.merit <= merit - rounding || (unmoved && trial.merit <= merit) {
                Ok(Verdict::Accept(trial))
            } else {
                Ok(Verdict::Reject(trial.merit))
            }
        }
    }
}

/// The relative test with δ1 on the merit's change from `previous` to `current`.
fn relative_test(options: &LocalizeOptions, kind: MeritKind, previous: f64, current: f64) -> bool {
    let delta = options.relative_decrease;
    match kind {
        MeritKind::SumOfSquares => {
            previous > 0.0 && {
                let change = 1.0 - current / previous;
                match options.relative_test {
                    RelativeTest::Decrease => change >= 0.0 && change < delta,
                    RelativeTest::Change => change.abs() <= delta,
                }
            }
        }
        MeritKind::General => {
            let decrease = previous - current;
            let scale = delta * (1.0 + current.abs());
            match options.relative_test {
                RelativeTest::Decrease => decrease >= 0.0 && decrease <= scale,
                RelativeTest::Change => decrease.abs() <= scale,
            }
        }
    }
}
