//! Sequential convex programming as a strategy of the one executor of `localize`: linearize the
//! signed distances at g_k over a subspace of se(3), solve one LP (or QP) with a trust-region
//! box on the step, propose g_{k+1} = g_k·exp(ξ̂) (thesis Algorithms 9-11, eq. 4.21, 4.33-4.34,
//! 4.36-4.37). The "appropriately chosen limits" m⁺, λ⁺ of the thesis are a trust region, the
//! strategy's own state: halved when the executor rejects a step (it did not lower the true
//! merit), doubled when an accepted step reached the box. The executor
//! ([`localize::localize`] with [`Acceptance::TrustRegion`]) computes the foot points, decides
//! acceptance (with the problem's second-order correction of a rejected trial), stops and reports
//! the termination reason.

use crate::error::{Error, Result};
use crate::lp::{Solution, Subproblem};
use clarabel::solver::SolverStatus;
use lie::{Twist, SE3};
use localize::linear::CenteredBasis;
use localize::{
    Acceptance, ConvergedBy, Correspondences, Feedback, LocalizeOptions, LocalizeResult, MeritKind,
    Problem, Proposal, Status, UpdateStrategy,
};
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
/// optional second-order correction. [`Slp`] runs it on the executor.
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

/// Options of the engine.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
#[non_exhaustive]
pub struct SlpOptions {
    /// Maximum iterations, accepted or rejected (default 100).
    pub max_iterations: usize,
    /// Initial trust radius of the step coordinates, in length units (default 0.05·L).
    pub trust: Option<f64>,
    /// Stop when the trust radius falls below this, or an accepted step is no longer (default
    /// 1e-12·L).
    pub min_trust: Option<f64>,
    /// Stop when an accepted step lowers the merit by at most this times (1 + |merit|)
    /// (default 1e-14).
    pub relative_decrease: f64,
}

impl Default for SlpOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            trust: None,
            min_trust: None,
            relative_decrease: 1e-14,
        }
    }
}

impl SlpOptions {
    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }
    /// With this iteration limit.
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    /// With this initial trust radius.
    pub fn with_trust(mut self, radius: f64) -> Self {
        self.trust = Some(radius);
        self
    }
    /// With this smallest trust radius.
    pub fn with_min_trust(mut self, radius: f64) -> Self {
        self.min_trust = Some(radius);
        self
    }
    /// Rejects zero iterations and non-positive or non-finite radii.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, v: f64| {
            Err(Error::BadOption {
                name,
                value: surfaces::limits::short(v),
                reason: "must be a positive number",
            })
        };
        if self.max_iterations == 0 {
            return Err(Error::BadOption {
                name: "SlpOptions::max_iterations",
                value: "0".into(),
                reason: "at least one iteration is needed",
            });
        }
        for (what, v) in [
            ("SlpOptions::trust", self.trust),
            ("SlpOptions::min_trust", self.min_trust),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return bad(what, v);
                }
            }
        }
        if !(self.relative_decrease.is_finite() && self.relative_decrease >= 0.0) {
            return Err(Error::BadOption {
                name: "SlpOptions::relative_decrease",
                value: surfaces::limits::short(self.relative_decrease),
                reason: "must be zero or a positive number",
            });
        }
        Ok(())
    }
    /// The executor's options for an engine run.
    fn executor(&self) -> LocalizeOptions {
        LocalizeOptions::new()
            .with_max_iterations(self.max_iterations)
            .with_relative_decrease(self.relative_decrease)
            .with_step_tolerance(0.0)
            .with_acceptance(Acceptance::TrustRegion)
    }
}

/// The state of an engine run.
#[derive(Debug, Clone)]
struct State {
    basis: StepBasis,
    trust: f64,
    min_trust: f64,
    /// The subproblem's solution of the pending proposal: (x, ‖m‖, reached the box).
    pending: Option<(DVector<f64>, f64, bool)>,
    extra: Vec<f64>,
    last_step: Option<f64>,
}

