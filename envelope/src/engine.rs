//! The sequential convex-programming engine: linearize the signed distances at g_k over a
//! subspace of se(3), solve one LP (or QP) with a trust-region box on the step, update
//! g_{k+1} = g_k·exp(ξ̂), recompute the foot points, repeat (thesis Algorithms 9-11, eq. 4.21,
//! 4.33-4.34, 4.36-4.37; the "appropriately chosen limits" m⁺, λ⁺ of the thesis are a trust
//! region here: halved when a step does not improve the true merit, doubled when a step that
//! reached the box does).

use crate::error::{Error, Result};
use crate::lp::Subproblem;
use lie::{Twist, SE3};
use localize::linear::CenteredBasis;
use localize::Problem;
use nalgebra::{DVector, Vector3};

/// The signed distances and their derivatives at a pose.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// d_i = signed distance of g⁻¹y_i to its face (positive outside the material).
    pub d: Vec<f64>,
    /// ∂d_i/∂m for the step coordinates m (r entries): d_i(g·exp(m̂)) ≈ d_i + J_i·m.
    pub j: Vec<DVector<f64>>,
    /// The face index of each point.
    pub faces: Vec<usize>,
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

/// The signed distances at `pose` and their rows in `basis`.
pub fn linearize(problem: &Problem, pose: &SE3<f64>, basis: &StepBasis) -> Result<Linearization> {
    let (q, feet) = problem.feet_at(pose)?;
    let r = basis.dim();
    let j = feet
        .iter()
        .zip(&q)
        .map(|(f, qi)| {
            // d(g exp(m̂)) = ⟨exp(−m̂)g⁻¹y − x, n⟩ ≈ d − ⟨m̂ q, n⟩.
            DVector::from_fn(r, |k, _| -f.normal.dot(&basis.0.velocity(k, qi)))
        })
        .collect();
    Ok(Linearization {
        d: feet.iter().map(|f| f.signed_distance).collect(),
        j,
        faces: problem.faces().to_vec(),
    })
}

/// One problem of the engine.
pub trait SlpStrategy {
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

/// Options of the engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlpOptions {
    /// Maximum iterations (default 100).
    pub max_iterations: usize,
    /// Initial trust radius of the step coordinates, in length units (default 0.05·L).
    pub trust: Option<f64>,
    /// Stop when the trust radius falls below this (default 1e-12·L).
    pub min_trust: Option<f64>,
}

impl Default for SlpOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            trust: None,
            min_trust: None,
        }
    }
}

/// The engine's result.
#[derive(Debug, Clone)]
pub struct SlpResult {
    /// The final pose.
    pub pose: SE3<f64>,
    /// The extra variables of the last accepted subproblem (zone widths, clearance, slack).
    pub extra: Vec<f64>,
    /// The signed distances at the final pose.
    pub residuals: Vec<f64>,
    /// The true merit per accepted iterate.
    pub merit_history: Vec<f64>,
    /// Iterations run.
    pub iterations: usize,
}

