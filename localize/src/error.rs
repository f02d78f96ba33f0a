//! Errors of the `localize` crate.

/// What was wrong with a localization problem, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not enough points for the motions to determine.
    #[error("{got} measurement points cannot determine a pose: at least {needed} are needed")]
    TooFewPoints {
        /// Points given.
        got: usize,
        /// Points needed.
        needed: usize,
    },
    /// A measurement with a NaN or infinite coordinate or weight.
    #[error("measurement {index} has a NaN or infinite {what}")]
    NonFinite {
        /// Index of the measurement.
        index: usize,
        /// "coordinate" or "weight".
        what: &'static str,
    },
    /// A negative or zero total weight.
    #[error("measurement {index} has weight {weight}; weights must be positive")]
    BadWeight {
        /// Index of the measurement.
        index: usize,
        /// The weight.
        weight: f64,
    },
    /// A face id that the model does not have.
    #[error("measurement {index} names face '{face}', which the model does not have (faces: {available})")]
    UnknownFace {
        /// Index of the measurement.
        index: usize,
        /// The face id.
        face: String,
        /// The model's face ids.
        available: String,
    },
    /// An invalid option.
    #[error("option {name} = {value}: {reason}")]
    BadOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: String,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// An algorithm name that the registry does not have.
    #[error("unknown algorithm '{name}'; expected one of {expected}")]
    UnknownAlgorithm {
        /// The name given.
        name: String,
        /// The names known.
        expected: String,
    },
    /// An invalid setup (2.5D contact face, faces that 2.5D localization cannot use).
    #[error("{0}")]
    Setup(String),
    /// A strategy could not propose a step (e.g. its convex subproblem has no solution); the
    /// strategy keeps the typed cause (e.g. `envelope::Error::Solver` with clarabel's status).
    #[error("strategy {strategy}: {message}")]
    Strategy {
        /// The strategy's name.
        strategy: &'static str,
        /// What went wrong.
        message: String,
    },
    /// An error from the foot-point layer.
    #[error(transparent)]
    Homing(#[from] homing::Error),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
