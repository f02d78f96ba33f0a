//! Errors of the `envelope` crate.

/// What went wrong, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The convex subproblem solver failed (not an infeasible problem: those are results).
    #[error("the LP/QP solver failed at iteration {iteration}: {status}; the problem may be badly scaled")]
    Solver {
        /// SLP iteration.
        iteration: usize,
        /// Why: clarabel's [`clarabel::solver::SolverStatus`], or its refusal of the data.
        status: crate::lp::SubproblemError,
    },
    /// An option out of its range.
    #[error("{name} = {value}: {reason}")]
    BadOption {
        /// The option (`SlpOptions::trust`, …).
        name: &'static str,
        /// Its value.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
    /// A name (method, objective) that is not one of those known.
    #[error("unknown {what} '{name}'; expected one of {expected}")]
    UnknownName {
        /// What was named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names known.
        expected: String,
    },
    /// A stage's fit diverged.
    #[error("the fit of the {stage} diverged after {iterations} iterations; give a better initial pose (--init)")]
    Diverged {
        /// The stage ("finished faces", …).
        stage: &'static str,
        /// Iterations run.
        iterations: usize,
    },
    /// The unfinished faces' points cannot form an envelopment problem.
    #[error("the unfinished points cannot be enveloped: {0}")]
    Unfinished(#[source] localize::Error),
    /// The model.
    #[error("the model: {0}")]
    Model(#[from] surfaces::Error),
    /// An error of the problem or the foot points.
    #[error(transparent)]
    Localize(#[from] localize::Error),
    /// An error of the symmetric stage.
    #[error(transparent)]
    Symmetric(#[from] symmetric::Error),
    /// An error forming subalgebras.
    #[error(transparent)]
    Lie(#[from] lie::Error),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
