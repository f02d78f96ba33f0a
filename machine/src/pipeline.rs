//! The computer-aided setup pipeline (thesis Fig. 6.6): preliminary probing from a rough guess,
//! preliminary pose, automatic probing of the full plan, stylus-radius compensation, final pose,
//! reliability bounds, adaptive probing until the bounds meet the requirement (thesis §7.2).

use crate::plan::{face_plan, PlannedPoint, Sampling};
use crate::probe::{Machine, MachineError, ProbeOutcome};
use homing::{HomeSurface, ModelHoming};
use lie::SE3;
use localize::{localize_warm, HongTan, LocalizeOptions, Measurement, Problem, Status};
use nalgebra::{Matrix6, Vector3, Vector6};
use std::time::Instant;
use surfaces::{AnySurface, Model};
use tolerance::{reliability, Reliability};

/// Errors of the setup pipeline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// A machine error.
    #[error(transparent)]
    Machine(#[from] MachineError),
    /// A localization error.
    #[error(transparent)]
    Localize(#[from] localize::Error),
    /// A reliability error.
    #[error(transparent)]
    Tolerance(#[from] tolerance::Error),
    /// The preliminary probing found too few points.
    #[error("preliminary probing touched only {touched} of {planned} points: give a closer guess of the pose or a larger clearance")]
    Preliminary {
        /// Points planned.
        planned: usize,
        /// Points touched.
        touched: usize,
    },
    /// An invalid option.
    #[error("setup option {0}: {1}")]
    BadOption(&'static str, &'static str),
    /// The localization of the touches diverged: its pose is not used.
    #[error("the localization of {points} touches diverged after {iterations} iterations: check the probe data and the guess of the pose")]
    Diverged {
        /// Touches localized.
        points: usize,
        /// Iterations run.
        iterations: usize,
    },
}

/// Options of the pipeline.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SetupOptions {
    /// Confidence of the reliability bounds (default 0.99).
    pub confidence: f64,
    /// Required accuracy: translation bound (model units) and rotation bound (degrees); both
    /// methods' bounds must meet it. `None`: no adaptive probing.
    pub requirement: Option<(f64, f64)>,
    /// The full plan: a grid per face (default 3 × 3).
    pub grid: (usize, usize),
    /// Skip the full plan: after the preliminary pose, add points adaptively only (default false).
    pub adaptive_only: bool,
    /// Adaptive probing candidates: a grid per face (default 6 × 6).
    pub candidates: (usize, usize),
    /// The largest total number of probe points (default 400).
    pub budget: usize,
    /// Approach clearance of the full plan (default 5).
    pub clearance: f64,
    /// Approach clearance of the preliminary probing, which must exceed the error of the guess
    /// (default 15).
    pub preliminary_clearance: f64,
    /// Parameter margin kept free along the faces' edges (default 0.1).
    pub margin: f64,
    /// Stylus-radius compensation (default true; off shows what it is worth): the stylus
    /// centers are fitted to the faces offset by the radius, inside the one localization.
    pub compensate: bool,
}

impl Default for SetupOptions {
    fn default() -> Self {
        Self {
            confidence: 0.99,
            requirement: None,
            grid: (3, 3),
            adaptive_only: false,
            candidates: (6, 6),
            budget: 400,
            clearance: 5.0,
            preliminary_clearance: 15.0,
            margin: 0.1,
            compensate: true,
        }
    }
}

/// What one stage did.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Stage {
    /// "preliminary", "full plan", "adaptive".
    pub name: &'static str,
    /// Points probed in this stage (touches).
    pub probed: usize,
    /// Probe moves that missed (or started in contact).
    pub missed: usize,
    /// Touches rejected as gross outliers (another face touched than planned).
    pub rejected: usize,
    /// Total points after the stage.
    pub points: usize,
    /// Localization iterations over the compensation rounds.
    pub iterations: usize,
    /// Localization runs (the stylus compensation is inside each run: one per localization,
    /// more when gross outliers were dropped and the points localized again).
    pub compensation_rounds: usize,
    /// The objective per iteration, over all rounds.
    pub objective_history: Vec<f64>,
    /// The pose after the stage.
    pub pose: SE3<f64>,
    /// Wall time.
    pub seconds: f64,
}