/// A problem of the engine as a strategy of the executor, with the trust radius, the step basis
/// and the extra variables of the last accepted subproblem as its state.
#[derive(Debug, Clone)]
pub struct Slp<P> {
    problem: P,
    subspace: Vec<Twist<f64>>,
    options: SlpOptions,
    state: Option<State>,
    almost_solved: usize,
    failure: Option<Error>,
    iteration: usize,
}

impl<P: SlpProblem> Slp<P> {
    /// The engine on `problem` over the span of `subspace` (twists about the model origin).
    pub fn new(problem: P, subspace: &[Twist<f64>], options: SlpOptions) -> Self {
        Self {
            problem,
            subspace: subspace.to_vec(),
            options,
            state: None,
            almost_solved: 0,
            failure: None,
            iteration: 0,
        }
    }
    /// The problem.
    pub fn problem(&self) -> &P {
        &self.problem
    }
    /// The extra variables of the last accepted subproblem (zone widths, clearance, slack).
    pub fn extra(&self) -> &[f64] {
        self.state.as_ref().map_or(&[], |s| &s.extra)
    }
    /// Subproblems clarabel solved only at reduced accuracy ([`SolverStatus::AlmostSolved`])
    /// in the last run.
    pub fn almost_solved(&self) -> usize {
        self.almost_solved
    }
    /// The solver failure that stopped the last run, if any.
    pub fn failure(&self) -> Option<&Error> {
        self.failure.as_ref()
    }

    fn solve(&mut self, sub: &Subproblem) -> localize::Result<DVector<f64>> {
        match sub.solve() {
            Ok(Solution { x, status }) => {
                if status == SolverStatus::AlmostSolved {
                    self.almost_solved += 1;
                }
                Ok(x)
            }
            Err(status) => {
                let e = Error::Solver {
                    iteration: self.iteration,
                    status,
                };
                let message = e.to_string();
                self.failure = Some(e);
                Err(localize::Error::Strategy {
                    strategy: self.problem.name(),
                    message,
                })
            }
        }
    }
}

