//! The characteristics of a control, evaluated on the points in the model frame (the datum
//! reference frame applied).

use super::nominal::Nominal;
use super::spec::{Characteristic, ControlSpec, Modifier, Size};
use crate::elements::{fit, ElementKind, FitMethod};
use crate::error::{Error, Result};
use localize::{ConvergedBy, Status};
use nalgebra::Vector3;

/// The worst point of a control.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Worst {
    /// The index of the point in the measurement list.
    pub index: usize,
    /// Its deviation (signed where the characteristic has a sign: profile; otherwise the
    /// distance that sets the value).
    pub deviation: f64,
}

/// The measured value of one control, before the tolerance is applied.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Measured {
    pub value: f64,
    pub worst: Worst,
    /// The measured size (diameter) of a feature of size, when the control uses it.
    pub size: Option<f64>,
    /// For profile with an unequal zone: whether the points fit the disposed zone.
    pub within: Option<bool>,
    /// A reason the control fails whatever its value.
    pub note_failure: Option<String>,
    /// How the feature's fit ended (converged for the closed forms); a control whose fit did
    /// not converge fails closed.
    pub status: Status,
    /// Which fit, for the note when it did not converge.
    pub fit: &'static str,
}

impl Measured {
    /// A value and the point that sets it, nothing else to say.
    fn of(value: f64, worst: Worst) -> Self {
        Self {
            value,
            worst,
            size: None,
            within: None,
            note_failure: None,
            status: CLOSED_FORM,
            fit: "",
        }
    }
    /// The same, measured by a fit (named `fit`) that ended with `status`: the first
    /// non-converged status of its fits stays.
    fn by(mut self, fit: &'static str, status: Status) -> Self {
        if self.status.is_converged() {
            self.status = status;
            self.fit = fit;
        }
        self
    }
}

/// The status of a value that needs no iterative fit.
pub(super) const CLOSED_FORM: Status = Status::Converged {
    by: ConvergedBy::Stationary,
};

fn worst_of(indices: &[usize], d: &[f64]) -> Worst {
    let (k, v) = d
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map(|(k, v)| (k, *v))
        .unwrap_or((0, 0.0));
    Worst {
        index: indices.get(k).copied().unwrap_or(0),
        deviation: v,
    }
}

/// A control whose feature fit failed: the fit's error as the cause.
fn failed_fit(c: &ControlSpec, e: Error) -> Error {
    Error::gdt_because(
        format!("control {} ({})", c.id, c.characteristic.as_str()),
        e,
    )
}

fn fail(c: &ControlSpec, what: &str) -> Error {
    Error::gdt(
        format!("control {} ({})", c.id, c.characteristic.as_str()),
        what,
    )
}

/// The names of the fits a control's value may come from, for its note.
const ZONE: &str = "minimum-zone fit";
const MATING: &str = "mating-envelope fit";
const MINIMUM_MATERIAL: &str = "minimum-material-envelope fit";

/// The envelope a control's size and derived axis come from (ASME Y14.5-2018 §1.3): the
/// unrelated actual mating envelope (the largest cylinder inscribed in a hole, the smallest
/// circumscribed about a pin), or under LMC the unrelated actual minimum material envelope,
/// the counterpart from the material side (the smallest cylinder circumscribed about a hole's
/// surface, the largest inscribed in a pin's). The fit's name for notes.
fn envelope_of(c: &ControlSpec, internal: bool) -> (FitMethod, &'static str) {
    let lmc = c.modifier == Some(Modifier::Lmc);
    let method = if internal != lmc {
        FitMethod::Inscribed
    } else {
        FitMethod::Circumscribed
    };
    (method, if lmc { MINIMUM_MATERIAL } else { MATING })
}

fn zone_fit(
    kind: ElementKind,
    q: &[Vector3<f64>],
    c: &ControlSpec,
) -> Result<crate::elements::ElementFit> {
    fit(kind, q, FitMethod::Minimax).map_err(|e| failed_fit(c, e))
}

