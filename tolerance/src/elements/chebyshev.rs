//! Chebyshev (minimum-zone), maximum-inscribed and minimum-circumscribed fits by sequential
//! linear programming: at the current element the residuals are linearized in the local
//! parameters, an LP (clarabel, through `envelope::lp`) with a trust-region box gives the step,
//! and the step is taken when it lowers the true merit (otherwise the box shrinks). The optimum
//! of these problems is a vertex of the linearization (k + 1 points at the zone's limits), where
//! the iteration converges quadratically to the exact optimum.
//!
//! - Chebyshev: min t with −t ≤ d_i + J_i δ ≤ t (for the unsigned distances of a 3-D line,
//!   d_i + J_i δ ≤ t): the minimum zone, merit max |d_i|.
//! - Maximum inscribed (circle, sphere, cylinder): max δ_r with d_i + J_i δ ≥ 0 (every point on
//!   or outside the element), merit −min_i (d_i + r), the largest empty radius about the center.
//! - Minimum circumscribed: min δ_r with d_i + J_i δ ≤ 0, merit max_i (d_i + r).

use super::element::Element;
use crate::error::ElementError;
use crate::error::{Error, Result};
use envelope::lp::Subproblem;
use envelope::trust::{minimize, Step, TrustModel, TrustOptions};
use localize::Status;
use nalgebra::{DMatrix, DVector, Vector3};

/// Which of the three problems.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Zone {
    Chebyshev,
    Inscribed,
    Circumscribed,
}

/// The index of the size (radius) among the local parameters of a circle, sphere or cylinder.
fn radius_index(e: &Element) -> Option<usize> {
    match e {
        Element::Circle { .. } => Some(2),
        Element::Sphere { .. } => Some(3),
        Element::Cylinder { .. } => Some(4),
        _ => None,
    }
}

/// The element with its radius set so that the extreme point lies on it (inscribed: the
/// nearest point; circumscribed: the farthest).
fn tight(e: &Element, pts: &[Vector3<f64>], zone: Zone) -> Element {
    let d: Vec<f64> = pts.iter().map(|x| e.residual(x)).collect();
    let shift = match zone {
        Zone::Inscribed => d.iter().copied().fold(f64::INFINITY, f64::min),
        Zone::Circumscribed => d.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Zone::Chebyshev => return *e,
    };
    let Some(ri) = radius_index(e) else {
        return *e;
    };
    let mut delta = vec![0.0; e.local_dof()];
    delta[ri] = shift;
    e.updated(&delta)
}

fn merit(e: &Element, pts: &[Vector3<f64>], zone: Zone, unsigned: bool) -> f64 {
    let d = pts.iter().map(|x| e.residual(x));
    match zone {
        Zone::Chebyshev if unsigned => d.fold(f64::NEG_INFINITY, f64::max),
        Zone::Chebyshev => d.map(f64::abs).fold(0.0, f64::max),
        // With the radius tight, the merit is the radius itself (maximized or minimized).
        Zone::Inscribed => -size(&tight(e, pts, zone)),
        Zone::Circumscribed => size(&tight(e, pts, zone)),
    }
}

fn size(e: &Element) -> f64 {
    match e {
        Element::Circle { radius, .. }
        | Element::Sphere { radius, .. }
        | Element::Cylinder { radius, .. } => *radius,
        _ => 0.0,
    }
}

/// The result of a sequential LP run.
pub(crate) struct Slp {
    pub(crate) element: Element,
    pub(crate) iterations: usize,
    /// How the run that gave the element ended (of the best start, for inscribed fits).
    pub(crate) status: Status,
}

