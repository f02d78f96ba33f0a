//! Probing plans (thesis §6.4.1): points on a face at a uniform (u, v) grid or a Hammersley
//! sequence, with their outward normals; approach from a clearance outside the material along
//! the normal. Plans are made in the model frame and moved to the machine frame by the current
//! pose estimate.

use crate::probe::ProbeRequest;
use homing::HomeSurface;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::{Interval, Model};

/// How the points of a face are spread over its parameter box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Sampling {
    /// A uniform nu × nv grid (cell centers).
    Grid(usize, usize),
    /// The first n points of the 2-D Hammersley sequence.
    Hammersley(usize),
}

/// One planned probe point (model frame).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlannedPoint {
    /// The face index in the model.
    pub face: usize,
    /// Its parameters.
    pub u: f64,
    /// Its parameters.
    pub v: f64,
    /// The nominal point.
    pub point: Vector3<f64>,
    /// The outward unit normal there.
    pub normal: Vector3<f64>,
    /// The clearance: the approach starts `clearance` outside the surface along the normal.
    pub clearance: f64,
}

impl PlannedPoint {
    /// The probe move for this point with the workpiece at `pose`: start at
    /// g·(x + d·n), travel along −R n for up to 2d + `overtravel`.
    pub fn request(&self, pose: &SE3<f64>, overtravel: f64, tag: usize) -> ProbeRequest {
        let start = pose.act_point(&(self.point + self.normal * self.clearance));
        ProbeRequest {
            start,
            direction: -(pose.rotation().act(&self.normal)),
            max_travel: 2.0 * self.clearance + overtravel,
            tag,
            face: Some(self.face),
        }
    }
}

/// The 2-D Hammersley point i of n in [0, 1)²: (i/n, radical inverse of i in base 2).
pub fn hammersley(i: usize, n: usize) -> (f64, f64) {
    let mut x = 0.0;
    let mut f = 0.5;
    let mut k = i;
    while k > 0 {
        if k & 1 == 1 {
            x += f;
        }
        f *= 0.5;
        k >>= 1;
    }
    ((i as f64 + 0.5) / n.max(1) as f64, x)
}

fn span(i: Interval, margin: f64) -> (f64, f64) {
    if i.is_bounded() {
        (
            i.min + margin * i.length(),
            (1.0 - 2.0 * margin) * i.length(),
        )
    } else {
        (-50.0, 100.0)
    }
}

/// What a plan keeps clear of.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlanLimits {
    /// A face without edge loops (a catalog face trimmed by its parameter box): the fraction of
    /// the box kept free along each side.
    pub margin: f64,
    /// A face bounded by edge loops (STEP): the least distance of a point from the face's edges,
    /// in model units (the stylus ball must touch the face, not an edge).
    pub edge_margin: f64,
    /// The approach starts this far outside the surface along the normal (halved, down to an
    /// eighth, until the path is clear).
    pub clearance: f64,
}

impl PlanLimits {
    /// The limits: `margin` of the parameter box, `edge_margin` from the edges, `clearance`.
    pub fn new(margin: f64, edge_margin: f64, clearance: f64) -> Self {
        Self {
            margin,
            edge_margin,
            clearance,
        }
    }
}

/// Why a face has no plan.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlanError {
    /// No face of that index.
    NoFace(usize),
    /// The face's parameter box is unbounded or has no extent.
    Unbounded(String),
    /// The face has room for fewer points than asked, at that margin from its edges with a
    /// clear approach.
    TooSmall {
        /// The face id.
        face: String,
        /// The points asked for.
        wanted: usize,
        /// The points that fit.
        fits: usize,
        /// The margin from the edges used.
        edge_margin: f64,
    },
}

impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanError::NoFace(i) => write!(f, "no face {i}"),
            PlanError::Unbounded(id) => write!(
                f,
                "no probe point can be planned on face '{id}' (its parameter box is unbounded or has no extent): plan the points by hand"
            ),
            PlanError::TooSmall {
                face,
                wanted,
                fits,
                edge_margin,
            } => write!(
                f,
                "face '{face}' has room for {fits} of the {wanted} points {edge_margin} or more from its edges with a clear approach: ask for fewer points or a smaller --edge-margin"
            ),
        }
    }
}