/// Runs the engine from `start` over the span of `subspace`.
pub fn slp(
    problem: &Problem,
    subspace: &[Twist<f64>],
    strategy: &dyn SlpStrategy,
    start: &SE3<f64>,
    options: &SlpOptions,
) -> Result<SlpResult> {
    let l = problem.length_scale();
    let mut trust = options.trust.unwrap_or(0.05 * l);
    let min_trust = options.min_trust.unwrap_or(1e-12 * l);
    let mut pose = *start;
    let q: Vec<Vector3<f64>> = problem
        .points()
        .iter()
        .map(|y| pose.inverse_act_point(y))
        .collect();
    let basis = StepBasis::new(subspace, &q);
    let r = basis.dim();
    let mut lin = linearize(problem, &pose, &basis)?;
    let mut merit = strategy.merit(&lin.d, &lin.faces);
    let mut history = vec![merit];
    let q_extra = strategy.extra(&lin);
    let mut extra = vec![0.0; q_extra];
    let mut iterations = 0;
    while iterations < options.max_iterations && trust > min_trust {
        iterations += 1;
        let mut sub = strategy.subproblem(&lin, r);
        for k in 0..r {
            let mut e = DVector::zeros(r + q_extra);
            e[k] = 1.0;
            sub.leq(e.clone(), trust);
            sub.leq(-e, trust);
        }
        let x = sub.solve().map_err(|status| Error::Solver {
            iteration: iterations,
            status,
        })?;
        let m: Vec<f64> = x.iter().take(r).copied().collect();
        let step = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let trial = pose * SE3::exp(&basis.twist(&m));
        let trial_lin = linearize(problem, &trial, &basis)?;
        let trial_merit = strategy.merit(&trial_lin.d, &trial_lin.faces);
        let predicted = sub.objective(&DVector::zeros(r + q_extra)) - sub.objective(&x);
        // A rejected trial gets one second-order correction.
        let (trial, trial_lin, trial_merit) = if trial_merit > merit {
            match corrected(problem, strategy, &basis, &trial, &trial_lin, r)? {
                Some((g, l2, m2)) if m2 < trial_merit => (g, l2, m2),
                _ => (trial, trial_lin, trial_merit),
            }
        } else {
            (trial, trial_lin, trial_merit)
        };
        if trial_merit <= merit - 1e-15 * (1.0 + merit.abs())
            || (step == 0.0 && trial_merit <= merit)
        {
            let improvement = merit - trial_merit;
            pose = trial;
            lin = trial_lin;
            merit = trial_merit;
            history.push(merit);
            extra = x.iter().skip(r).copied().collect();
            let on_box = m.iter().any(|v| v.abs() >= 0.99 * trust);
            if on_box {
                trust *= 2.0;
            }
            if step <= min_trust || improvement <= 1e-14 * (1.0 + merit.abs()) {
                break;
            }
        } else {
            if predicted.abs() <= 1e-15 * (1.0 + merit.abs()) {
                break;
            }
            trust = 0.5 * step.min(trust);
        }
    }
    Ok(SlpResult {
        pose,
        extra,
        residuals: lin.d,
        merit_history: history,
        iterations,
    })
}

/// The trial moved by the strategy's correction, with its linearization and merit.
fn corrected(
    problem: &Problem,
    strategy: &dyn SlpStrategy,
    basis: &StepBasis,
    trial: &SE3<f64>,
    lin: &Linearization,
    r: usize,
) -> Result<Option<(SE3<f64>, Linearization, f64)>> {
    let Some(sub) = strategy.correction(lin, r) else {
        return Ok(None);
    };
    let Ok(x) = sub.solve() else {
        return Ok(None);
    };
    let m: Vec<f64> = x.iter().take(r).copied().collect();
    let g = *trial * SE3::exp(&basis.twist(&m));
    let l2 = linearize(problem, &g, basis)?;
    let merit = strategy.merit(&l2.d, &l2.faces);
    Ok(Some((g, l2, merit)))
}

/// Moves `pose` back onto the strategy's constraints by its correction, repeated while that
/// lowers the merit (at most 5 times): the last step of a run, so that the result keeps the
/// constraints to rounding rather than to the second-order error of the last step.
pub fn restore(
    problem: &Problem,
    subspace: &[Twist<f64>],
    strategy: &dyn SlpStrategy,
    pose: &SE3<f64>,
) -> Result<SE3<f64>> {
    let q: Vec<Vector3<f64>> = problem
        .points()
        .iter()
        .map(|y| pose.inverse_act_point(y))
        .collect();
    let basis = StepBasis::new(subspace, &q);
    let mut g = *pose;
    let mut lin = linearize(problem, &g, &basis)?;
    let mut merit = strategy.merit(&lin.d, &lin.faces);
    for _ in 0..5 {
        match corrected(problem, strategy, &basis, &g, &lin, basis.dim())? {
            Some((g2, l2, m2)) if m2 < merit => {
                g = g2;
                lin = l2;
                merit = m2;
            }
            _ => break,
        }
    }
    Ok(g)
}
