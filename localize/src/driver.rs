//! The alternating driver (thesis Algorithm 1): foot points with g fixed, then a transform update
//! with the foot points fixed, until a termination criterion holds.

use crate::error::Result;
use crate::linear::NormalEquations;
use crate::options::{LocalizeOptions, RelativeTest};
use crate::problem::Problem;
use crate::result::{ConvergedBy, Iteration, LocalizeResult, Observer, Status, Timings};
use crate::strategies::hong_tan::point_to_plane_step;
use crate::strategy::{Correspondences, Update, UpdateStrategy};
use homing::FootPoint;
use lie::{Twist, SE3};
use nalgebra::Vector3;
use std::time::{Duration, Instant};

/// The foot points of g⁻¹ y_i and the quantities the strategies need, for one pose.
struct Frame {
    pose: SE3<f64>,
    transformed: Vec<Vector3<f64>>,
    feet: Vec<FootPoint>,
    objective: f64,
}

struct Workspace<'a> {
    problem: &'a Problem,
    foot_time: Duration,
}

impl Workspace<'_> {
    /// The frame of `pose`, warm-starting each foot point from `previous` (a warm start that does
    /// not prove itself falls back to the cold search inside `homing`).
    fn frame(&mut self, pose: SE3<f64>, previous: Option<&Frame>) -> Result<Frame> {
        let t = Instant::now();
        let transformed: Vec<Vector3<f64>> = self
            .problem
            .points()
            .iter()
            .map(|y| pose.inverse_act_point(y))
            .collect();
        let warm: Vec<Option<(f64, f64)>> = previous.map_or_else(Vec::new, |p| {
            p.feet.iter().map(|f| Some((f.u, f.v))).collect()
        });
        let feet = self
            .problem
            .homing()
            .foot_points(&transformed, self.problem.faces(), &warm)?;
        let objective = feet
            .iter()
            .zip(self.problem.weights())
            .map(|(f, w)| w * f.signed_distance * f.signed_distance)
            .sum();
        self.foot_time += t.elapsed();
        Ok(Frame {
            pose,
            transformed,
            feet,
            objective,
        })
    }
}

/// The twists that points with these feet cannot determine: the null space of the rows
/// (n_i, x_i × n_i) of the point-to-plane Jacobian, in centered and scaled coordinates, inside
/// `subspace` when given.
pub fn undetermined_twists(
    feet: &[FootPoint],
    weights: &[f64],
    length_scale: f64,
    rank_tolerance: f64,
    subspace: Option<&[Twist<f64>]>,
) -> Vec<Twist<f64>> {
    let w: f64 = weights.iter().sum();
    let center = feet
        .iter()
        .zip(weights)
        .fold(Vector3::zeros(), |a, (f, wi)| a + f.point * *wi)
        / w;
    let mut ne = NormalEquations::new(center, length_scale);
    for (f, wi) in feet.iter().zip(weights) {
        ne.add(&f.normal, &(f.point - center).cross(&f.normal), 0.0, *wi);
    }
    match subspace {
        Some(b) => ne.solve_in(b, rank_tolerance).free,
        None => ne.solve(rank_tolerance).free,
    }
}

fn step_size(a: &SE3<f64>, b: &SE3<f64>, l: f64) -> f64 {
    (a.inverse() * *b).log().norm_with_length(l)
}