impl std::error::Error for PlanError {}

/// The points of face `face` of `model` by `sampling`, keeping the fraction `margin` of the
/// parameter box free along its edges, each with a clearance of at most `clearance`: the plan
/// of [`plan_face`] with an edge margin of 5 % of the face's size (at most `clearance`), as
/// many points as fit (none for a face without extent).
pub fn face_plan(
    model: &Model,
    solvers: &[HomeSurface],
    face: usize,
    sampling: Sampling,
    margin: f64,
    clearance: f64,
) -> Vec<PlannedPoint> {
    let edge = model
        .faces()
        .get(face)
        .map_or(0.0, |f| (0.05 * f.size()).min(clearance));
    let limits = PlanLimits::new(margin, edge, clearance);
    plan_points(model, solvers, face, sampling, &limits)
        .map(|(p, _)| p)
        .unwrap_or_default()
}

/// The points of face `face` by `sampling`, on the trimmed face:
///
/// - the samples are spread over the face's parameter box (less `margin` for a face without
///   edge loops; the loops' box for one with them);
/// - a sample outside the face's loops, or nearer than `edge_margin` to an edge (3-D distance
///   to the nearest point of the loops), is dropped;
/// - the approach from `start = x + c n` to the touch point x must be clear of the part: c is
///   halved (down to c/8) while a face is nearer to the start than 0.9 c, and the path is
///   sphere-traced from x to the start (each step as long as the distance to the nearest face,
///   so no surface crosses it: the start and every point of the approach are outside the
///   material); a path that meets the part is shortened below the meeting, and a sample with
///   no clear path is dropped;
/// - a face with loops whose samples were dropped gets others in their place: from 64 times
///   as many candidates (a Hammersley set over the box, inside the loops and the edge margin),
///   each the candidate farthest from the points already planned, until the count is met.
///
/// [`PlanError::TooSmall`] when fewer points than asked fit.
pub fn plan_face(
    model: &Model,
    solvers: &[HomeSurface],
    face: usize,
    sampling: Sampling,
    limits: &PlanLimits,
) -> Result<Vec<PlannedPoint>, PlanError> {
    let (plan, wanted) = plan_points(model, solvers, face, sampling, limits)?;
    if plan.len() < wanted {
        return Err(PlanError::TooSmall {
            face: model.faces()[face].id().to_string(),
            wanted,
            fits: plan.len(),
            edge_margin: limits.edge_margin,
        });
    }
    Ok(plan)
}

