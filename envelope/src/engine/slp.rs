//! The engine: a strategy whose state is the trust radius, run by the executor of `localize`
//! with trust-region acceptance; the result of a run.

use super::options::SlpOptions;
use super::problem::{Linearization, SlpProblem, StepBasis};
use crate::error::{Error, Result};
use crate::lp::{Solution, Subproblem};
use crate::trust::{stationarity_tolerance, TrustRadius};
use clarabel::solver::SolverStatus;
use lie::{Twist, SE3};
use localize::{
    Acceptance, ConvergedBy, Correspondences, Feedback, IterState, LocalizeOptions, LocalizeResult,
    MeritKind, Problem, Proposal, Status, UpdateStrategy,
};
use nalgebra::DVector;

/// The state of an engine run.
#[derive(Debug, Clone)]
struct State {
    basis: StepBasis,
    trust: TrustRadius,
    /// The subproblem's solution of the pending proposal: (x, ‖m‖, reached the box, its
    /// rejection would certify stationarity).
    pending: Option<(DVector<f64>, f64, bool, bool)>,
    extra: Vec<f64>,
    /// A rejected step certified stationarity.
    stationary: bool,
}

/// A problem of the engine as a strategy of the executor, with the trust radius, the step basis
/// and the extra variables of the last accepted subproblem as its state.
#[derive(Debug, Clone)]
pub struct Slp<P> {
    problem: P,
    subspace: Vec<Twist<f64>>,
    options: SlpOptions,
    state: Option<State>,
    pub(crate) almost_solved: usize,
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

    fn solve(&mut self, sub: &Subproblem) -> localize::Result<Solution> {
        match sub.solve() {
            Ok(solution) => {
                if solution.status == SolverStatus::AlmostSolved {
                    self.almost_solved += 1;
                }
                Ok(solution)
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
            trust: TrustRadius::new(
                self.options.trust.unwrap_or(0.05 * l),
                self.options.min_trust.unwrap_or(1e-12 * l),
            ),
            pending: None,
            extra: Vec::new(),
            stationary: false,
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
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        iter: &IterState<'_>,
    ) -> localize::Result<Proposal> {
        self.iteration += 1;
        let Some(state) = self.state.as_ref() else {
            return Err(localize::Error::Internal(
                "the engine was not initialized (run it through localize::localize)",
            ));
        };
        let (basis, region) = (state.basis.clone(), state.trust);
        let trust = region.radius();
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
        let solution = self.solve(&sub)?;
        let x = solution.x.clone();
        let m: Vec<f64> = x.iter().take(r).copied().collect();
        let step = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let on_box = m.iter().any(|v| v.abs() >= 0.99 * trust);
        // The model at m = 0 with its best extra variables is the merit at the current pose
        // (every problem's subproblem is exact there), so the predicted decrease is the merit
        // less the model's optimum; it is ≥ 0 up to the solver's tolerance.
        let optimum = sub.objective(&x);
        let predicted = (iter.merit - optimum).max(0.0);
        // Whether a rejection of this step proves stationarity (the trust core's certificate,
        // in the box's own norm, to the solve's resolution and the relative test).
        let tolerance = stationarity_tolerance(
            iter.merit,
            self.options.relative_decrease,
            solution.resolution(optimum),
        );
        let box_size = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let certifies = region.certifies(box_size, predicted, tolerance);
        let pose = *c.pose * SE3::exp(&basis.twist(&m));
        if let Some(s) = self.state.as_mut() {
            s.pending = Some((x, step, on_box, certifies));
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
        let Some((x, step, on_box, certifies)) = s.pending.take() else {
            return;
        };
        if outcome.accepted {
            let r = s.basis.dim();
            s.extra = x.iter().skip(r).copied().collect();
            s.trust.accepted(step, on_box);
        } else {
            s.trust.rejected(step);
            s.stationary = certifies;
        }
    }
    fn terminate(&self) -> Option<Status> {
        let s = self.state.as_ref()?;
        if s.stationary {
            return Some(Status::Converged {
                by: ConvergedBy::Stationary,
            });
        }
        s.trust.terminate()
    }
    fn subspace(&self) -> Option<&[Twist<f64>]> {
        Some(&self.subspace)
    }
    fn handles_degeneracy(&self) -> bool {
        true
    }
    fn acceptance(&self) -> Option<Acceptance> {
        Some(Acceptance::TrustRegion)
    }
    fn state(&self) -> Vec<(&'static str, f64)> {
        self.state
            .as_ref()
            .map_or_else(Vec::new, |s| vec![("trust", s.trust.radius())])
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

pub(crate) fn run<S: UpdateStrategy + Engine>(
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
pub(crate) trait Engine {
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
