//! The problems of the engine: minimum zone (SMZL), machinability, envelopment and the
//! satisfactory transformation. Each point's face decides its role: a face in a zone group
//! (finished), or a face with an allowance (unfinished).

use crate::engine::{Linearization, SlpStrategy};
use crate::lp::Subproblem;
use nalgebra::{DMatrix, DVector};

/// aᵀx with a = (scale·J, coefficients of the extra variables).
fn row(
    r: usize,
    extra: usize,
    j: Option<&DVector<f64>>,
    scale: f64,
    extras: &[(usize, f64)],
) -> DVector<f64> {
    let mut a = DVector::zeros(r + extra);
    if let Some(j) = j {
        for k in 0..r {
            a[k] = scale * j[k];
        }
    }
    for (e, c) in extras {
        a[r + e] = *c;
    }
    a
}

/// Minimum-zone localization, SMZL (thesis Algorithm 10, eq. 4.24-4.25, 4.33-4.34): minimize
/// Σ_j w_j t_j subject to −t_j ≤ d_ji ≤ t_j, t_j ≥ 0, over the zone groups j (one per face).
/// The Chebyshev fit that ISO 1101 profile tolerances are defined by; t_j is the half-width of
/// the band centered on the nominal (the profile zone is 2 t_j).
#[derive(Debug, Clone)]
pub struct MinimumZone {
    /// The zone group of each face index (`None`: the face's points take no part).
    pub group_of_face: Vec<Option<usize>>,
    /// w_j.
    pub weights: Vec<f64>,
}

impl MinimumZone {
    /// The largest |d| per group.
    pub fn zones(&self, d: &[f64], faces: &[usize]) -> Vec<f64> {
        let mut t = vec![0.0f64; self.weights.len()];
        for (di, f) in d.iter().zip(faces) {
            if let Some(g) = self.group_of_face[*f] {
                t[g] = t[g].max(di.abs());
            }
        }
        t
    }
}

impl SlpStrategy for MinimumZone {
    fn name(&self) -> &'static str {
        "minimum zone"
    }
    fn extra(&self) -> usize {
        self.weights.len()
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let q = self.extra();
        let mut s = Subproblem::new(r + q);
        for (j, w) in self.weights.iter().enumerate() {
            s.c[r + j] = *w;
            s.leq(row(r, q, None, 0.0, &[(j, -1.0)]), 0.0);
        }
        for ((d, jr), f) in lin.d.iter().zip(&lin.j).zip(&lin.faces) {
            if let Some(g) = self.group_of_face[*f] {
                s.leq(row(r, q, Some(jr), 1.0, &[(g, -1.0)]), -d);
                s.leq(row(r, q, Some(jr), -1.0, &[(g, -1.0)]), *d);
            }
        }
        s
    }
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64 {
        self.zones(d, faces)
            .iter()
            .zip(&self.weights)
            .map(|(t, w)| t * w)
            .sum()
    }
}

/// The smallest margin d_i − δ_i over the points of faces with an allowance δ.
pub fn min_margin(allowance_of_face: &[Option<f64>], d: &[f64], faces: &[usize]) -> f64 {
    d.iter()
        .zip(faces)
        .filter_map(|(di, f)| allowance_of_face[*f].map(|a| di - a))
        .fold(f64::INFINITY, f64::min)
}

/// Machinability (thesis Algorithm 11, eq. 4.27-4.28, 4.35-4.37): maximize the smallest
/// clearance above the allowance, δ ≤ d_i − δ_i for every point of a face with an allowance.
/// A result with δ < 0 means no pose (in the subspace) keeps every allowance.
#[derive(Debug, Clone)]
pub struct Machinability {
    /// δ_i per face (`None`: the face takes no part).
    pub allowance_of_face: Vec<Option<f64>>,
}

impl SlpStrategy for Machinability {
    fn name(&self) -> &'static str {
        "machinability"
    }
    fn extra(&self) -> usize {
        1
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let mut s = Subproblem::new(r + 1);
        s.c[r] = -1.0;
        for ((d, jr), f) in lin.d.iter().zip(&lin.j).zip(&lin.faces) {
            if let Some(a) = self.allowance_of_face[*f] {
                // δ ≤ d + J m − a.
                s.leq(row(r, 1, Some(jr), -1.0, &[(0, 1.0)]), d - a);
            }
        }
        s
    }
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64 {
        -min_margin(&self.allowance_of_face, d, faces)
    }
}