/// Groups the points into cross-sections along `axis` (through `point`): sorted by the axial
/// coordinate, a new section wherever consecutive points are more than `gap` apart.
fn sections(
    q: &[Vector3<f64>],
    point: &Vector3<f64>,
    axis: &Vector3<f64>,
    gap: f64,
) -> Vec<Vec<usize>> {
    let mut order: Vec<(f64, usize)> = q
        .iter()
        .enumerate()
        .map(|(i, p)| ((p - point).dot(axis), i))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut last = f64::NEG_INFINITY;
    for (t, i) in order {
        if t - last > gap || out.is_empty() {
            out.push(Vec::new());
        }
        out.last_mut().unwrap().push(i);
        last = t;
    }
    out
}

/// The derived axis of a hole or pin: the axis of the control's envelope ([`envelope_of`]:
/// the unrelated mating envelope, or the minimum material envelope under LMC) between the
/// extreme stations of the points, the envelope's diameter, and how its fit ended.
pub(super) fn mating_axis(
    q: &[Vector3<f64>],
    internal: bool,
    c: &ControlSpec,
) -> Result<(Vector3<f64>, Vector3<f64>, f64, Status)> {
    let (m, _) = envelope_of(c, internal);
    let f = fit(ElementKind::Cylinder, q, m).map_err(|e| failed_fit(c, e))?;
    let (point, direction, radius) = f.element.as_cylinder().ok_or_else(Error::wrong_element)?;
    let ts = q.iter().map(|p| (p - point).dot(&direction));
    let (lo, hi) = ts.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
        (a.min(t), b.max(t))
    });
    Ok((
        point + direction * lo,
        point + direction * hi,
        2.0 * radius,
        f.status,
    ))
}

/// The distance of x from the line through p along the unit a.
pub(super) fn to_line(x: &Vector3<f64>, p: &Vector3<f64>, a: &Vector3<f64>) -> f64 {
    let w = x - p;
    (w - a * w.dot(a)).norm()
}

/// The value of a position control for the derived axis (e₁, e₂) about the true position
/// (p, a): the diameter of the smallest cylinder about the true axis holding both ends.
pub(super) fn position_value(e: &[Vector3<f64>; 2], p: &Vector3<f64>, a: &Vector3<f64>) -> f64 {
    2.0 * to_line(&e[0], p, a).max(to_line(&e[1], p, a))
}

/// What a control's zone may turn about: the free rotation of an orientation zone (its
/// direction), or the free rotation of a position zone (its axis: point, direction).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Free {
    pub rotation: Option<Vector3<f64>>,
    pub axis: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The least of `value` over the true position turned by θ about `axis` (point, direction), a
/// rotation the datum reference frame leaves free (ASME Y14.5: the zone is not located in the
/// degrees of freedom the datums do not constrain); `value` itself without such an axis.
/// `value` is given the map of a model point under the rotation. A scan of 720 angles, then a
/// golden-section search about the best.
fn turned(
    axis: Option<(Vector3<f64>, Vector3<f64>)>,
    value: impl Fn(&dyn Fn(&Vector3<f64>) -> Vector3<f64>) -> f64,
) -> f64 {
    let Some((p0, w)) = axis else {
        return value(&|x: &Vector3<f64>| *x);
    };
    let at = |t: f64| {
        let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(w), t);
        value(&move |x: &Vector3<f64>| p0 + rot * (x - p0))
    };
    let n = 720;
    let h = std::f64::consts::TAU / n as f64;
    let (mut bt, mut bv) = (0.0, at(0.0));
    for k in 1..n {
        let t = -std::f64::consts::PI + k as f64 * h;
        let v = at(t);
        if v < bv {
            (bt, bv) = (t, v);
        }
    }
    let t = lie::scalar::golden_section(at, bt - h, bt + h, 1e-15);
    at(t).min(bv)
}