/// The zone fit from the Gaussian element `ls`: [`sequential_lp`] from it, and for the
/// maximum inscribed element (not a convex problem: every empty circle touching three points of
/// a ring is a local maximum) also from 8 (a sphere: 14) starts with the center or axis moved by
/// the Gaussian fit's form error, the largest result kept. Measured against brute force on
/// random rings of 24 points and shells of 30 (`tests/one_sided_brute_force.rs`): the single
/// start missed the global maximum in 1 of 100 rings and 1 of 30 shells.
pub(crate) fn zone_fit(
    ls: Element,
    pts: &[Vector3<f64>],
    zone: Zone,
    max_iterations: usize,
) -> Result<Slp> {
    let first = sequential_lp(ls, pts, zone, max_iterations);
    if zone != Zone::Inscribed {
        return first;
    }
    let d: Vec<f64> = pts.iter().map(|x| ls.residual(x)).collect();
    let w = d.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - d.iter().copied().fold(f64::INFINITY, f64::min);
    // The inscribed element must stay inside the data: an empty circle, sphere or cylinder can
    // grow without bound away from the points (its axis far off, every point outside it), which
    // is a maximum of the formulation but not of the hole. Kept: no larger than the Gaussian
    // element by more than its form error, its center (axis) within the Gaussian radius of the
    // Gaussian center (axis), a cylinder's axis within 30° of the Gaussian axis.
    let inside = |e: &Element| match (e, &ls) {
        (
            Element::Cylinder {
                point,
                direction,
                radius,
            },
            Element::Cylinder {
                point: p0,
                direction: a0,
                radius: r0,
            },
        ) => {
            let w_ = point - p0;
            *radius <= r0 + w
                && (w_ - a0 * w_.dot(a0)).norm() <= *r0
                && direction.dot(a0).abs() >= 30f64.to_radians().cos()
        }
        (
            Element::Circle { center, radius, .. },
            Element::Circle {
                center: c0,
                radius: r0,
                ..
            },
        )
        | (
            Element::Sphere { center, radius },
            Element::Sphere {
                center: c0,
                radius: r0,
            },
        ) => *radius <= r0 + w && (center - c0).norm() <= *r0,
        _ => true,
    };
    let first = first.and_then(|r| {
        if inside(&r.element) {
            Ok(r)
        } else {
            Err(ElementError::Degenerate(
                "the maximum inscribed fit left the data (the points do not surround it)".into(),
            )
            .into())
        }
    });
    let shifts: Vec<Vector3<f64>> = match ls {
        Element::Circle { .. } => (0..8)
            .map(|i| {
                let a = i as f64 * core::f64::consts::FRAC_PI_4;
                Vector3::new(a.cos(), a.sin(), 0.0)
            })
            .collect(),
        Element::Sphere { .. } => {
            let mut v = Vec::new();
            for i in 0..3 {
                for s in [-1.0, 1.0] {
                    let mut u = Vector3::zeros();
                    u[i] = s;
                    v.push(u);
                }
            }
            for x in [-1.0, 1.0] {
                for y in [-1.0, 1.0] {
                    for z in [-1.0, 1.0] {
                        v.push(Vector3::new(x, y, z).normalize());
                    }
                }
            }
            v
        }
        Element::Cylinder { direction, .. } => {
            let (t1, t2) = super::element::tangents(&direction);
            (0..8)
                .map(|i| {
                    let a = i as f64 * core::f64::consts::FRAC_PI_4;
                    t1 * a.cos() + t2 * a.sin()
                })
                .collect()
        }
        _ => Vec::new(),
    };
    let mut best = first;
    let mut total = best.as_ref().map(|r| r.iterations).unwrap_or(0);
    for u in shifts {
        let start = match ls {
            Element::Circle { .. } | Element::Sphere { .. } | Element::Cylinder { .. } => {
                ls.mapped(|c| c + u * w, |l| l)
            }
            other => other,
        };
        let Ok(run) = sequential_lp(start, pts, zone, max_iterations) else {
            continue;
        };
        total += run.iterations;
        if !inside(&run.element) {
            continue;
        }
        let better = match &best {
            Ok(b) => size(&run.element) > size(&b.element),
            Err(_) => true,
        };
        if better {
            best = Ok(run);
        }
    }
    best.map(|b| Slp {
        element: b.element,
        iterations: total,
        status: b.status,
    })
}

/// One zone problem as a model of the trust-region core: the element's local parameters, the
/// LP of [`lp_step`] within the box, the merit of the zone.
struct ZoneModel<'a> {
    pts: &'a [Vector3<f64>],
    zone: Zone,
    unsigned: bool,
    ri: Option<usize>,
    working: Vec<usize>,
}

impl TrustModel for ZoneModel<'_> {
    type Point = Element;
    type Error = Error;
    fn merit(&self, e: &Element) -> f64 {
        merit(e, self.pts, self.zone, self.unsigned)
    }
    fn step(&mut self, e: &Element, f: f64, radius: f64) -> Result<Step> {
        let (d, j) = e.linearize(self.pts);
        let (x, resolution) = lp_step(
            &d,
            &j,
            self.zone,
            self.unsigned,
            self.ri,
            radius,
            &mut self.working,
        )?;
        let k = e.local_dof();
        // The model's merit at δ: the zone half-width t (Chebyshev), or the radius moved by
        // δ_r (inscribed: −(r + δ_r); circumscribed: r + δ_r), the element being tight.
        let model = match self.zone {
            Zone::Chebyshev => x[k],
            Zone::Inscribed => f - self.ri.map_or(0.0, |i| x[i]),
            Zone::Circumscribed => f + self.ri.map_or(0.0, |i| x[i]),
        };
        Ok(Step::new(
            x.iter().take(k).copied().collect(),
            f - model,
            resolution,
        ))
    }
    fn retract(&self, e: &Element, delta: &[f64]) -> Element {
        tight(&e.updated(delta), self.pts, self.zone)
    }
    fn admissible(&self, e: &Element) -> bool {
        e.is_finite()
    }
    fn accepted(&mut self, e: &Element) -> Result<()> {
        if self.zone == Zone::Inscribed && size(e) > 1e3 {
            return Err(ElementError::Degenerate(
                "the maximum inscribed element is unbounded: the points do not surround a hole (they lie on a partial feature or on one side)".into(),
            )
            .into());
        }
        Ok(())
    }
}