/// Observers get each stage as it ends (progress on the command line).
pub trait StageObserver {
    /// A stage ended.
    fn stage(&mut self, stage: &Stage);
}

/// The result of a setup.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct SetupResult {
    /// The final pose (model → machine).
    pub pose: SE3<f64>,
    /// The stages in order.
    pub stages: Vec<Stage>,
    /// The probed stylus centers (machine frame) with their planned faces.
    pub centers: Vec<(Vector3<f64>, usize)>,
    /// The compensated surface points of the final localization.
    pub measurements: Vec<Measurement>,
    /// Signed distances of the compensated points at the final pose.
    pub residuals: Vec<f64>,
    /// Reliability of the final pose.
    pub reliability: Reliability,
    /// Whether the bounds meet the requirement (None without one).
    pub requirement_met: Option<bool>,
}

/// The compensated points y_i = c_i − r R n_i, n_i the contact normal at the foot point of
/// g⁻¹c_i on its face: the stylus center lies on the offset surface, g⁻¹c = x + r n(x), and the
/// foot point of g⁻¹c on the face is the contact point x (for r below the radii of curvature on
/// the side of the stylus). Both c and the result are in the machine frame; the normal is
/// rotated by R into it (the printed formula applies the model-frame normal directly). The
/// contact normal is the face's normal inside the face and, for a stylus touching an edge, the
/// direction from the edge point to the center ([`localize::problem::distance_gradient`]).
pub fn compensate(
    homing: &ModelHoming,
    centers: &[(Vector3<f64>, usize)],
    radius: f64,
    pose: &SE3<f64>,
) -> Result<Vec<Vector3<f64>>, SetupError> {
    if radius == 0.0 {
        return Ok(centers.iter().map(|(c, _)| *c).collect());
    }
    let q: Vec<Vector3<f64>> = centers
        .iter()
        .map(|(c, _)| pose.inverse_act_point(c))
        .collect();
    let faces: Vec<usize> = centers.iter().map(|(_, f)| *f).collect();
    let feet = homing
        .foot_points(&q, &faces, &[])
        .map_err(localize::Error::from)?;
    let l = homing.scale();
    Ok(centers
        .iter()
        .zip(&feet)
        .zip(&q)
        .map(|(((c, _), f), qi)| {
            c - pose
                .rotation()
                .act(&localize::problem::distance_gradient(f, qi, l))
                * radius
        })
        .collect())
}

/// A localization of the probed centers.
struct Fit {
    pose: SE3<f64>,
    problem: Problem,
    iterations: usize,
    rounds: usize,
    history: Vec<f64>,
    rejected: usize,
    /// The foot points at `pose` (offsets applied), one per touch.
    feet: Vec<homing::FootPoint>,
}

/// What a stage reports of its localization.
struct FitReport {
    pose: SE3<f64>,
    iterations: usize,
    rounds: usize,
    history: Vec<f64>,
    rejected: usize,
}

impl Fit {
    fn report(&self) -> FitReport {
        FitReport {
            pose: self.pose,
            iterations: self.iterations,
            rounds: self.rounds,
            history: self.history.clone(),
            rejected: self.rejected,
        }
    }
}

impl Stage {
    fn of(
        name: &'static str,
        probed: usize,
        missed: usize,
        points: usize,
        f: FitReport,
        t: Instant,
    ) -> Self {
        Stage {
            name,
            probed,
            missed,
            rejected: f.rejected,
            points,
            iterations: f.iterations,
            compensation_rounds: f.rounds,
            objective_history: f.history,
            pose: f.pose,
            seconds: t.elapsed().as_secs_f64(),
        }
    }
}

