//! The pipeline's run: preliminary probing and pose, the full plan, adaptive probing.

use super::adaptive;
use super::context::{requirement_met, Context};
use super::fit::{compensate, fit_residuals, localize_robust};
use super::options::{SetupError, SetupOptions};
use super::probing::{preliminary_plan, probe_plan};
use super::stage::{SetupResult, Stage, StageObserver};
use crate::plan::{face_plan, PlannedPoint};
use crate::probe::Machine;
use homing::{HomeSurface, ModelHoming};
use lie::SE3;
use localize::Measurement;
use std::time::Instant;
use surfaces::Model;
use tolerance::reliability;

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
        let plan: Vec<PlannedPoint> = (0..model.faces().len())
            .flat_map(|f| {
                face_plan(
                    model,
                    &solvers,
                    f,
                    options.grid,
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