/// Runs the sequential LP from `start` (normalized coordinates, data scale 1) on the
/// trust-region core ([`envelope::trust::minimize`]: first radius 0.1, floor 1e-13), then
/// polishes the vertex it ends at.
pub(crate) fn sequential_lp(
    start: Element,
    pts: &[Vector3<f64>],
    zone: Zone,
    max_iterations: usize,
) -> Result<Slp> {
    let unsigned = matches!(start, Element::Line3 { .. });
    let ri = radius_index(&start);
    if zone != Zone::Chebyshev && ri.is_none() {
        return Err(ElementError::Degenerate(
            "inscribed and circumscribed fits exist for circles, spheres and cylinders only".into(),
        )
        .into());
    }
    let mut model = ZoneModel {
        pts,
        zone,
        unsigned,
        ri,
        working: Vec::new(),
    };
    let run = minimize(
        &mut model,
        tight(&start, pts, zone),
        &TrustOptions::new(0.1, 1e-13, max_iterations),
    )?;
    let (e, extra) = polish_vertex(run.point, pts, zone, unsigned);
    Ok(Slp {
        element: e,
        iterations: run.iterations + extra,
        status: run.status,
    })
}

/// The LP step at a linearization (d, J) within the trust box, by constraint generation: the
/// LP over a working set of points (the 8k most critical by d, with those of earlier steps),
/// then every point checked at the solution and the violators added, until none is left (at
/// most 30 rounds, then all points). The result is the LP over all points (to the solver's
/// tolerance), from LPs of a few dozen rows instead of 10³–10⁶: a point far inside the zone
/// cannot bind a step of the trust region's size.
fn lp_step(
    d: &DVector<f64>,
    j: &nalgebra::DMatrix<f64>,
    zone: Zone,
    unsigned: bool,
    ri: Option<usize>,
    trust: f64,
    working: &mut Vec<usize>,
) -> Result<(DVector<f64>, f64)> {
    let (m, k) = j.shape();
    // Variables (δ, t) for Chebyshev, δ alone otherwise.
    let n = if zone == Zone::Chebyshev { k + 1 } else { k };
    // How critical a point is: larger first.
    let key = |i: usize| match zone {
        Zone::Chebyshev if unsigned => d[i],
        Zone::Chebyshev => d[i].abs(),
        Zone::Inscribed => -d[i],
        Zone::Circumscribed => d[i],
    };
    let mut order: Vec<usize> = (0..m).collect();
    let first = (8 * n).max(48).min(m);
    if first < m {
        order.select_nth_unstable_by(first - 1, |a, b| key(*b).total_cmp(&key(*a)));
    }
    let mut member = vec![false; m];
    let mut set: Vec<usize> = Vec::new();
    for &i in order[..first].iter().chain(working.iter()) {
        if i < m && !member[i] {
            member[i] = true;
            set.push(i);
        }
    }
    let scale = d.amax().max(1e-300);
    for round in 0..=30 {
        if round == 30 {
            set = (0..m).collect();
        }
        let mut sub = Subproblem::new(n);
        let row = |i: usize, sign: f64, with_t: bool| {
            let mut a = DVector::zeros(n);
            for c in 0..k {
                a[c] = sign * j[(i, c)];
            }
            if with_t {
                a[k] = -1.0;
            }
            a
        };
        match zone {
            Zone::Chebyshev => {
                sub.set_cost(k, 1.0);
                for &i in &set {
                    sub.leq(row(i, 1.0, true), -d[i]);
                    if !unsigned {
                        sub.leq(row(i, -1.0, true), d[i]);
                    }
                }
            }
            Zone::Inscribed => {
                sub.set_cost(ri.unwrap_or(0), -1.0);
                for &i in &set {
                    sub.leq(row(i, -1.0, false), d[i]);
                }
            }
            Zone::Circumscribed => {
                sub.set_cost(ri.unwrap_or(0), 1.0);
                for &i in &set {
                    sub.leq(row(i, 1.0, false), -d[i]);
                }
            }
        }
        for c in 0..k {
            let mut a = DVector::zeros(n);
            a[c] = 1.0;
            sub.leq(a.clone(), trust);
            sub.leq(-a, trust);
        }
        let solution = sub
            .solve()
            .map_err(|s| Error::Element(ElementError::Solver(s)))?;
        let x = solution.x.clone();
        // The violators at x (beyond the LP solver's own tolerance).
        let tol = 1e-8 * (scale + x.get(k).map_or(0.0, |t| t.abs()));
        let lin = j * x.rows(0, k) + d;
        let t = if zone == Zone::Chebyshev { x[k] } else { 0.0 };
        let mut violators: Vec<(f64, usize)> = (0..m)
            .filter(|i| !member[*i])
            .filter_map(|i| {
                let excess = match zone {
                    Zone::Chebyshev if unsigned => lin[i] - t,
                    Zone::Chebyshev => lin[i].abs() - t,
                    Zone::Inscribed => -lin[i],
                    Zone::Circumscribed => lin[i],
                };
                (excess > tol).then_some((excess, i))
            })
            .collect();
        if violators.is_empty() || round == 30 {
            // Keep the binding rows for the next step.
            working.clear();
            working.extend(set.iter().copied().filter(|&i| {
                let slack = match zone {
                    Zone::Chebyshev if unsigned => t - lin[i],
                    Zone::Chebyshev => t - lin[i].abs(),
                    Zone::Inscribed => lin[i],
                    Zone::Circumscribed => -lin[i],
                };
                slack <= 1e-3 * scale
            }));
            // The model's optimum is known to the LP's resolution and, for the points
            // outside the working set, to the violation tolerance.
            let resolution = solution.resolution(sub.objective(&x)).max(tol);
            return Ok((x, resolution));
        }
        violators.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, i) in violators.into_iter().take(4 * n) {
            member[i] = true;
            set.push(i);
        }
    }
    unreachable!("round 30 uses every point")
}