impl<P: SlpProblem> UpdateStrategy for Slp<P> {
    fn name(&self) -> &'static str {
        self.problem.name()
    }
    fn init(&mut self, c: &Correspondences<'_>) -> localize::Result<()> {
        let l = c.length_scale;
        self.state = Some(State {
            basis: StepBasis::new(&self.subspace, c.transformed),
            trust: self.options.trust.unwrap_or(0.05 * l),
            min_trust: self.options.min_trust.unwrap_or(1e-12 * l),
            pending: None,
            extra: Vec::new(),
            last_step: None,
        });
        self.almost_solved = 0;
        self.failure = None;
        self.iteration = 0;
        Ok(())
    }
    fn merit(&self, c: &Correspondences<'_>) -> f64 {
        let d: Vec<f64> = c.signed_distances().collect();
        self.problem.merit(&d, c.faces)
    }
    fn merit_kind(&self) -> MeritKind {
        MeritKind::General
    }
    fn propose(&mut self, c: &Correspondences<'_>) -> localize::Result<Proposal> {
        self.iteration += 1;
        let Some(state) = self.state.as_ref() else {
            return Err(localize::Error::Internal(
                "the engine was not initialized (run it through localize::localize)",
            ));
        };
        let (basis, trust) = (state.basis.clone(), state.trust);
        let r = basis.dim();
        let lin = Linearization::new(c, &basis);
        let q_extra = self.problem.extra(&lin);
        let mut sub = self.problem.subproblem(&lin, r);
        for k in 0..r {
            let mut e = DVector::zeros(r + q_extra);
            e[k] = 1.0;
            sub.leq(e.clone(), trust);
            sub.leq(-e, trust);
        }
        let x = self.solve(&sub)?;
        let m: Vec<f64> = x.iter().take(r).copied().collect();
        let step = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let on_box = m.iter().any(|v| v.abs() >= 0.99 * trust);
        let predicted = sub.objective(&DVector::zeros(r + q_extra)) - sub.objective(&x);
        let pose = *c.pose * SE3::exp(&basis.twist(&m));
        if let Some(s) = self.state.as_mut() {
            s.pending = Some((x, step, on_box));
        }
        Ok(Proposal::Step {
            pose,
            predicted_decrease: predicted,
        })
    }
    fn correct(&mut self, trial: &Correspondences<'_>) -> localize::Result<Option<SE3<f64>>> {
        let Some(basis) = self.state.as_ref().map(|s| s.basis.clone()) else {
            return Ok(None);
        };
        let lin = Linearization::new(trial, &basis);
        let Some(sub) = self.problem.correction(&lin, basis.dim()) else {
            return Ok(None);
        };
        // A correction that clarabel cannot solve is no correction (the trial stands as it is).
        let Ok(Solution { x, .. }) = sub.solve() else {
            return Ok(None);
        };
        let m: Vec<f64> = x.iter().take(basis.dim()).copied().collect();
        Ok(Some(*trial.pose * SE3::exp(&basis.twist(&m))))
    }
    fn feedback(&mut self, outcome: Feedback) {
        let Some(s) = self.state.as_mut() else {
            return;
        };
        let Some((x, step, on_box)) = s.pending.take() else {
            return;
        };
        match outcome {
            Feedback::Accepted { .. } => {
                let r = s.basis.dim();
                s.extra = x.iter().skip(r).copied().collect();
                if on_box {
                    s.trust *= 2.0;
                }
                s.last_step = Some(step);
            }
            _ => {
                s.trust = 0.5 * step.min(s.trust);
                s.last_step = None;
            }
        }
    }
    fn terminate(&self) -> Option<Status> {
        let s = self.state.as_ref()?;
        if s.last_step.is_some_and(|step| step <= s.min_trust) {
            Some(Status::Converged {
                by: ConvergedBy::StepSize,
            })
        } else if s.trust <= s.min_trust {
            Some(Status::NoDescent)
        } else {
            None
        }
    }
    fn subspace(&self) -> Option<&[Twist<f64>]> {
        Some(&self.subspace)
    }
    fn handles_degeneracy(&self) -> bool {
        true
    }
}

/// The engine's result.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct SlpResult {
    /// The final pose.
    pub pose: SE3<f64>,
    /// The extra variables of the last accepted subproblem (zone widths, clearance, slack).
    pub extra: Vec<f64>,
    /// The signed distances at the final pose.
    pub residuals: Vec<f64>,
    /// The true merit per accepted iterate.
    pub merit_history: Vec<f64>,
    /// Iterations run (accepted and rejected).
    pub iterations: usize,
    /// How the run ended and why (e.g. converged by a relative decrease, the trust region
    /// collapsed: [`Status::NoDescent`], the iteration limit).
    pub status: Status,
    /// Subproblems solved only at reduced accuracy by clarabel
    /// ([`SolverStatus::AlmostSolved`]); their steps were still checked against the true merit.
    pub almost_solved: usize,
    /// The executor's whole result (timings, rejected steps, free twists).
    pub run: LocalizeResult,
}

impl SlpResult {
    /// The final merit.
    pub fn merit(&self) -> f64 {
        self.run.objective()
    }
}

/// Runs the engine on `strategy` from `start` over the span of `subspace`, on the executor of
/// `localize` with trust-region acceptance.
pub fn slp<P: SlpProblem + Clone>(
    problem: &Problem,
    subspace: &[Twist<f64>],
    strategy: &P,
    start: &SE3<f64>,
    options: &SlpOptions,
) -> Result<SlpResult> {
    options.validate()?;
    let mut engine = Slp::new(strategy.clone(), subspace, *options);
    run(problem, &mut engine, start, &options.executor())
}