/// A touch is a gross outlier beyond this many robust standard deviations (1.4826·median |d|).
/// Probe noise beyond 5σ has probability 6e-7 per point; a touch of the wrong face near an edge
/// may lie only 5-6σ off, which the earlier factor 8 let through (bracket, seed 5: 0.012 mm at
/// σ = 0.002 biased the pose by 0.008 mm).
const OUTLIER_FACTOR: f64 = 5.0;

/// Touches with their planned faces (machine frame stylus centers).
type Touches = Vec<(Vector3<f64>, usize)>;

/// The signed distances of the fit's points at its pose.
fn fit_residuals(fit: &Fit) -> Vec<f64> {
    fit.feet.iter().map(|f| f.signed_distance).collect()
}

/// Warm starts for `n` touches whose first `fit.feet.len()` are those of `fit` (in order):
/// their last foot-point parameters, none for the touches added since.
fn warm_starts(fit: Option<&Fit>, n: usize) -> Vec<Option<(f64, f64)>> {
    let mut w: Vec<Option<(f64, f64)>> = fit
        .map(|f| f.feet.iter().map(|x| Some((x.u, x.v))).collect())
        .unwrap_or_default();
    w.truncate(n);
    w.resize(n, None);
    w
}

/// Drops the touches whose residual at the fitted pose is a gross outlier (a probe that touched
/// another face than planned, e.g. near an edge): |d| > 5 max(1.4826·median |d|, 1e-6·L). Returns
/// how many were dropped (none when too few would be left).
fn reject_outliers(centers: &mut Touches, residuals: &[f64], l: f64) -> usize {
    let mut a: Vec<f64> = residuals.iter().map(|r| r.abs()).collect();
    a.sort_by(f64::total_cmp);
    let sigma = (1.4826 * a[a.len() / 2]).max(1e-6 * l);
    let keep: Vec<bool> = residuals
        .iter()
        .map(|r| r.abs() <= OUTLIER_FACTOR * sigma)
        .collect();
    let dropped = keep.iter().filter(|k| !**k).count();
    if dropped == 0 || centers.len() - dropped < 7 {
        return 0;
    }
    let mut i = 0;
    centers.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    dropped
}

/// Localization with the compensation iteration and gross-outlier rejection (up to three times).
fn localize_robust(
    model: &Model,
    homing: &ModelHoming,
    centers: &mut Touches,
    radius: f64,
    start: &SE3<f64>,
    previous: Option<&Fit>,
    options: &SetupOptions,
) -> Result<Fit, SetupError> {
    let warm = warm_starts(previous, centers.len());
    let mut fit = localize_compensated(model, homing, centers, radius, start, &warm, options)?;
    for _ in 0..3 {
        let res = fit_residuals(&fit);
        let dropped = reject_outliers(centers, &res, model.size());
        if dropped == 0 {
            break;
        }
        let next = localize_compensated(model, homing, centers, radius, &fit.pose, &[], options)?;
        let mut history = std::mem::take(&mut fit.history);
        history.extend(next.history.iter().copied());
        fit = Fit {
            iterations: fit.iterations + next.iterations,
            rounds: fit.rounds + next.rounds,
            rejected: fit.rejected + dropped,
            history,
            ..next
        };
    }
    Ok(fit)
}

