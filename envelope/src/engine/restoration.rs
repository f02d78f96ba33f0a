//! The restoration of a pose onto a problem's constraints: the last step of a run.

use super::options::SlpOptions;
use super::problem::SlpProblem;
use super::slp::{run, Engine, Slp};
use crate::error::{Error, Result};
use lie::{Twist, SE3};
use localize::{
    ConvergedBy, Correspondences, Feedback, IterState, MeritKind, Problem, Proposal, Status,
    UpdateStrategy,
};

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
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        _state: &IterState<'_>,
    ) -> localize::Result<Proposal> {
        Ok(match self.inner.correct(c)? {
            Some(g) => Proposal::Pose(g),
            None => {
                self.done = true;
                Proposal::Pose(*c.pose)
            }
        })
    }
    fn feedback(&mut self, outcome: Feedback) {
        if !outcome.accepted {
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
