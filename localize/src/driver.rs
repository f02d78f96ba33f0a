//! The executor (thesis Algorithm 1, generalized after argmin's `Executor`): foot points with g
//! fixed, then a proposal of the strategy with the foot points fixed; the executor decides
//! whether the proposal becomes the next pose ([`Acceptance`]), when to stop, tells observers,
//! applies the degenerate-data policy ([`crate::degeneracy`]) and reports the termination
//! reason.

use crate::degeneracy::Degeneracy;
use crate::error::Result;
use crate::options::{Acceptance, LocalizeOptions, RelativeTest};
use crate::problem::Problem;
use crate::result::{ConvergedBy, Iteration, LocalizeResult, Observer, Status, Timings};
use crate::strategy::{Correspondences, Feedback, MeritKind, Proposal, UpdateStrategy};
use homing::FootPoint;
use lie::SE3;
use nalgebra::Vector3;
use std::time::{Duration, Instant};

/// Backtracking halves the step at most this many times.
const MAX_HALVINGS: usize = 30;

/// A trust-region trial must lower the merit by more than this relative rounding level.
const ROUNDING: f64 = 1e-15;

/// The foot points of g⁻¹ y_i and the quantities the strategies need, for one pose.
struct Frame {
    pose: SE3<f64>,
    transformed: Vec<Vector3<f64>>,
    foot_points: Vec<FootPoint>,
    feet: Vec<Vector3<f64>>,
    normals: Vec<Vector3<f64>>,
    /// E = Σ w d² (the merit of least-squares strategies, and the divergence guard).
    objective: f64,
}

impl Frame {
    fn correspondences<'a>(&'a self, problem: &'a Problem) -> Correspondences<'a> {
        Correspondences {
            pose: &self.pose,
            measured: problem.points(),
            transformed: &self.transformed,
            feet: &self.feet,
            normals: &self.normals,
            foot_points: &self.foot_points,
            faces: problem.faces(),
            weights: problem.weights(),
            length_scale: problem.length_scale(),
        }
    }
}

struct Workspace<'a> {
    problem: &'a Problem,
    foot_time: Duration,
}

