//! The evaluation of a specification: the approximate pose, each control's datum reference
//! frame (the datums simulated in order of precedence), then each control in its frame.

use super::control::{self, Free};
use super::datum::{self, Simulated};
use super::frame::{self, Frame};
use super::nominal::{self, Nominal};
use super::result::{ControlResult, DatumResult, GdtResult};
use super::shift;
use super::size;
use super::spec::{Boundary, Characteristic, ControlSpec, DatumRef, Modifier, Spec};
use super::validate::validate;
use crate::error::{Error, Result};
use lie::{Twist, SE3};
use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem, Status};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use surfaces::Model;

/// The indices of the measurements on `faces`.
fn indices(measurements: &[Measurement], faces: &[String]) -> Vec<usize> {
    measurements
        .iter()
        .enumerate()
        .filter(|(_, m)| faces.contains(&m.face))
        .map(|(i, _)| i)
        .collect()
}

fn describe(x: &Twist<f64>) -> String {
    let f = |v: &Vector3<f64>| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    if x.omega.norm() < 1e-12 {
        format!("the translation along {}", f(&x.v.normalize()))
    } else {
        format!("the rotation about {}", f(&x.omega.normalize()))
    }
}

/// Whether the motion ξ moves the nominal feature (ξ is not in its symmetry subgroup).
fn moves(
    face: &surfaces::Face,
    xi: &Twist<f64>,
    scale: f64,
    orientation_only: bool,
    nominal: &Nominal,
) -> Result<bool> {
    if orientation_only {
        // Orientation: only rotations matter, and those about the feature's own direction do
        // not change it.
        let w = xi.omega;
        if w.norm() < 1e-12 {
            return Ok(false);
        }
        let dir = match nominal {
            Nominal::Plane { normal, .. } => *normal,
            Nominal::Axis { direction, .. } => *direction,
            _ => return Ok(true),
        };
        return Ok(w.normalize().cross(&dir).norm() > 1e-9);
    }
    Ok(!face.symmetry(scale)?.contains(xi))
}

struct Evaluated {
    frame: Frame,
    transform: SE3<f64>,
    simulated: Vec<(String, Nominal, Simulated)>,
}

/// Evaluates every control of `spec` on the measured points (machine frame, each labelled with
/// its face).
pub fn evaluate(model: &Model, measurements: &[Measurement], spec: &Spec) -> Result<GdtResult> {
    validate(model, measurements, spec)?;
    let scale = model.size();
    // The approximate pose: a least-squares localization of every point. It only brings the
    // points near the nominal (the datums are fitted after it), but a run that failed or did
    // not converge gives no such pose: the evaluation fails closed instead of guessing one.
    let what = "the approximate localization of the points (least squares, every point)";
    let problem = Problem::new(model.clone(), measurements)
        .map_err(|e| Error::gdt_because(what, Error::Localize(e)))?;
    let run = localize(
        &problem,
        &mut HongTan,
        &problem.initial_pose(),
        &LocalizeOptions::default(),
        None,
    )
    .map_err(|e| Error::gdt_because(what, Error::Localize(e)))?;
    if !(run.status.is_converged() || run.status == Status::Degenerate) {
        return Err(Error::gdt(
            what,
            format!(
                "it ended {} after {} iterations, so the points cannot be placed near the model: check the face labels and the units of the points",
                run.status.reason(),
                run.iterations
            ),
        ));
    }
    let g0 = run.pose;
    let approx: Vec<Vector3<f64>> = measurements
        .iter()
        .map(|m| g0.inverse_act_point(&m.point))
        .collect();
    let nominal_of = |faces: &[String], what: &str| -> Result<Nominal> {
        let fs: Vec<&surfaces::Face> = faces
            .iter()
            .map(|f| model.face(f))
            .collect::<std::result::Result<_, _>>()?;
        nominal::of_feature(&fs, what, scale)
    };
    let mut frames: BTreeMap<Vec<String>, Evaluated> = BTreeMap::new();
    let mut build = |labels: &[String]| -> Result<()> {
        if frames.contains_key(labels) {
            return Ok(());
        }
        let mut done: Vec<(Nominal, Simulated)> = Vec::new();
        let mut sims = Vec::new();
        for l in labels {
            let d = &spec.datums[l];
            let n = nominal_of(&d.faces, &format!("datum {l}"))?;
            let pts: Vec<Vector3<f64>> = indices(measurements, &d.faces)
                .iter()
                .map(|&i| approx[i])
                .collect();
            let s = datum::simulate(l, &n, &pts, d.method, &done)?;
            done.push((n, s));
            sims.push((l.clone(), n, s));
        }
        let frame = frame::frame(&done, scale);
        let transform = g0 * frame.map;
        frames.insert(
            labels.to_vec(),
            Evaluated {
                frame,
                transform,
                simulated: sims,
            },
        );
        Ok(())
    };
    let mut refs_of: Vec<Vec<DatumRef>> = Vec::new();
    for c in &spec.controls {
        let refs: Vec<DatumRef> = c
            .datums
            .iter()
            .map(|d| DatumRef::parse(d).map_err(|m| Error::gdt(format!("control {}", c.id), m)))
            .collect::<Result<_>>()?;
        let labels: Vec<String> = refs.iter().map(|r| r.label.clone()).collect();
        build(&labels)?;
        refs_of.push(refs);
    }
    let mut controls = Vec::new();
    for (c, refs) in spec.controls.iter().zip(&refs_of) {
        let labels: Vec<String> = refs.iter().map(|r| r.label.clone()).collect();
        let ev = &frames[&labels];
        controls.push(control(model, measurements, spec, c, refs, ev, g0, scale)?);
    }
    // The reported frame: the controls' longest datum system.
    let (transform, datums, free) = match frames.iter().max_by_key(|(k, _)| k.len()) {
        Some((labels, ev)) if !labels.is_empty() => (
            ev.transform,
            labels
                .iter()
                .zip(&ev.frame.fixed)
                .map(|(l, f)| DatumResult {
                    label: l.clone(),
                    method: spec.datums[l].method.as_str(),
                    fixed: f.clone(),
                })
                .collect(),
            ev.frame.free.clone(),
        ),
        _ => (g0, Vec::new(), Vec::new()),
    };
    let sizes = spec
        .sizes
        .iter()
        .map(|s| size::check(model, measurements, s))
        .collect::<Result<Vec<_>>>()?;
    Ok(GdtResult {
        transform,
        datums,
        free,
        controls,
        sizes,
    })
}

