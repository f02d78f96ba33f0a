//! Adaptive probing (thesis §7.2): while the bounds miss the requirement, probe the candidate
//! that raises the smallest eigenvalue of the information matrix JᵀJ most, and localize again
//! (warm-started: the touches so far keep their foot-point parameters).

use super::context::{requirement_met, Context};
use super::fit::{localize_robust, Fit, FitReport, Touches};
use super::options::SetupError;
use super::probing::probe_one;
use crate::plan::{face_plan, PlannedPoint};
use crate::probe::Machine;
use nalgebra::{Matrix6, Vector3, Vector6};
use tolerance::{reliability, Reliability};

/// The information row of a point for the 6 motions: (n, (x − c) × n / ρ) in centered, scaled
/// coordinates.
fn info_row(x: &Vector3<f64>, n: &Vector3<f64>, c: &Vector3<f64>, rho: f64) -> Vector6<f64> {
    let m = (x - c).cross(n) / rho;
    Vector6::new(n.x, n.y, n.z, m.x, m.y, m.z)
}

/// The adaptive stage: probes until the requirement is met, the budget is spent or no candidate
/// is left; `fit` and `rel` follow every new touch. Returns the stage's report and how many
/// candidates were probed and missed.
pub(super) fn probe_adaptively(
    machine: &mut dyn Machine,
    ctx: &Context<'_>,
    centers: &mut Touches,
    fit: &mut Fit,
    rel: &mut Reliability,
    g0: &lie::Subalgebra<f64>,
) -> Result<(FitReport, usize, usize), SetupError> {
    let candidates_of_face = ctx.options.candidates;
    let mut candidates: Vec<PlannedPoint> = (0..ctx.model.faces().len())
        .flat_map(|f| {
            face_plan(
                ctx.model,
                ctx.solvers,
                f,
                candidates_of_face,
                ctx.options.margin,
                ctx.options.clearance,
            )
        })
        .collect();
    let mut probed = 0;
    let mut missed = 0;
    let mut iterations = 0;
    let mut rounds = 0;
    let mut rejected = 0;
    let mut history = Vec::new();
    while requirement_met(rel, ctx.options.requirement) == Some(false)
        && centers.len() < ctx.options.budget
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
        match probe_one(machine, &p, &fit.pose, centers.len())? {
            Some(x) => {
                centers.push((x, p.face));
                probed += 1;
            }
            None => {
                missed += 1;
                continue;
            }
        }
        *fit = localize_robust(
            ctx.model,
            ctx.homing,
            centers,
            ctx.radius,
            &fit.pose,
            Some(fit),
            ctx.options,
        )?;
        rejected += fit.rejected;
        iterations += fit.iterations;
        rounds += fit.rounds;
        history.extend(fit.history.iter().copied());
        *rel = reliability(&fit.problem, &fit.pose, g0, ctx.options.confidence)?;
    }
    let report = FitReport {
        pose: fit.pose,
        iterations,
        rounds,
        history,
        rejected,
    };
    Ok((report, probed, missed))
}
