//! Errors of the `envelope` crate.

/// What went wrong, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The convex subproblem solver failed (not an infeasible problem: those are results).
    #[error("the LP/QP solver failed at iteration {iteration}: {status}; the problem may be badly scaled")]
    Solver {
        /// SLP iteration.
        iteration: usize,
        /// The solver's status.
        status: String,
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