/// Localization of the stylus centers with the stylus-radius compensation inside the one loop:
/// each center is a measurement at offset r from its face (target x + r n, residual d − r), which
/// reaches the fixed point of the iteration of thesis §6.4.2 (compensate at the current pose,
/// localize, repeat): at every pose the compensated point c − rRn lies on the normal line of
/// the same foot point, so both objectives and their gradients agree there. A run that diverges
/// is an error, never a pose.
fn localize_compensated(
    model: &Model,
    homing: &ModelHoming,
    centers: &[(Vector3<f64>, usize)],
    radius: f64,
    start: &SE3<f64>,
    warm: &[Option<(f64, f64)>],
    options: &SetupOptions,
) -> Result<Fit, SetupError> {
    let r = if options.compensate { radius } else { 0.0 };
    let ids: Vec<&str> = model.faces().iter().map(|f| f.id()).collect();
    let m: Vec<Measurement> = centers
        .iter()
        .map(|(c, f)| Measurement::new(*c, ids[*f]).with_offset(r))
        .collect();
    let problem = Problem::with_homing(model.clone(), homing.clone(), &m)?;
    let local = LocalizeOptions::new().with_max_iterations(200);
    let res = localize_warm(&problem, &mut HongTan, start, warm, &local, None)?;
    if res.status == Status::Diverged {
        return Err(SetupError::Diverged {
            points: centers.len(),
            iterations: res.iterations,
        });
    }
    Ok(Fit {
        pose: res.pose,
        problem,
        iterations: res.iterations,
        rounds: 1,
        history: res.objective_history,
        rejected: 0,
        feet: res.foot_points,
    })
}

/// The preliminary plan: three points on each of three plane faces with independent normals
/// (|det| > 0.3; the triple with the largest |det| times the smallest face width, so that a rough
/// guess still lands on the faces), or else six Hammersley points on the largest face.
pub fn preliminary_plan(
    model: &Model,
    solvers: &[HomeSurface],
    options: &SetupOptions,
) -> Vec<PlannedPoint> {
    let extent = |i: usize| {
        let d = model.faces()[i].domain();
        let len = |x: surfaces::Interval| if x.is_bounded() { x.length() } else { 1e3 };
        len(d.u).min(len(d.v))
    };
    let planes: Vec<(usize, Vector3<f64>)> = model
        .faces()
        .iter()
        .enumerate()
        .filter(|(_, f)| matches!(f.surface(), AnySurface::Plane(_)))
        .filter_map(|(i, f)| {
            let d = f.domain();
            let mid = |i: surfaces::Interval| {
                if i.is_bounded() {
                    0.5 * (i.min + i.max)
                } else {
                    0.0
                }
            };
            f.outward_normal(mid(d.u), mid(d.v)).map(|n| (i, n))
        })
        .collect();
    let mut best: Option<(f64, [usize; 3])> = None;
    for a in 0..planes.len() {
        for b in a + 1..planes.len() {
            for c in b + 1..planes.len() {
                let det = planes[a].1.dot(&planes[b].1.cross(&planes[c].1)).abs();
                if det <= 0.3 {
                    continue;
                }
                // Independent normals on faces wide enough for a rough guess.
                let score = det
                    * extent(planes[a].0)
                        .min(extent(planes[b].0))
                        .min(extent(planes[c].0));
                if best.is_none_or(|(d, _)| score > d + 1e-9) {
                    best = Some((score, [planes[a].0, planes[b].0, planes[c].0]));
                }
            }
        }
    }
    let pc = options.preliminary_clearance;
    match best {
        Some((_, faces)) => faces
            .iter()
            .flat_map(|&f| face_plan(model, solvers, f, Sampling::Hammersley(3), 0.2, pc))
            .collect(),
        _ => {
            let largest = (0..model.faces().len())
                .max_by(|a, b| {
                    model.faces()[*a]
                        .size()
                        .total_cmp(&model.faces()[*b].size())
                })
                .unwrap_or(0);
            face_plan(model, solvers, largest, Sampling::Hammersley(6), 0.15, pc)
        }
    }
}