fn run<S: UpdateStrategy + Engine>(
    problem: &Problem,
    engine: &mut S,
    start: &SE3<f64>,
    options: &LocalizeOptions,
) -> Result<SlpResult> {
    let r = match localize::localize(problem, engine, start, options, None) {
        Ok(r) => r,
        Err(e) => return Err(engine.take_failure().unwrap_or(Error::Localize(e))),
    };
    Ok(SlpResult {
        pose: r.pose,
        extra: engine.extra_variables(),
        residuals: r.residuals.clone(),
        merit_history: r.objective_history.clone(),
        iterations: r.iterations,
        status: r.status,
        almost_solved: engine.almost_solved_count(),
        run: r,
    })
}

/// What [`run`] reads back from an engine strategy after the executor is done.
trait Engine {
    fn take_failure(&mut self) -> Option<Error>;
    fn extra_variables(&self) -> Vec<f64>;
    fn almost_solved_count(&self) -> usize;
}

impl<P: SlpProblem> Engine for Slp<P> {
    fn take_failure(&mut self) -> Option<Error> {
        self.failure.take()
    }
    fn extra_variables(&self) -> Vec<f64> {
        self.extra().to_vec()
    }
    fn almost_solved_count(&self) -> usize {
        self.almost_solved
    }
}

/// Moves a pose back onto a problem's constraints by its correction, repeated while that lowers
/// the merit (at most 5 times): a strategy of the executor whose every proposal is the
/// correction step at the current pose.
#[derive(Debug, Clone)]
pub struct Restoration<P> {
    inner: Slp<P>,
    done: bool,
}

impl<P: SlpProblem> Restoration<P> {
    /// The restoration of `problem` over the span of `subspace`.
    pub fn new(problem: P, subspace: &[Twist<f64>]) -> Self {
        Self {
            inner: Slp::new(problem, subspace, SlpOptions::default()),
            done: false,
        }
    }
}

impl<P: SlpProblem> UpdateStrategy for Restoration<P> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn init(&mut self, c: &Correspondences<'_>) -> localize::Result<()> {
        self.done = false;
        self.inner.init(c)
    }
    fn merit(&self, c: &Correspondences<'_>) -> f64 {
        self.inner.merit(c)
    }
    fn merit_kind(&self) -> MeritKind {
        MeritKind::General
    }
    fn propose(&mut self, c: &Correspondences<'_>) -> localize::Result<Proposal> {
        Ok(match self.inner.correct(c)? {
            Some(g) => Proposal::Pose(g),
            None => {
                self.done = true;
                Proposal::Pose(*c.pose)
            }
        })
    }
    fn feedback(&mut self, outcome: Feedback) {
        if !matches!(outcome, Feedback::Accepted { .. }) {
            self.done = true;
        }
    }
    fn terminate(&self) -> Option<Status> {
        self.done.then_some(Status::Converged {
            by: ConvergedBy::Stationary,
        })
    }
    fn subspace(&self) -> Option<&[Twist<f64>]> {
        self.inner.subspace()
    }
    fn handles_degeneracy(&self) -> bool {
        true
    }
}

impl<P: SlpProblem> Engine for Restoration<P> {
    fn take_failure(&mut self) -> Option<Error> {
        self.inner.take_failure()
    }
    fn extra_variables(&self) -> Vec<f64> {
        Vec::new()
    }
    fn almost_solved_count(&self) -> usize {
        self.inner.almost_solved
    }
}

/// Moves `pose` back onto the strategy's constraints by its correction, repeated while that
/// lowers the merit (at most 5 times): the last step of a run, so that the result keeps the
/// constraints to rounding rather than to the second-order error of the last step.
pub fn restore<P: SlpProblem + Clone>(
    problem: &Problem,
    subspace: &[Twist<f64>],
    strategy: &P,
    pose: &SE3<f64>,
) -> Result<SE3<f64>> {
    let mut r = Restoration::new(strategy.clone(), subspace);
    let options = SlpOptions::default().with_max_iterations(5).executor();
    Ok(run(problem, &mut r, pose, &options)?.pose)
}