/// The motions a control needs fixed that the datums leave free: an error naming one that
/// moves the controlled feature, or the one free rotation an orientation zone may turn about
/// (perpendicularity to A alone), or the one free rotation about an axis a position zone may
/// turn about (a hole positioned to a plane and one datum hole: ASME Y14.5 leaves the
/// unconstrained rotation free).
fn free_rotation(
    c: &ControlSpec,
    refs: &[DatumRef],
    ev: &Evaluated,
    face: &surfaces::Face,
    nominal: &Nominal,
    scale: f64,
    what: &str,
) -> Result<Free> {
    let orientation = matches!(
        c.characteristic,
        Characteristic::Parallelism | Characteristic::Perpendicularity | Characteristic::Angularity
    );
    let mut free_rotation = None;
    let mut free_axis = None;
    let position = c.characteristic == Characteristic::Position;
    // Runout is measured about the datum axis itself: the motions along and about it, which a
    // lone datum axis leaves free, do not change it.
    let runout = matches!(
        c.characteristic,
        Characteristic::CircularRunout | Characteristic::TotalRunout
    );
    if refs.is_empty() || runout {
        return Ok(Free {
            rotation: None,
            axis: None,
        });
    }
    for xi in &ev.frame.free {
        if orientation
            && free_rotation.is_none()
            && xi.omega.norm() > 1e-12
            && moves(face, xi, scale, true, nominal)?
        {
            free_rotation = Some(xi.omega.normalize());
            continue;
        }
        // A free rotation of a position zone: about the datum axis (or through the datum
        // centre) that left it free — the frame states the direction; the axis is the datum's.
        if position && free_axis.is_none() && xi.omega.norm() > 1e-12 {
            let w = xi.omega.normalize();
            let through = ev.simulated.iter().find_map(|(_, n, _)| match n {
                Nominal::Axis {
                    point, direction, ..
                } if direction.cross(&w).norm() < 1e-9 => Some(*point),
                Nominal::Point { center, .. } => Some(*center),
                _ => None,
            });
            if let Some(p) = through {
                // The rotation about the line through p: v = −ω × p.
                let about = Twist::new(-w.cross(&p), w);
                if moves(face, &about, scale, false, nominal)? {
                    free_axis = Some((p, w));
                }
                continue;
            }
        }
        if moves(face, xi, scale, orientation, nominal)? {
            return Err(Error::gdt(
                what,
                format!(
                    "the datums [{}] leave free {}, which moves the controlled feature; add a datum that fixes it",
                    c.datums.join(", "),
                    describe(xi)
                ),
            ));
        }
    }
    Ok(Free {
        rotation: free_rotation,
        axis: free_axis,
    })
}

/// The signed deviations of a profile control's points: at the datum frame's pose, or without
/// datums at the best fit of the controlled faces alone.
fn profile_deviations(
    model: &Model,
    measurements: &[Measurement],
    idx: &[usize],
    datums: bool,
    transform: SE3<f64>,
) -> Result<Vec<f64>> {
    let ms: Vec<Measurement> = idx.iter().map(|&i| measurements[i].clone()).collect();
    let problem = Problem::new(model.clone(), &ms)?;
    let pose = if datums {
        transform
    } else {
        localize(
            &problem,
            &mut HongTan,
            &transform,
            &LocalizeOptions::default(),
            None,
        )?
        .pose
    };
    let (_, feet) = problem.feet_at(&pose)?;
    Ok(feet.iter().map(|f| f.signed_distance).collect())
}

