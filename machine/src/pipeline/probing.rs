//! Probing: the preliminary plan and the probe moves of a plan.

use super::fit::Touches;
use super::options::{SetupError, SetupOptions};
use crate::plan::{face_plan, PlannedPoint, Sampling};
use crate::probe::{Machine, MachineError, ProbeOutcome};
use homing::HomeSurface;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::{AnySurface, Model};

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
            f.outward_normal(d.u.middle(), d.v.middle()).map(|n| (i, n))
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
pub(super) fn probe_one(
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
pub(super) fn probe_plan(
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
