//! What a problem of sequential convex programming gives the engine: its linearization at the
//! current pose, the basis of the step, and the convex subproblem of one step.

use crate::lp::Subproblem;
use lie::Twist;
use localize::linear::CenteredBasis;
use localize::Correspondences;
use nalgebra::{DVector, Vector3};

/// The signed distances and their derivatives at a pose.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Linearization {
    /// d_i = signed distance of g⁻¹y_i to its face (positive outside the material).
    pub d: Vec<f64>,
    /// ∂d_i/∂m for the step coordinates m (r entries): d_i(g·exp(m̂)) ≈ d_i + J_i·m.
    pub j: Vec<DVector<f64>>,
    /// The face index of each point.
    pub faces: Vec<usize>,
}

impl Linearization {
    /// The linearization of the correspondences `c` in the coordinates of `basis`.
    pub fn new(c: &Correspondences<'_>, basis: &StepBasis) -> Self {
        let r = basis.dim();
        let j = c
            .foot_points
            .iter()
            .zip(c.transformed)
            .map(|(f, qi)| {
                // d(g exp(m̂)) = ⟨exp(−m̂)g⁻¹y − x, n⟩ ≈ d − ⟨m̂ q, n⟩.
                DVector::from_fn(r, |k, _| -f.normal.dot(&basis.0.velocity(k, qi)))
            })
            .collect();
        Self {
            d: c.signed_distances().collect(),
            j,
            faces: c.faces.to_vec(),
        }
    }
}

/// The coordinates of steps: the [`CenteredBasis`] of the subspace about the centroid c of the
/// points with rotations scaled by their RMS radius ρ; a unit coordinate moves the points by
/// about one length unit.
#[derive(Debug, Clone)]
pub struct StepBasis(CenteredBasis);

impl StepBasis {
    /// The basis of `subspace` (twists about the model origin) at the points `q` (model frame).
    pub fn new(subspace: &[Twist<f64>], q: &[Vector3<f64>]) -> Self {
        let n = q.len().max(1) as f64;
        let center = q.iter().sum::<Vector3<f64>>() / n;
        let rho = (q.iter().map(|p| (p - center).norm_squared()).sum::<f64>() / n)
            .sqrt()
            .max(1e-9);
        Self(CenteredBasis::new(subspace, center, rho))
    }
    /// r.
    pub fn dim(&self) -> usize {
        self.0.dim()
    }
    /// The twist (about the model origin) of coordinates m.
    pub fn twist(&self, m: &[f64]) -> Twist<f64> {
        self.0.twist(m)
    }
}

/// One problem of the engine: its convex subproblem at a linearization, its true merit, and an
/// optional second-order correction. [`Slp`](super::Slp) runs it on the executor.
pub trait SlpProblem: Send + Sync + core::fmt::Debug {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The number of extra scalar variables after the r step coordinates (fixed for a problem:
    /// the points' faces do not change).
    fn extra(&self, lin: &Linearization) -> usize;
    /// The convex subproblem in x = (m, s) at the linearization (without the trust box).
    fn subproblem(&self, lin: &Linearization, r: usize) -> Subproblem;
    /// The true merit to minimize at signed distances d of points on the faces `faces`.
    fn merit(&self, d: &[f64], faces: &[usize]) -> f64;
    /// A second-order correction at a rejected trial (a subproblem in the r step coordinates
    /// that moves the trial back onto the constraints), for problems whose constraints curve
    /// away from their linearization (the Maratos effect). Default: none.
    fn correction(&self, _lin: &Linearization, _r: usize) -> Option<Subproblem> {
        None
    }
}