/// What the datum shift of a position control found: the shift, and the value it improved.
struct Shifted {
    shift: Option<Vector3<f64>>,
    unshifted: Option<f64>,
}

/// Datum shift for position with a datum feature of size at MMB or LMB: the frame moves within the
/// simulator to the most favourable admissible place (`m.value` then is the shifted value).
#[allow(clippy::too_many_arguments)]
fn datum_shift(
    c: &ControlSpec,
    refs: &[DatumRef],
    ev: &Evaluated,
    spec: &Spec,
    measurements: &[Measurement],
    transform: &SE3<f64>,
    nominal: &Nominal,
    q: &[Vector3<f64>],
    m: &mut control::Measured,
) -> Result<Shifted> {
    let none = Shifted {
        shift: None,
        unshifted: None,
    };
    if c.characteristic != Characteristic::Position {
        return Ok(none);
    }
    let Some((r, (_, n, _))) = refs
        .iter()
        .zip(&ev.simulated)
        .find(|(r, (_, n, _))| r.boundary.is_some() && matches!(n, Nominal::Axis { .. }))
    else {
        return Ok(none);
    };
    let mmb = r.boundary == Some(Boundary::Mmb);
    let name = if mmb { "MMB" } else { "LMB" };
    let (
        Nominal::Axis {
            point: dp,
            direction: da,
            internal: din,
            ..
        },
        Nominal::Axis {
            point,
            direction,
            internal,
            ..
        },
    ) = (*n, *nominal)
    else {
        return Ok(none);
    };
    let Some(size) = spec.datums[&r.label].size else {
        return Err(Error::gdt(
            format!("control {}", c.id),
            format!("datum {} at {name} needs its size limits", r.label),
        ));
    };
    // MMB: a hole's smallest size, a pin's largest; LMB the other limit.
    let boundary = if din == mmb {
        size.nominal - size.minus
    } else {
        size.nominal + size.plus
    };
    let dpts: Vec<Vector3<f64>> = indices(measurements, &spec.datums[&r.label].faces)
        .iter()
        .map(|&i| transform.inverse_act_point(&measurements[i].point))
        .collect();
    let sim = shift::Simulator {
        point: dp,
        axis: da,
        points: &dpts,
        radius: 0.5 * boundary,
        outside: din == mmb,
    };
    let (e1, e2, _, _) = control::mating_axis(q, internal, c)?;
    let (tau, v) = shift::best_shift(&sim, &[e1, e2], &point, &direction);
    if v.is_finite() {
        let unshifted = Some(m.value);
        m.value = v;
        Ok(Shifted {
            shift: Some(tau),
            unshifted,
        })
    } else {
        m.note_failure = Some(format!(
            "datum {} does not admit its {name} simulator ({boundary}): the feature is {} than its boundary",
            r.label,
            if din == mmb { "smaller" } else { "larger" }
        ));
        Ok(none)
    }
}

/// Why a control's value is not certified: its fit (named `fit`) did not converge. A control
/// so measured fails closed, whatever its value.
fn uncertified(fit: &str, status: &Status) -> Option<String> {
    (!status.is_converged()).then(|| {
        format!(
            "the {fit} ended {} (not converged): the value is not certified and the control fails closed",
            status.reason()
        )
    })
}

