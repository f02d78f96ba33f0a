//! The problems of the engine: minimum zone (SMZL), machinability, envelopment and the
//! satisfactory transformation. Each point's face decides its role: a face in a zone group
//! (finished), or a face with an allowance (unfinished).

use crate::engine::{Linearization, SlpProblem};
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
#[non_exhaustive]
pub struct MinimumZone {
    /// The zone group of each face index (`None`: the face's points take no part).
    pub group_of_face: Vec<Option<usize>>,
    /// w_j.
    pub weights: Vec<f64>,
}

impl MinimumZone {
    /// The minimum-zone problem of these zone groups and group weights.
    pub fn new(group_of_face: Vec<Option<usize>>, weights: Vec<f64>) -> Self {
        Self {
            group_of_face,
            weights,
        }
    }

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

impl SlpProblem for MinimumZone {
    fn name(&self) -> &'static str {
        "minimum zone"
    }
    fn extra(&self, _lin: &Linearization) -> usize {
        self.weights.len()
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let q = self.weights.len();
        let mut s = Subproblem::new(r + q);
        for (j, w) in self.weights.iter().enumerate() {
            s.set_cost(r + j, *w);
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

/// μ of the exact penalty of [`Envelopment`] (length units).
const PENALTY: f64 = 1e3;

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
#[non_exhaustive]
pub struct Machinability {
    /// δ_i per face (`None`: the face takes no part).
    pub allowance_of_face: Vec<Option<f64>>,
}

impl Machinability {
    /// The machinability of the faces with these allowances.
    pub fn new(allowance_of_face: Vec<Option<f64>>) -> Self {
        Self { allowance_of_face }
    }
}

impl SlpProblem for Machinability {
    fn name(&self) -> &'static str {
        "machinability"
    }
    fn extra(&self, _lin: &Linearization) -> usize {
        1
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let mut s = Subproblem::new(r + 1);
        s.set_cost(r, -1.0);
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

/// What the envelopment minimizes, subject to d_i ≥ δ_i on every point of a face with an
/// allowance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum EnvelopmentObjective {
    /// The balanced stock (the default): Σ_i w_i (d_i − δ_i − s̄)² with s̄ the weighted mean
    /// stock beyond the allowances and w_i = 1/n_j for a point of a face with n_j points — the
    /// least-squares spread of the stock about its common value, each face counting once. A
    /// part with the same stock everywhere has zero spread at its true pose whatever points
    /// were probed, so the result does not depend on the probe layout there.
    #[default]
    Balanced,
    /// The printed Σ d_i² (thesis eq. 4.12: distances from the CAD surfaces). It pulls the CAD
    /// surfaces toward points far from the faces' centers, so it depends on where the points
    /// were probed (on a block with uniform stock, 1.9° off the balanced pose for 15 random
    /// points per side).
    Surface,
    /// Σ (d_i − δ_i)²: the squared stock beyond the allowance (the least-squares fit of the
    /// allowance-offset surfaces; the minimax method's tie-break).
    Stock,
}

impl EnvelopmentObjective {
    /// The command-line names: balanced, surface, stock.
    pub const NAMES: [&'static str; 3] = ["balanced", "surface", "stock"];

    /// The command-line name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Balanced => "balanced",
            Self::Surface => "surface",
            Self::Stock => "stock",
        }
    }
}

impl core::str::FromStr for EnvelopmentObjective {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "balanced" => Ok(Self::Balanced),
            "surface" => Ok(Self::Surface),
            "stock" => Ok(Self::Stock),
            other => Err(crate::Error::UnknownName {
                what: "envelopment objective",
                name: other.to_string(),
                expected: Self::NAMES.join(", "),
            }),
        }
    }
}

/// Envelopment (thesis Algorithm 9, eq. 4.12-4.13): subject to d_i ≥ δ_i on every point of a
/// face with an allowance, minimize the [`EnvelopmentObjective`]: the balanced stock (default),
/// the printed Σ d_i², or Σ (d_i − δ_i)². On the thesis's Example 4.3.1 the printed objective
/// ends 0.044 mm / 0.029° from the exact pose (docs/envelope).
///
/// Each iteration solves the linearized least squares with the linearized constraints (a convex
/// QP, the Gauss-Newton form of eq. 4.21, which converges in a few iterations where the
/// gradient LP of eq. 4.21 creeps). Start it from a pose that keeps every allowance
/// ([`Machinability`] finds one).
#[non_exhaustive]
#[derive(Debug, Clone)]
pub struct Envelopment {
    /// δ_i per face (`None`: the face takes no part).
    pub allowance_of_face: Vec<Option<f64>>,
    /// What is minimized.
    pub objective: EnvelopmentObjective,
}

impl Envelopment {
    /// The envelopment of the faces with these allowances.
    pub fn new(allowance_of_face: Vec<Option<f64>>, objective: EnvelopmentObjective) -> Self {
        Self {
            allowance_of_face,
            objective,
        }
    }

    /// The constrained points: (index, residual e_i = d_i − target, weight w_i).
    fn residuals(&self, d: &[f64], faces: &[usize]) -> Vec<(usize, f64, f64)> {
        let mut count = vec![0usize; self.allowance_of_face.len()];
        for f in faces {
            if self.allowance_of_face[*f].is_some() {
                count[*f] += 1;
            }
        }
        d.iter()
            .zip(faces)
            .enumerate()
            .filter_map(|(i, (di, f))| {
                self.allowance_of_face[*f].map(|a| match self.objective {
                    EnvelopmentObjective::Surface => (i, *di, 1.0),
                    EnvelopmentObjective::Stock => (i, di - a, 1.0),
                    EnvelopmentObjective::Balanced => (i, di - a, 1.0 / count[*f] as f64),
                })
            })
            .collect()
    }

