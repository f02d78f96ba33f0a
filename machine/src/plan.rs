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

/// The points of face `face` of `model` by `sampling`, keeping the fraction `margin` of the
/// parameter box free along its edges, each with a clearance of at most `clearance`: halved (down
/// to a quarter) while another face, or the face itself (a bore), is nearer to the approach start
/// than 0.9 of the clearance, so that the start stays outside the material.
pub fn face_plan(
    model: &Model,
    solvers: &[HomeSurface],
    face: usize,
    sampling: Sampling,
    margin: f64,
    clearance: f64,
) -> Vec<PlannedPoint> {
    let Some(f) = model.faces().get(face) else {
        return Vec::new();
    };
    let d = f.domain();
    let (u0, du) = span(d.u, margin);
    let (v0, dv) = span(d.v, margin);
    let params: Vec<(f64, f64)> = match sampling {
        Sampling::Grid(nu, nv) => (0..nu)
            .flat_map(|i| {
                (0..nv).map(move |j| ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64))
            })
            .collect(),
        Sampling::Hammersley(n) => (0..n).map(|i| hammersley(i, n)).collect(),
    };
    params
        .into_iter()
        .filter_map(|(a, b)| {
            let (u, v) = (u0 + a * du, v0 + b * dv);
            let normal = f.outward_normal(u, v)?;
            let point = f.point(u, v);
            let mut c = clearance;
            for _ in 0..3 {
                let start = point + normal * c;
                let nearest = solvers
                    .iter()
                    .filter_map(|s| s.foot_point(&start, None).ok())
                    .map(|fp| (fp.point - start).norm())
                    .fold(f64::INFINITY, f64::min);
                if nearest >= 0.9 * c {
                    break;
                }
                c *= 0.5;
            }
            Some(PlannedPoint {
                face,
                u,
                v,
                point,
                normal,
                clearance: c,
            })
        })
        .collect()
}
