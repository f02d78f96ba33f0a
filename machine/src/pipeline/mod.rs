//! The computer-aided setup pipeline (thesis Fig. 6.6): preliminary probing from a rough guess,
//! preliminary pose, automatic probing of the full plan, stylus-radius compensation, final pose,
//! reliability bounds, adaptive probing until the bounds meet the requirement (thesis §7.2).

mod adaptive;
mod fit;
mod probing;

pub use fit::compensate;
pub use probing::preliminary_plan;

use crate::plan::{face_plan, PlannedPoint, Sampling};
use crate::probe::{Machine, MachineError};
use fit::{fit_residuals, localize_robust, FitReport};
use homing::{HomeSurface, ModelHoming};
use lie::SE3;
use localize::Measurement;
use nalgebra::Vector3;
use probing::probe_plan;
use std::time::Instant;
use surfaces::Model;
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

/// What the stages share.
pub(super) struct Context<'a> {
    pub(super) model: &'a Model,
    pub(super) solvers: &'a [HomeSurface],
    pub(super) homing: &'a ModelHoming,
    pub(super) radius: f64,
    pub(super) options: &'a SetupOptions,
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
        let ctx = Context {
            model,
            solvers: &solvers,
            homing: &homing,
            radius,
            options,
        };
        let (report, probed, missed) =
            adaptive::probe_adaptively(machine, &ctx, &mut centers, &mut fit, &mut rel, &g0)?;
        pose = fit.pose;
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