#[allow(clippy::too_many_arguments)]
fn control(
    model: &Model,
    measurements: &[Measurement],
    spec: &Spec,
    c: &ControlSpec,
    refs: &[DatumRef],
    ev: &Evaluated,
    g0: SE3<f64>,
    scale: f64,
) -> Result<ControlResult> {
    let what = format!("control {} ({})", c.id, c.characteristic.as_str());
    let face = model.face(&c.faces[0])?;
    let fs: Vec<&surfaces::Face> = c
        .faces
        .iter()
        .map(|f| model.face(f))
        .collect::<std::result::Result<_, _>>()?;
    // A profile may span features (all around a contour); every other control is of one.
    let nominal = if c.characteristic == Characteristic::Profile {
        nominal::of_faces(&fs, &what)?
    } else {
        nominal::of_feature(&fs, &what, scale)?
    };
    let datum_axis = ev.simulated.first().and_then(|(_, n, _)| match n {
        Nominal::Axis {
            point, direction, ..
        } => Some((*point, *direction)),
        _ => None,
    });
    if c.characteristic == Characteristic::Coaxiality {
        // The zone is coaxial with the datum axis: the feature must be so nominally.
        let Nominal::Axis {
            point, direction, ..
        } = nominal
        else {
            return Err(Error::gdt(
                &what,
                format!(
                    "coaxiality applies to a hole or pin, not a {}",
                    nominal.kind()
                ),
            ));
        };
        let Some((dp, da)) = datum_axis else {
            return Err(Error::gdt(
                &what,
                "coaxiality needs a datum axis (a hole or pin) as its primary datum",
            ));
        };
        if da.cross(&direction).norm() > 1e-9 || control::to_line(&point, &dp, &da) > 1e-6 * scale {
            return Err(Error::gdt(
                &what,
                "the feature is not coaxial with its datum axis (use position for a feature off the axis)",
            ));
        }
    }
    let free = free_rotation(c, refs, ev, face, &nominal, scale, &what)?;
    // A pattern (the drawing's control on several features, split into `ID/1`, `ID/2`, …)
    // turns as one about a free axis: its features' zones may not turn each on its own.
    if free.axis.is_some() {
        if let Some((stem, _)) = c.id.rsplit_once('/') {
            let sibling = spec.controls.iter().any(|o| {
                o.id != c.id
                    && o.id.rsplit_once('/').is_some_and(|(s, _)| s == stem)
                    && o.datums == c.datums
            });
            if sibling {
                return Err(Error::gdt(
                    &what,
                    format!("the datums [{}] leave a rotation free, and the features of the pattern {stem} would turn together about it: a pattern's common rotation is not evaluated yet", c.datums.join(", ")),
                ));
            }
        }
    }
    let idx = indices(measurements, &c.faces);
    let transform = if refs.is_empty() { g0 } else { ev.transform };
    let q: Vec<Vector3<f64>> = idx
        .iter()
        .map(|&i| transform.inverse_act_point(&measurements[i].point))
        .collect();
    let deviations = if c.characteristic == Characteristic::Profile {
        Some(profile_deviations(
            model,
            measurements,
            &idx,
            !refs.is_empty(),
            transform,
        )?)
    } else {
        None
    };
    let mut m = control::measure(
        c,
        &nominal,
        &q,
        &idx,
        datum_axis,
        deviations.as_deref(),
        &free,
    )?;
    let internal = matches!(
        nominal,
        Nominal::Axis { internal: true, .. } | Nominal::Point { internal: true, .. }
    );
    let bonus = match m.size {
        Some(s) => control::bonus(c, s, internal)?,
        None => 0.0,
    };
    // A zone that turns about a free axis is not also shifted (the shift is not explored then:
    // a conservative value).
    let Shifted { shift, unshifted } = if free.axis.is_some() {
        Shifted {
            shift: None,
            unshifted: None,
        }
    } else {
        datum_shift(
            c,
            refs,
            ev,
            spec,
            measurements,
            &transform,
            &nominal,
            &q,
            &mut m,
        )?
    };
    let mut note = m.note_failure.take();
    let mut pass = match m.within {
        Some(w) => w,
        None => m.value <= c.tolerance + bonus + 1e-12 * scale,
    };
    if let (Some(s), Some(Modifier::Mmc | Modifier::Lmc)) = (c.size, c.modifier) {
        let size = m.size.unwrap_or(s.nominal);
        let (lo, hi) = (s.nominal - s.minus, s.nominal + s.plus);
        if size < lo - 1e-12 * scale || size > hi + 1e-12 * scale {
            pass = false;
            note = Some(format!(
                "the size {size:.6} is outside its limits [{lo}, {hi}]"
            ));
        }
    }
    if let Some(why) = uncertified(m.fit, &m.status) {
        pass = false;
        note = Some(match note {
            Some(n) => format!("{n}; {why}"),
            None => why,
        });
    }
    if note.is_some()
        && shift.is_none()
        && unshifted.is_none()
        && m.within.is_none()
        && matches!(
            c.characteristic,
            Characteristic::Position | Characteristic::Coaxiality
        )
    {
        pass = false;
    }
    Ok(ControlResult {
        id: c.id.clone(),
        characteristic: c.characteristic.as_str(),
        value: m.value,
        tolerance: c.tolerance,
        bonus,
        pass,
        worst: m.worst,
        size: m.size,
        shift,
        unshifted_value: unshifted,
        note,
        status: m.status,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use localize::ConvergedBy;

    #[test]
    fn a_fit_that_did_not_converge_fails_its_control_closed() {
        for s in [Status::MaxIterations, Status::NoDescent, Status::Diverged] {
            let why = uncertified("minimum-zone fit", &s).unwrap();
            assert!(
                why.contains(s.reason()) && why.contains("fails closed"),
                "{why}"
            );
        }
        for by in [ConvergedBy::Stationary, ConvergedBy::StepSize] {
            assert_eq!(uncertified("fit", &Status::Converged { by }), None);
        }
    }
}
