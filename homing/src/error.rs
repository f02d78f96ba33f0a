//! Errors of the `homing` crate.

/// What was wrong with a foot-point query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The query point has a NaN or infinite coordinate.
    #[error("query point {index} has a NaN or infinite coordinate; pass finite coordinates")]
    NonFinite {
        /// Index of the point in the batch (0 for a single query).
        index: usize,
    },
    /// A face index beyond the model's faces.
    #[error("face index {index} is out of range: the model has {count} faces")]
    NoSuchFace {
        /// The index given.
        index: usize,
        /// The number of faces.
        count: usize,
    },
    /// Batch inputs of different lengths.
    #[error("{what}: {got} entries given, {expected} expected")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// How many were given.
        got: usize,
        /// How many were expected.
        expected: usize,
    },
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