/// One probe move; a miss, or a stylus already in contact at the start (a point too close to
/// another face for the current pose), gives `None`.
fn probe_one(
    machine: &mut dyn Machine,
    p: &PlannedPoint,
    pose: &SE3<f64>,
    tag: usize,
) -> Result<Option<Vector3<f64>>, SetupError> {
    match machine.probe(&p.request(pose, 2.0 * machine.stylus_radius() + 1.0, tag)) {
        Ok(ProbeOutcome::Touch(c)) => Ok(Some(c)),
        Ok(ProbeOutcome::Miss) | Err(MachineError::StartsInContact(_)) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

/// Probes the plan with the workpiece assumed at `pose`; returns the touches with their faces.
fn probe_plan(
    machine: &mut dyn Machine,
    plan: &[PlannedPoint],
    pose: &SE3<f64>,
) -> Result<(Touches, usize), SetupError> {
    let mut touches = Vec::new();
    let mut missed = 0;
    for (tag, p) in plan.iter().enumerate() {
        match probe_one(machine, p, pose, tag)? {
            Some(c) => touches.push((c, p.face)),
            None => missed += 1,
        }
    }
    Ok((touches, missed))
}

fn requirement_met(rel: &Reliability, req: Option<(f64, f64)>) -> Option<bool> {
    req.map(|(t, r)| {
        rel.f_test
            .translation_bound
            .max(rel.covariance.bounds.translation_bound)
            <= t
            && rel
                .f_test
                .rotation_bound_deg
                .max(rel.covariance.bounds.rotation_bound_deg)
                <= r
    })
}

/// The information row of a point for the 6 motions: (n, (x − c) × n / ρ) in centered, scaled
/// coordinates.
fn info_row(x: &Vector3<f64>, n: &Vector3<f64>, c: &Vector3<f64>, rho: f64) -> Vector6<f64> {
    let m = (x - c).cross(n) / rho;
    Vector6::new(n.x, n.y, n.z, m.x, m.y, m.z)
}

/// Runs the setup of `model` on `machine` from the operator's rough `guess` of the pose.
pub fn run_setup(
    machine: &mut dyn Machine,
    model: &Model,
    guess: &SE3<f64>,
    options: &SetupOptions,
    mut observer: Option<&mut dyn StageObserver>,
) -> Result<SetupResult, SetupError> {
    if !(options.confidence > 0.0 && options.confidence < 1.0) {
        return Err(SetupError::BadOption(
            "confidence",
            "must lie strictly between 0 and 1",
        ));
    }
    if !(options.clearance > 0.0 && options.preliminary_clearance > 0.0) {
        return Err(SetupError::BadOption("clearance", "must be positive"));
    }
    let solvers: Vec<HomeSurface> = model.faces().iter().map(HomeSurface::new).collect();
    let homing = ModelHoming::new(model);
    let radius = machine.stylus_radius();
    let mut stages = Vec::new();
    let mut emit = |s: Stage, stages: &mut Vec<Stage>| {
        if let Some(o) = observer.as_deref_mut() {
            o.stage(&s);
        }
        stages.push(s);
    };

    // Preliminary probing and pose.
    let t = Instant::now();
    let pre = preliminary_plan(model, &solvers, options);
    let (mut centers, missed) = probe_plan(machine, &pre, guess)?;
    if centers.len() < 6 {
        return Err(SetupError::Preliminary {
            planned: pre.len(),
            touched: centers.len(),
        });
    }
    let mut fit = localize_robust(model, &homing, &mut centers, radius, guess, None, options)?;
    let mut pose = fit.pose;
    let preliminary = fit.report();
    emit(
        Stage::of(
            "preliminary",
            centers.len(),
            missed,
            centers.len(),
            preliminary,
            t,
        ),
        &mut stages,
    );

    // The full plan.
    if !options.adaptive_only {
        let t = Instant::now();
        let (nu, nv) = options.grid;
        let plan: Vec<PlannedPoint> = (0..model.faces().len())
            .flat_map(|f| {
                face_plan(
                    model,
                    &solvers,
                    f,
                    Sampling::Grid(nu, nv),
                    options.margin,
                    options.clearance,
                )
            })
            .collect();
        let (more, missed) = probe_plan(machine, &plan, &pose)?;
        let probed = more.len();
        centers.extend(more);
        fit = localize_robust(
            model,
            &homing,
            &mut centers,
            radius,
            &pose,
            Some(&fit),
            options,
        )?;
        pose = fit.pose;
        let report = fit.report();
        emit(
            Stage::of("full plan", probed, missed, centers.len(), report, t),
            &mut stages,
        );
    }
    let g0 = fit.problem.symmetry().clone();
    let mut rel = reliability(&fit.problem, &pose, &g0, options.confidence)?;

    // Adaptive probing: the candidate that raises the smallest eigenvalue of JᵀJ most.
    if requirement_met(&rel, options.requirement) == Some(false) && centers.len() < options.budget {
        let t = Instant::now();
        let (cu, cv) = options.candidates;
        let mut candidates: Vec<PlannedPoint> = (0..model.faces().len())
            .flat_map(|f| {
                face_plan(
                    model,
                    &solvers,
                    f,
                    Sampling::Grid(cu, cv),
                    options.margin,
                    options.clearance,
                )
            })
            .collect();
        let mut probed = 0;
        let mut missed = 0;
        let mut iterations = 0;
        let mut rounds = 0;
        let mut rejected = 0;
        let mut history = Vec::new();
        while requirement_met(&rel, options.requirement) == Some(false)
            && centers.len() < options.budget
            && !candidates.is_empty()
        {
            // Current information about the centroid of the contact points (model frame; the
            // stylus centers lie r off them along the normals).
            let feet = &fit.feet;
            let x: Vec<Vector3<f64>> = feet
                .iter()
                .zip(fit.problem.offsets())
                .map(|(f, o)| f.point - f.normal * *o)
                .collect();
            let c = x.iter().sum::<Vector3<f64>>() / x.len() as f64;
            let rho = (x.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / x.len() as f64)
                .sqrt()
                .max(1e-9);
            let mut h = Matrix6::zeros();
            for (xi, f) in x.iter().zip(feet) {
                let j = info_row(xi, &f.normal, &c, rho);
                h += j * j.transpose();
            }
            let (best, _) = candidates
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let j = info_row(&p.point, &p.normal, &c, rho);
                    let lam = (h + j * j.transpose())
                        .try_symmetric_eigen(f64::EPSILON, lie::MAX_SWEEPS)
                        .map_or(f64::NEG_INFINITY, |e| e.eigenvalues.min());
                    (i, lam)
                })
                .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
            let p = candidates.swap_remove(best);
            match probe_one(machine, &p, &pose, centers.len())? {
                Some(x) => {
                    centers.push((x, p.face));
                    probed += 1;
                }
                None => {
                    missed += 1;
                    continue;
                }
            }
            fit = localize_robust(
                model,
                &homing,
                &mut centers,
                radius,
                &pose,
                Some(&fit),
                options,
            )?;
            rejected += fit.rejected;
            pose = fit.pose;
            iterations += fit.iterations;
            rounds += fit.rounds;
            history.extend(fit.history.iter().copied());
            rel = reliability(&fit.problem, &pose, &g0, options.confidence)?;
        }
        let report = FitReport {
            pose,
            iterations,
            rounds,
            history,
            rejected,
        };
        emit(
            Stage::of("adaptive", probed, missed, centers.len(), report, t),
            &mut stages,
        );
    }
    let radius_used = if options.compensate { radius } else { 0.0 };
    let residuals = fit_residuals(&fit);
    Ok(SetupResult {
        pose,
        requirement_met: requirement_met(&rel, options.requirement),
        measurements: compensate(&homing, &centers, radius_used, &pose)?
            .into_iter()
            .zip(&centers)
            .map(|(y, (_, f))| Measurement::new(y, model.faces()[*f].id()))
            .collect(),
        stages,
        centers,
        residuals,
        reliability: rel,
    })
}