/// Newton's method on the vertex the sequential LP ended at: the LP solver's tolerance
/// (interior point, ~1e-8) and the trust region limit the LP steps, but at a vertex the optimum
/// is the root of a square system — Chebyshev: d_i(p) = s_i·h on the k + 1 points of largest
/// |d_i| (signs s_i, h free); one-sided: d_i(p) = 0 on the k contacts. The root replaces the
/// LP's element when its merit is no worse (to rounding), so a wrong guess of the active set
/// (a degenerate vertex) costs nothing.
fn polish_vertex(e: Element, pts: &[Vector3<f64>], zone: Zone, unsigned: bool) -> (Element, usize) {
    let k = e.local_dof();
    let with_h = zone == Zone::Chebyshev;
    let n = if with_h { k + 1 } else { k };
    if pts.len() < n {
        return (e, 0);
    }
    let d: Vec<f64> = pts.iter().map(|x| e.residual(x)).collect();
    let mut order: Vec<usize> = (0..pts.len()).collect();
    let key = |i: usize| match zone {
        Zone::Chebyshev if unsigned => -d[i],
        Zone::Chebyshev => -d[i].abs(),
        Zone::Inscribed => d[i],
        Zone::Circumscribed => -d[i],
    };
    order.sort_by(|a, b| key(*a).total_cmp(&key(*b)));
    let active: Vec<usize> = order[..n].to_vec();
    let signs: Vec<f64> = active
        .iter()
        .map(|&i| if unsigned { 1.0 } else { d[i].signum() })
        .collect();
    let chosen: Vec<Vector3<f64>> = active.iter().map(|&i| pts[i]).collect();
    let mut x = e;
    let mut h = if with_h {
        active.iter().map(|&i| d[i].abs()).fold(0.0, f64::max)
    } else {
        0.0
    };
    let mut last = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..30 {
        let (da, ja) = x.linearize(&chosen);
        let a = DMatrix::from_fn(n, n, |r, c| if c < k { ja[(r, c)] } else { -signs[r] });
        let rhs = DVector::from_fn(n, |r, _| -(da[r] - if with_h { signs[r] * h } else { 0.0 }));
        let Some(step) = a.lu().solve(&rhs) else {
            break;
        };
        let size = step.amax();
        if !size.is_finite() || !(size < 0.9 * last) {
            break;
        }
        let trial = x.updated(&step.as_slice()[..k]);
        if !trial.is_finite() {
            break;
        }
        x = trial;
        if with_h {
            h += step[k];
        }
        steps += 1;
        last = size;
        if size <= 1e-16 {
            break;
        }
    }
    if steps == 0 {
        return (e, 0);
    }
    let x = tight(&x, pts, zone);
    let (old, new) = (
        merit(&e, pts, zone, unsigned),
        merit(&x, pts, zone, unsigned),
    );
    if x.is_finite() && new <= old + 8.0 * f64::EPSILON * (1.0 + old.abs()) {
        (x, steps)
    } else {
        (e, steps)
    }
}