impl Workspace<'_> {
    /// The frame of `pose`, warm-starting each foot point from `previous` (a warm start that does
    /// not prove itself falls back to the cold search inside `homing`).
    fn frame(&mut self, pose: SE3<f64>, previous: Option<&Frame>) -> Result<Frame> {
        let warm: Vec<Option<(f64, f64)>> = previous.map_or_else(Vec::new, |p| {
            p.foot_points.iter().map(|f| Some((f.u, f.v))).collect()
        });
        self.first_frame(pose, &warm)
    }

    /// The frame of `pose` with the foot points warm-started from `warm` (may be empty).
    fn first_frame(&mut self, pose: SE3<f64>, warm: &[Option<(f64, f64)>]) -> Result<Frame> {
        let t = Instant::now();
        let transformed: Vec<Vector3<f64>> = self
            .problem
            .points()
            .iter()
            .map(|y| pose.inverse_act_point(y))
            .collect();
        let foot_points = self.problem.foot_points(&transformed, warm)?;
        let objective = foot_points
            .iter()
            .zip(self.problem.weights())
            .map(|(f, w)| w * f.signed_distance * f.signed_distance)
            .sum();
        let feet = foot_points.iter().map(|f| f.point).collect();
        let normals = foot_points.iter().map(|f| f.normal).collect();
        self.foot_time += t.elapsed();
        Ok(Frame {
            pose,
            transformed,
            foot_points,
            feet,
            normals,
            objective,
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
/// proposal, and lets [`LocalizeOptions::acceptance`] decide whether it becomes the next pose.
/// The run stops by the tests of thesis Algorithm 1 (relative decrease δ1, objective floor δ2,
/// step size, iteration limit), by divergence, or by the strategy's own termination
/// ([`UpdateStrategy::terminate`]); the result says which ([`Status`]).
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
        return Err(crate::Error::Mismatch {
            what: "warm starts",
            got: warm.len(),
            expected: format!("{} points", problem.len()),
        });
    }
    let start = Instant::now();
    let l = problem.length_scale();
    let limits = Limits::of(problem, options);
    let mut ws = Workspace {
        problem,
        foot_time: Duration::ZERO,
    };
    let mut update_time = Duration::ZERO;
    let mut cur = ws.first_frame(*initial, warm)?;
    strategy.init(&cur.correspondences(problem))?;
    let kind = strategy.merit_kind();
    let squares = kind == MeritKind::SumOfSquares;
    let mut merit = strategy.merit(&cur.correspondences(problem));
    let e0 = merit;
    let centroid = problem.centroid();
    let start_centroid = initial.inverse_act_point(&centroid);
    let mut history = vec![merit];
    let mut degeneracy = Degeneracy::new(
        &cur.foot_points,
        problem.weights(),
        l,
        options.rank_tolerance,
        strategy,
    );
    let mut status = Status::MaxIterations;
    let mut iterations = 0;
    let mut rejected = 0;
    if !(merit.is_finite() && cur.objective.is_finite()) {
        status = Status::Diverged;
    } else if squares && merit <= limits.floor {
        status = Status::Converged {
            by: ConvergedBy::ObjectiveFloor,
        };
    }
    while matches!(status, Status::MaxIterations) && iterations < options.max_iterations {
        if let Some(s) = strategy.terminate() {
            status = s;
            break;
        }
        iterations += 1;
        let t = Instant::now();
        let (target, predicted) = propose(strategy, &degeneracy, &cur.correspondences(problem))?;
        update_time += t.elapsed();
        if !target.to_homogeneous().iter().all(|x| x.is_finite()) {
            status = Status::Diverged;
            break;
        }
        let rounding = ROUNDING * (1.0 + merit.abs());
        let trial = match accept(&mut ws, strategy, options.acceptance, &cur, merit, target)? {
            Verdict::Accept(trial) => trial,
            Verdict::NoDescent => {
                // No descent along the update: the current pose stays, unproven.
                strategy.feedback(Feedback::Rejected);
                status = Status::NoDescent;
                break;
            }
            Verdict::Reject => {
                rejected += 1;
                strategy.feedback(Feedback::Rejected);
                if let Some(o) = observer.as_deref_mut() {
                    o.observe(&Iteration {
                        k: iterations,
                        pose: cur.pose,
                        objective: merit,
                        step: 0.0,
                        step_factor: 0.0,
                        accepted: false,
                    });
                }
                if predicted.is_some_and(|p| p.abs() <= rounding) {
                    status = Status::Converged {
                        by: ConvergedBy::Stationary,
                    };
                }
                continue;
            }
        };
        strategy.feedback(Feedback::Accepted {
            factor: trial.factor,
        });
        let step = step_size(&cur.pose, &trial.frame.pose, l);
        let previous = merit;
        cur = trial.frame;
        merit = trial.merit;
        history.push(merit);
        if let Some(o) = observer.as_deref_mut() {
            o.observe(&Iteration {
                k: iterations,
                pose: cur.pose,
                objective: merit,
                step,
                step_factor: trial.factor,
                accepted: true,
            });
        }
        let run = Run {
            merit,
            previous,
            e0,
            step,
            objective: cur.objective,
            pose: &cur.pose,
        };
        if let Some(s) = limits.stop(options, kind, &run, l) {
            status = s;
        }
        degeneracy.retest(iterations, &cur.foot_points, problem.weights(), strategy);
    }
    let final_free = degeneracy.finish(&cur.foot_points, problem.weights(), strategy);
    if !final_free.is_empty() && status != Status::Diverged {
        status = Status::Degenerate;
    }
    // A run that ends with the points carried far away has run off (along an unbounded surface),
    // whatever stopped it; one that wandered and came back has not.
    if (cur.pose.inverse_act_point(&centroid) - start_centroid).norm() > limits.far {
        status = Status::Diverged;
    }
    Ok(LocalizeResult {
        pose: cur.pose,
        status,
        algorithm: strategy.name().to_string(),
        iterations,
        objective_history: history,
        residuals: cur.foot_points.iter().map(|f| f.signed_distance).collect(),
        free_twists: final_free,
        parameters: cur.foot_points.iter().map(|f| (f.u, f.v)).collect(),
        rejected,
        foot_points: cur.foot_points,
        timings: Timings {
            foot_points: ws.foot_time,
            updates: update_time,
            total: start.elapsed(),
        },
    })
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

/// The strategy's proposal at the current frame (the degenerate-data fallback where the data
/// or the strategy call for it): the target pose and the predicted decrease, if it gives one.
fn propose(
    strategy: &mut dyn UpdateStrategy,
    degeneracy: &Degeneracy,
    c: &Correspondences<'_>,
) -> Result<(SE3<f64>, Option<f64>)> {
    if degeneracy.overrides(strategy) {
        return Ok((Degeneracy::fallback(c, strategy), None));
    }
    Ok(match strategy.propose(c)? {
        Proposal::Pose(g) => (g, None),
        Proposal::Step {
            pose,
            predicted_decrease,
        } => (pose, Some(predicted_decrease)),
        Proposal::Singular => (Degeneracy::fallback(c, strategy), None),
    })
}

/// What the acceptance made of a proposal (one per iteration: its size costs nothing).
#[allow(clippy::large_enum_variant)]
enum Verdict {
    /// The next pose: the trial (after backtracking or a correction).
    Accept(Trial),
    /// The trial is not taken; the current pose stays (trust region).
    Reject,
    /// Backtracking found no descent along the update.
    NoDescent,
}

/// The acceptance of [`LocalizeOptions::acceptance`] on the proposal `target` from the current
/// frame `cur` of merit `merit`: none (every proposal), backtracking (halving the step along
/// the update until the merit does not increase), or a trust region (a strategy's correction
/// of a trial that increased the merit, then a strict decrease beyond rounding).
fn accept(
    ws: &mut Workspace<'_>,
    strategy: &mut dyn UpdateStrategy,
    acceptance: Acceptance,
    cur: &Frame,
    merit: f64,
    target: SE3<f64>,
) -> Result<Verdict> {
    let problem = ws.problem;
    let mut trial = {
        let frame = ws.frame(target, Some(cur))?;
        let m = strategy.merit(&frame.correspondences(problem));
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
                let m = strategy.merit(&frame.correspondences(problem));
                if m <= merit {
                    return Ok(Verdict::Accept(Trial {
                        frame,
                        merit: m,
                        factor,
                    }));
                }
            }
            Ok(Verdict::NoDescent)
        }
        Acceptance::TrustRegion => {
            if trial.merit > merit {
                if let Some(g) = strategy.correct(&trial.frame.correspondences(problem))? {
                    let frame = ws.frame(g, Some(cur))?;
                    let m = strategy.merit(&frame.correspondences(problem));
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
                Ok(Verdict::Reject)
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