/// Localizes the problem's points from the initial pose `initial` with `strategy`.
///
/// Degenerate data (points that cannot determine every motion, e.g. all on one plane) are
/// detected from the foot points; the run then takes minimum-norm point-to-plane steps, which do
/// not move along the undetermined twists, and ends with [`Status::Degenerate`] and the
/// `free_twists`.
pub fn localize(
    problem: &Problem,
    strategy: &dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &LocalizeOptions,
    mut observer: Option<&mut dyn Observer>,
) -> Result<LocalizeResult> {
    options.validate()?;
    let start = Instant::now();
    let l = problem.length_scale();
    let total_weight: f64 = problem.weights().iter().sum();
    let floor = options
        .objective_floor
        .unwrap_or(total_weight * (1e-12 * l.min(problem.spread())).powi(2));
    let step_tol = options.step_tolerance.unwrap_or(1e-13 * l);
    let mut ws = Workspace {
        problem,
        foot_time: Duration::ZERO,
    };
    let mut update_time = Duration::ZERO;
    let mut cur = ws.frame(*initial, None)?;
    let far = options.divergence_distance.unwrap_or(10.0 * l);
    let centroid = problem.centroid();
    let start_centroid = initial.inverse_act_point(&centroid);
    let e0 = cur.objective;
    let mut history = vec![e0];
    let mut free = undetermined_twists(
        &cur.feet,
        problem.weights(),
        l,
        options.rank_tolerance,
        strategy.subspace(),
    );
    let mut status = Status::MaxIterations;
    let mut iterations = 0;
    if !e0.is_finite() {
        status = Status::Diverged;
    } else if e0 <= floor {
        status = Status::Converged {
            by: ConvergedBy::ObjectiveFloor,
        };
    }
    while matches!(status, Status::MaxIterations) && iterations < options.max_iterations {
        iterations += 1;
        let t = Instant::now();
        let feet: Vec<Vector3<f64>> = cur.feet.iter().map(|f| f.point).collect();
        let normals: Vec<Vector3<f64>> = cur.feet.iter().map(|f| f.normal).collect();
        let c = Correspondences {
            pose: &cur.pose,
            measured: problem.points(),
            transformed: &cur.transformed,
            feet: &feet,
            normals: &normals,
            weights: problem.weights(),
            length_scale: l,
        };
        let fallback = |c: &Correspondences<'_>| {
            *c.pose * SE3::exp(&point_to_plane_step(c, strategy.subspace()).twist)
        };
        let proposal = if free.is_empty() || strategy.handles_degeneracy() {
            match strategy.update(&c) {
                Update::Pose(g) => g,
                Update::Singular => fallback(&c),
            }
        } else {
            fallback(&c)
        };
        update_time += t.elapsed();
        if !proposal.to_homogeneous().iter().all(|x| x.is_finite()) {
            status = Status::Diverged;
            break;
        }
        // The new frame, with the line-search safeguard if asked.
        let mut factor = 1.0;
        let mut next = ws.frame(proposal, Some(&cur))?;
        if options.line_search && !(next.objective <= cur.objective) {
            let dir = (cur.pose.inverse() * proposal).log();
            let mut accepted = false;
            for _ in 0..30 {
                factor *= 0.5;
                let trial = cur.pose * SE3::exp(&dir.scale(factor));
                next = ws.frame(trial, Some(&cur))?;
                if next.objective <= cur.objective {
                    accepted = true;
                    break;
                }
            }
            if !accepted {
                // No descent along the update: the current pose is a stationary point.
                status = Status::Converged {
                    by: ConvergedBy::StepSize,
                };
                break;
            }
        }
        let step = step_size(&cur.pose, &next.pose, l);
        let previous = cur.objective;
        cur = next;
        history.push(cur.objective);
        if let Some(o) = observer.as_deref_mut() {
            o.observe(&Iteration {
                k: iterations,
                pose: cur.pose,
                objective: cur.objective,
                step,
                step_factor: factor,
            });
        }
        if !cur.objective.is_finite()
            || cur.objective > options.divergence_factor * e0.max(floor)
            || cur.pose.translation().norm() > 1e6 * l
        {
            status = Status::Diverged;
        } else if cur.objective <= floor {
            status = Status::Converged {
                by: ConvergedBy::ObjectiveFloor,
            };
        } else if step <= step_tol {
            status = Status::Converged {
                by: ConvergedBy::StepSize,
            };
        } else if previous > 0.0 && {
            let change = 1.0 - cur.objective / previous;
            match options.relative_test {
                RelativeTest::Decrease => change >= 0.0 && change < options.relative_decrease,
                RelativeTest::Change => change.abs() <= options.relative_decrease,
            }
        } {
            status = Status::Converged {
                by: ConvergedBy::RelativeDecrease,
            };
        }
        // A degenerate configuration can be transient (far from the optimum the foot points may
        // all lie on one curve): test again at every iteration while it lasts, and every eighth
        // otherwise.
        if !free.is_empty() || iterations % 8 == 0 {
            free = undetermined_twists(
                &cur.feet,
                problem.weights(),
                l,
                options.rank_tolerance,
                strategy.subspace(),
            );
        }
    }
    let final_free = undetermined_twists(
        &cur.feet,
        problem.weights(),
        l,
        options.rank_tolerance,
        strategy.subspace(),
    );
    if !final_free.is_empty() && status != Status::Diverged {
        status = Status::Degenerate;
    }
    // A run that ends with the points carried far away has run off (along an unbounded surface),
    // whatever stopped it; one that wandered and came back has not.
    if (cur.pose.inverse_act_point(&centroid) - start_centroid).norm() > far {
        status = Status::Diverged;
    }
    Ok(LocalizeResult {
        pose: cur.pose,
        status,
        algorithm: strategy.name(),
        iterations,
        objective_history: history,
        residuals: cur.feet.iter().map(|f| f.signed_distance).collect(),
        free_twists: final_free,
        parameters: cur.feet.iter().map(|f| (f.u, f.v)).collect(),
        timings: Timings {
            foot_points: ws.foot_time,
            updates: update_time,
            total: start.elapsed(),
        },
    })
}