/// The plan and the number of points asked for.
fn plan_points(
    model: &Model,
    solvers: &[HomeSurface],
    face: usize,
    sampling: Sampling,
    limits: &PlanLimits,
) -> Result<(Vec<PlannedPoint>, usize), PlanError> {
    let Some(f) = model.faces().get(face) else {
        return Err(PlanError::NoFace(face));
    };
    let d = f.domain();
    let boundary = f.boundary();
    let ((u0, du), (v0, dv)) = match boundary {
        Some(b) => {
            let (bu, bv) = b.uv_box();
            let clip = |i: Interval, lo: f64, hi: f64| {
                let (a, b) = (lo.max(i.min), hi.min(i.max));
                (a, b - a)
            };
            (clip(d.u, bu[0], bu[1]), clip(d.v, bv[0], bv[1]))
        }
        None => (span(d.u, limits.margin), span(d.v, limits.margin)),
    };
    if !(du.is_finite() && dv.is_finite() && du > 0.0 && dv > 0.0) {
        return Err(PlanError::Unbounded(f.id().to_string()));
    }
    let params: Vec<(f64, f64)> = match sampling {
        Sampling::Grid(nu, nv) => (0..nu)
            .flat_map(|i| {
                (0..nv).map(move |j| ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64))
            })
            .collect(),
        Sampling::Hammersley(n) => (0..n).map(|i| hammersley(i, n)).collect(),
    };
    let wanted = params.len();
    let at = |(a, b): (f64, f64)| (u0 + a * du, v0 + b * dv);
    // On the face, away from its edges: the point and its outward normal.
    let on_face = |(u, v): (f64, f64)| -> Option<(Vector3<f64>, Vector3<f64>)> {
        if let Some(b) = boundary {
            if !b.contains(u, v) {
                return None;
            }
            let x = f.point(u, v);
            if let Some((p, _, _)) = b.nearest(&x) {
                if (p - x).norm() < limits.edge_margin {
                    return None;
                }
            }
            return Some((x, f.outward_normal(u, v)?));
        }
        Some((f.point(u, v), f.outward_normal(u, v)?))
    };
    let planned = |(u, v): (f64, f64), x: Vector3<f64>, n: Vector3<f64>| {
        clear_approach(solvers, &x, &n, limits.clearance).map(|c| PlannedPoint {
            face,
            u,
            v,
            point: x,
            normal: n,
            clearance: c,
        })
    };
    let mut plan: Vec<PlannedPoint> = params
        .into_iter()
        .filter_map(|ab| {
            let uv = at(ab);
            let (x, n) = on_face(uv)?;
            planned(uv, x, n)
        })
        .collect();
    if plan.len() < wanted && boundary.is_some() {
        // The candidates, then the farthest from the plan, one at a time.
        let m = (64 * wanted).clamp(4096, 200_000);
        // (parameters, point, normal, distance to the nearest planned point)
        type Candidate = ((f64, f64), Vector3<f64>, Vector3<f64>, f64);
        let mut candidates: Vec<Candidate> = (0..m)
            .filter_map(|i| {
                let uv = at(hammersley(i, m));
                let (x, n) = on_face(uv)?;
                let far = plan
                    .iter()
                    .map(|p| (p.point - x).norm())
                    .fold(f64::INFINITY, f64::min);
                Some((uv, x, n, far))
            })
            .collect();
        while plan.len() < wanted {
            let Some(k) = (0..candidates.len())
                .max_by(|&i, &j| candidates[i].3.total_cmp(&candidates[j].3).then(j.cmp(&i)))
            else {
                break;
            };
            let (uv, x, n, _) = candidates.swap_remove(k);
            if let Some(p) = planned(uv, x, n) {
                for c in &mut candidates {
                    c.3 = c.3.min((c.1 - p.point).norm());
                }
                plan.push(p);
            }
        }
    }
    Ok((plan, wanted))
}

/// The clearance of the approach to x along n: c ≤ `clearance`, halved (at most three times)
/// while another face, or the face itself (a bore), is nearer to the start x + c n than 0.9 c;
/// then the path from the start to x must not meet the part ([`path_is_clear`]), else c is
/// cut below where it met it (at most four times). None when no path is clear.
fn clear_approach(
    solvers: &[HomeSurface],
    x: &Vector3<f64>,
    n: &Vector3<f64>,
    clearance: f64,
) -> Option<f64> {
    let mut c = clearance;
    for _ in 0..3 {
        if nearest_distance(solvers, &(x + n * c)) >= 0.9 * c {
            break;
        }
        c *= 0.5;
    }
    for _ in 0..4 {
        match path_is_clear(solvers, x, n, c) {
            Ok(()) => return Some(c),
            Err(met) => c = (0.5 * met).min(0.5 * c),
        }
    }
    None
}

/// The distance from q to the nearest face of the model.
fn nearest_distance(solvers: &[HomeSurface], q: &Vector3<f64>) -> f64 {
    solvers
        .iter()
        .filter_map(|s| s.foot_point(q, None).ok())
        .map(|fp| (fp.point - q).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Sphere tracing from the start x + c n down to x: at height t the ball of radius d(t) (the
/// distance to the nearest face) holds no surface, so the path is free down to t − d(t) (on a
/// face in the open, the ball of the start reaches x at once: one step). Down to c/1000 (the
/// touch point's own neighbourhood, outside the material along the outward normal). Err(t)
/// where the path comes within c/10⁴ of a face (it meets the part) or the march needs more
/// than 4,000 steps (it grazes one).
fn path_is_clear(
    solvers: &[HomeSurface],
    x: &Vector3<f64>,
    n: &Vector3<f64>,
    c: f64,
) -> Result<(), f64> {
    let (hit, near) = (1e-4 * c, 1e-3 * c);
    let mut t = c;
    for _ in 0..4000 {
        let d = nearest_distance(solvers, &(x + n * t));
        if d < hit {
            return Err(t);
        }
        if t - d <= near {
            return Ok(());
        }
        t -= d;
    }
    Err(t)
}