/// Envelopment (thesis Algorithm 9, eq. 4.12-4.13): minimize Σ d_i² over the points of faces
/// with an allowance, subject to d_i ≥ δ_i. Each iteration solves the linearized least squares
/// with the linearized constraints (a convex QP, the Gauss-Newton form of eq. 4.21, which
/// converges in a few iterations where the gradient LP of eq. 4.21 creeps). Start it from a
/// pose that keeps every allowance (see [`Machinability`]); infeasible trial poses are rejected.
#[derive(Debug, Clone)]
pub struct Envelopment {
    /// δ_i per face (`None`: the face takes no part).
    pub allowance_of_face: Vec<Option<f64>>,
}

impl SlpStrategy for Envelopment {
    fn name(&self) -> &'static str {
        "envelopment"
    }
    fn extra(&self) -> usize {
        0
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let mut s = Subproblem::new(r);
        let mut p = DMatrix::zeros(r, r);
        for ((d, jr), f) in lin.d.iter().zip(&lin.j).zip(&lin.faces) {
            if let Some(a) = self.allowance_of_face[*f] {
                // ½ mᵀ(2JᵀJ)m + (2dJ)ᵀm; a − d − J m ≤ 0.
                p += jr * jr.transpose() * 2.0;
                s.c += jr * (2.0 * d);
                s.leq(-jr.clone(), d - a);
            }
        }
        s.p = Some(p);
        s
    }
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64 {
        if min_margin(&self.allowance_of_face, d, faces) < -1e-9 {
            return f64::INFINITY;
        }
        d.iter()
            .zip(faces)
            .filter(|(_, f)| self.allowance_of_face[**f].is_some())
            .map(|(di, _)| di * di)
            .sum()
    }
}

/// The satisfactory transformation (thesis Example 4.3.3, Problem 4.4.2): the largest slack s
/// with |d_i| ≤ t_j/2 − s on every finished face with a tolerance t_j and d_i − δ_i ≥ s on every
/// face with an allowance δ_i. s ≥ 0 at the optimum: a satisfactory pose exists (this one);
/// s < 0: none exists, and the constraints with the smallest slack are the violated ones.
#[derive(Debug, Clone)]
pub struct Satisfactory {
    /// Half the tolerance t_j/2 per face (`None`: no tolerance constraint).
    pub half_tolerance_of_face: Vec<Option<f64>>,
    /// δ_i per face (`None`: no allowance constraint).
    pub allowance_of_face: Vec<Option<f64>>,
}

impl Satisfactory {
    /// The smallest slack at signed distances d.
    pub fn slack(&self, d: &[f64], faces: &[usize]) -> f64 {
        let mut s = f64::INFINITY;
        for (di, f) in d.iter().zip(faces) {
            if let Some(h) = self.half_tolerance_of_face[*f] {
                s = s.min(h - di.abs());
            }
            if let Some(a) = self.allowance_of_face[*f] {
                s = s.min(di - a);
            }
        }
        s
    }
}

impl SlpStrategy for Satisfactory {
    fn name(&self) -> &'static str {
        "satisfactory transformation"
    }
    fn extra(&self) -> usize {
        1
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let mut s = Subproblem::new(r + 1);
        s.c[r] = -1.0;
        for ((d, jr), f) in lin.d.iter().zip(&lin.j).zip(&lin.faces) {
            if let Some(h) = self.half_tolerance_of_face[*f] {
                // d + J m + s ≤ h and −d − J m + s ≤ h.
                s.leq(row(r, 1, Some(jr), 1.0, &[(0, 1.0)]), h - d);
                s.leq(row(r, 1, Some(jr), -1.0, &[(0, 1.0)]), h + d);
            }
            if let Some(a) = self.allowance_of_face[*f] {
                // s ≤ d + J m − a.
                s.leq(row(r, 1, Some(jr), -1.0, &[(0, 1.0)]), d - a);
            }
        }
        s
    }
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64 {
        -self.slack(d, faces)
    }
}