/// The bonus tolerance of a feature of size with measured size `size` (diameter): under MMC
/// the departure of the actual mating envelope from MMC, under LMC that of the actual minimum
/// material envelope from LMC (the size [`mating_axis`] gives for the control).
pub(super) fn bonus(c: &ControlSpec, size: f64, internal: bool) -> Result<f64> {
    let Some(m) = c.modifier.filter(|m| *m != Modifier::Rfs) else {
        return Ok(0.0);
    };
    let s: Size = c
        .size
        .ok_or_else(|| fail(c, "an MMC or LMC modifier needs the feature's size limits (\"size\": {\"nominal\": …, \"plus\": …, \"minus\": …})"))?;
    let (lo, hi) = (s.nominal - s.minus, s.nominal + s.plus);
    // MMC of a hole is its smallest size, of a pin its largest; LMC the other limit.
    let b = match (m, internal) {
        (Modifier::Mmc, true) => size - lo,
        (Modifier::Mmc, false) => hi - size,
        (Modifier::Lmc, true) => hi - size,
        (Modifier::Lmc, false) => size - lo,
        (Modifier::Rfs, _) => 0.0,
    };
    Ok(b.max(0.0))
}

/// Evaluates `c` on its points `q` (model frame) with indices `idx` into the measurement list.
/// `datum_axis`: the primary datum axis (point, direction) for runout; `deviations`: the signed
/// distances of the points from their nominal faces (profile); `free`: what the datums leave
/// free for the zone to turn about ([`Free`]).
pub(super) fn measure(
    c: &ControlSpec,
    nominal: &Nominal,
    q: &[Vector3<f64>],
    idx: &[usize],
    datum_axis: Option<(Vector3<f64>, Vector3<f64>)>,
    deviations: Option<&[f64]>,
    free: &Free,
) -> Result<Measured> {
    let (free_rotation, free_axis) = (free.rotation, free.axis);
    let plain = |value: f64, d: &[f64]| Measured::of(value, worst_of(idx, d));
    match c.characteristic {
        Characteristic::Flatness => {
            if !matches!(nominal, Nominal::Plane { .. }) {
                return Err(fail(
                    c,
                    &format!("flatness applies to a plane, not a {}", nominal.kind()),
                ));
            }
            let f = zone_fit(ElementKind::Plane, q, c)?;
            Ok(plain(f.form_error, &f.residuals).by(ZONE, f.status))
        }
        Characteristic::Straightness => {
            let f = zone_fit(ElementKind::Line3, q, c)?;
            Ok(plain(f.form_error, &f.residuals).by(ZONE, f.status))
        }
        Characteristic::Cylindricity => {
            if !matches!(nominal, Nominal::Axis { .. }) {
                return Err(fail(
                    c,
                    &format!(
                        "cylindricity applies to a cylinder, not a {}",
                        nominal.kind()
                    ),
                ));
            }
            let f = zone_fit(ElementKind::Cylinder, q, c)?;
            Ok(plain(f.form_error, &f.residuals).by(ZONE, f.status))
        }
        Characteristic::Circularity => {
            let Nominal::Axis {
                point,
                direction,
                radius,
                ..
            } = *nominal
            else {
                return Err(fail(
                    c,
                    &format!(
                        "circularity applies to a cylinder's cross-sections, not a {}",
                        nominal.kind()
                    ),
                ));
            };
            let mut best = (0.0f64, worst_of(idx, &[]));
            let mut status = CLOSED_FORM;
            let secs = sections(q, &point, &direction, 1e-3 * radius.max(1e-3));
            if secs.iter().all(|s| s.len() < 4) {
                return Err(fail(c, "no cross-section holds 4 points (points of one section share their axial position)"));
            }
            for s in secs.iter().filter(|s| s.len() >= 4) {
                let pts: Vec<Vector3<f64>> = s.iter().map(|&i| q[i]).collect();
                let f = zone_fit(ElementKind::Circle3, &pts, c)?;
                if status.is_converged() {
                    status = f.status;
                }
                if f.form_error > best.0 {
                    let sub: Vec<usize> = s.iter().map(|&i| idx[i]).collect();
                    best = (f.form_error, worst_of(&sub, &f.residuals));
                }
            }
            Ok(Measured::of(best.0, best.1).by(ZONE, status))
        }
        Characteristic::Parallelism
        | Characteristic::Perpendicularity
        | Characteristic::Angularity => match *nominal {
            Nominal::Plane { normal, .. } => {
                // Two planes of the nominal orientation; a rotation the datums leave free (about
                // the one datum plane's normal) turns them to their best.
                let width = |n: &Vector3<f64>| {
                    let h = q.iter().map(|p| n.dot(p));
                    let (lo, hi) = h.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                        (a.min(x), b.max(x))
                    });
                    hi - lo
                };
                let n = best_turn(&normal, free_rotation, width);
                let h: Vec<f64> = q.iter().map(|p| n.dot(p)).collect();
                let lo = h.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let mid = 0.5 * (lo + hi);
                let d: Vec<f64> = h.iter().map(|x| x - mid).collect();
                Ok(plain(hi - lo, &d))
            }
            Nominal::Axis {
                direction,
                internal,
                ..
            } => {
                let (e1, e2, size, status) = mating_axis(q, internal, c)?;
                let fit_name = envelope_of(c, internal).1;
                let w = e2 - e1;
                let across = |a: &Vector3<f64>| (w - a * w.dot(a)).norm();
                let a = best_turn(&direction, free_rotation, across);
                Ok(Measured {
                    size: Some(size),
                    ..Measured::of(across(&a), worst_of(idx, &[]))
                }
                .by(fit_name, status))
            }
            _ => Err(fail(
                c,
                &format!(
                    "orientation applies to planes and axes, not a {}",
                    nominal.kind()
                ),
            )),
        },
        Characteristic::Position | Characteristic::Coaxiality => {
            if let Nominal::Point {
                center, internal, ..
            } = *nominal
            {
                // A sphere: the centre of its envelope (the unrelated mating sphere, or the
                // minimum material one under LMC) in a spherical zone about the true centre,
                // value the zone's diameter 2·|c − c₀| (ASME Y14.5 S⌀).
                let (m, fit_name) = envelope_of(c, internal);
                let f = fit(ElementKind::Sphere, q, m).map_err(|e| failed_fit(c, e))?;
                let (cq, r) = f.element.as_sphere().ok_or_else(Error::wrong_element)?;
                let value = turned(free_axis, |r| 2.0 * (cq - r(&center)).norm());
                let worst = Worst {
                    index: idx.first().copied().unwrap_or(0),
                    deviation: 0.5 * value,
                };
                return Ok(Measured {
                    size: Some(2.0 * r),
                    ..Measured::of(value, worst)
                }
                .by(fit_name, f.status));
            }
            let Nominal::Axis {
                point,
                direction,
                internal,
                ..
            } = *nominal
            else {
                return Err(fail(
                    c,
                    &format!(
                        "position applies to a hole or pin (a cylinder) or a sphere, not a {}",
                        nominal.kind()
                    ),
                ));
            };
            let (e1, e2, size, status) = mating_axis(q, internal, c)?;
            let fit_name = envelope_of(c, internal).1;
            let value = turned(free_axis, |r| {
                let a = r(&(point + direction)) - r(&point);
                position_value(&[e1, e2], &r(&point), &a)
            });
            let worst = Worst {
                index: idx.first().copied().unwrap_or(0),
                deviation: 0.5 * value,
            };
            Ok(Measured {
                size: Some(size),
                ..Measured::of(value, worst)
            }
            .by(fit_name, status))
        }
        Characteristic::Profile => {
            let d = deviations.ok_or_else(|| fail(c, "no deviations"))?;
            let lo = d.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let t = c.tolerance;
            match c.zone {
                None => Ok(plain(2.0 * lo.abs().max(hi.abs()), d)),
                Some(z) => {
                    // The zone [−(t − u), u] scaled: the smallest tolerance of the same
                    // disposition that holds the points.
                    let u = z.outside;
                    let scale_out = if u > 0.0 {
                        hi.max(0.0) / (u / t)
                    } else if hi > 0.0 {
                        f64::INFINITY
                    } else {
                        0.0
                    };
                    let scale_in = if t - u > 0.0 {
                        (-lo).max(0.0) / ((t - u) / t)
                    } else if lo < 0.0 {
                        f64::INFINITY
                    } else {
                        0.0
                    };
                    Ok(Measured {
                        within: Some(hi <= u && lo >= -(t - u)),
                        ..Measured::of(scale_out.max(scale_in), worst_of(idx, d))
                    })
                }
            }
        }
        Characteristic::TotalRunout | Characteristic::CircularRunout => {
            let (p, a) = datum_axis.ok_or_else(|| {
                fail(
                    c,
                    "runout needs a datum axis (a cylinder datum) as its primary reference",
                )
            })?;
            let radial = matches!(nominal, Nominal::Axis { .. });
            // Radial runout of a surface about the axis; axial runout of a face across it.
            let r: Vec<f64> = q
                .iter()
                .map(|x| {
                    if radial {
                        to_line(x, &p, &a)
                    } else {
                        (x - p).dot(&a)
                    }
                })
                .collect();
            let groups: Vec<Vec<usize>> = if c.characteristic == Characteristic::TotalRunout {
                vec![(0..q.len()).collect()]
            } else if radial {
                let scale = r.iter().copied().fold(0.0, f64::max).max(1e-3);
                sections(q, &p, &a, 1e-3 * scale)
            } else {
                // Circles of one radius on a face across the axis.
                let rad: Vec<Vector3<f64>> = q
                    .iter()
                    .map(|x| Vector3::new(to_line(x, &p, &a), 0.0, 0.0))
                    .collect();
                let scale = rad.iter().map(|v| v.x).fold(0.0, f64::max).max(1e-3);
                sections(&rad, &Vector3::zeros(), &Vector3::x(), 1e-3 * scale)
            };
            let mut best = (0.0f64, worst_of(idx, &[]));
            for g in groups.iter().filter(|g| g.len() >= 2) {
                let lo = g.iter().map(|&i| r[i]).fold(f64::INFINITY, f64::min);
                let hi = g.iter().map(|&i| r[i]).fold(f64::NEG_INFINITY, f64::max);
                if hi - lo >= best.0 {
                    let mid = 0.5 * (lo + hi);
                    let sub: Vec<usize> = g.iter().map(|&i| idx[i]).collect();
                    let d: Vec<f64> = g.iter().map(|&i| r[i] - mid).collect();
                    best = (hi - lo, worst_of(&sub, &d));
                }
            }
            Ok(Measured::of(best.0, best.1))
        }
    }
}

/// The direction `d` turned about `axis` (when the datums leave that rotation free) to minimize
/// `f`: a scan of ±0.5 rad, then golden-section search about the best sample.
fn best_turn(
    d: &Vector3<f64>,
    axis: Option<Vector3<f64>>,
    f: impl Fn(&Vector3<f64>) -> f64,
) -> Vector3<f64> {
    let Some(axis) = axis else {
        return *d;
    };
    let unit = nalgebra::Unit::new_normalize(axis);
    let turn = |t: f64| nalgebra::Rotation3::from_axis_angle(&unit, t) * d;
    let g = |t: f64| f(&turn(t));
    let n = 200;
    let (mut best, mut fb) = (0.0, g(0.0));
    for k in 0..=n {
        let t = -0.5 + k as f64 / n as f64;
        let v = g(t);
        if v < fb {
            (best, fb) = (t, v);
        }
    }
    let t = lie::scalar::golden_section(g, best - 1.0 / n as f64, best + 1.0 / n as f64, 1e-15);
    if g(t) < fb {
        turn(t)
    } else {
        turn(best)
    }
}
