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
    /// A request that cannot be posed.
    #[error("{0}")]
    Setup(String),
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