    /// The common stock s̄ of the balanced objective (0 for the others).
    fn common(&self, e: &[(usize, f64, f64)]) -> f64 {
        if self.objective != EnvelopmentObjective::Balanced {
            return 0.0;
        }
        let w: f64 = e.iter().map(|x| x.2).sum();
        if w > 0.0 {
            e.iter().map(|x| x.1 * x.2).sum::<f64>() / w
        } else {
            0.0
        }
    }

    fn constrained(&self, lin: &Linearization) -> usize {
        lin.faces
            .iter()
            .filter(|f| self.allowance_of_face[**f].is_some())
            .count()
    }
}

impl SlpProblem for Envelopment {
    fn name(&self) -> &'static str {
        "envelopment"
    }
    /// A slack per constrained point, and for the balanced objective the common stock s̄.
    fn extra(&self, lin: &Linearization) -> usize {
        self.constrained(lin) + usize::from(self.objective == EnvelopmentObjective::Balanced)
    }
    /// The Sℓ1QP subproblem: min Σ w_i (e_i + J_i m − s̄)² + μ Σ s_i with d_i + J_i m + s_i ≥
    /// δ_i, s_i ≥ 0 (μ as in the merit; s̄ = 0 unless balanced). Soft constraints let the step
    /// follow the curved feasible set (at the optimum every allowance may be active at once);
    /// the merit decides acceptance.
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let q = self.extra(lin);
        let k_all = self.constrained(lin);
        let balanced = self.objective == EnvelopmentObjective::Balanced;
        let mut s = Subproblem::new(r + q);
        let mut p = DMatrix::zeros(r + q, r + q);
        for (k, (i, e, w)) in self.residuals(&lin.d, &lin.faces).into_iter().enumerate() {
            let jr = &lin.j[i];
            // The residual's coefficients a (over m, and −1 on s̄ when balanced).
            let mut a = DVector::zeros(r + q);
            for c in 0..r {
                a[c] = jr[c];
            }
            if balanced {
                a[r + k_all] = -1.0;
            }
            p.ger(2.0 * w, &a, &a, 1.0);
            s.add_costs(2.0 * w * e, &a);
            s.add_constant(w * e * e);
            s.set_cost(r + k, PENALTY);
            let allowance = self.allowance_of_face[lin.faces[i]].unwrap_or(0.0);
            // a − d − J m − s ≤ 0 and −s ≤ 0.
            s.leq(
                row(r, q, Some(jr), -1.0, &[(k, -1.0)]),
                lin.d[i] - allowance,
            );
            s.leq(row(r, q, None, 0.0, &[(k, -1.0)]), 0.0);
        }
        s.set_quadratic(p);
        s
    }
    /// The least-norm step back onto the linearized allowances, min ½‖m‖² with
    /// d_i + J_i m ≥ δ_i (a second-order correction of a trial that broke some by the rotation's
    /// curvature).
    fn correction(&self, lin: &Linearization, r: usize) -> Option<Subproblem> {
        let mut s = Subproblem::new(r);
        s.set_quadratic(DMatrix::identity(r, r));
        for ((d, jr), f) in lin.d.iter().zip(&lin.j).zip(&lin.faces) {
            if let Some(a) = self.allowance_of_face[*f] {
                s.leq(-jr.clone(), d - a);
            }
        }
        Some(s)
    }
    /// The exact-penalty merit Σ w (e − s̄)² + μ Σ max(0, δ − d), μ = 10³ (length units): above
    /// the Lagrange multipliers, so the merit's minimizer is the constrained one; s̄ is the
    /// optimal common stock of the balanced objective (its weighted mean), 0 otherwise.
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64 {
        let e = self.residuals(d, faces);
        let s = self.common(&e);
        e.iter()
            .map(|(i, ei, w)| {
                let a = self.allowance_of_face[faces[*i]].unwrap_or(0.0);
                w * (ei - s).powi(2) + PENALTY * (a - d[*i]).max(0.0)
            })
            .sum()
    }
}

/// The satisfactory transformation (thesis Example 4.3.3, Problem 4.4.2): the largest slack s
/// with |d_i| ≤ t_j/2 − s on every finished face with a tolerance t_j and d_i − δ_i ≥ s on every
/// face with an allowance δ_i. s ≥ 0 at the optimum: a satisfactory pose exists (this one);
/// s < 0: none exists, and the constraints with the smallest slack are the violated ones.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Satisfactory {
    /// Half the tolerance t_j/2 per face (`None`: no tolerance constraint).
    pub half_tolerance_of_face: Vec<Option<f64>>,
    /// δ_i per face (`None`: no allowance constraint).
    pub allowance_of_face: Vec<Option<f64>>,
}

impl Satisfactory {
    /// The satisfactory transformation for these half tolerances and allowances.
    pub fn new(
        half_tolerance_of_face: Vec<Option<f64>>,
        allowance_of_face: Vec<Option<f64>>,
    ) -> Self {
        Self {
            half_tolerance_of_face,
            allowance_of_face,
        }
    }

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

impl SlpProblem for Satisfactory {
    fn name(&self) -> &'static str {
        "satisfactory transformation"
    }
    fn extra(&self, _lin: &Linearization) -> usize {
        1
    }
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem {
        let mut s = Subproblem::new(r + 1);
        s.set_cost(r, -1.0);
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
