//! Errors of the `tolerance` crate.

/// What was wrong with a reliability request, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A confidence outside (0, 1).
    #[error("confidence {0}: it must lie strictly between 0 and 1 (e.g. 0.99)")]
    BadConfidence(f64),
    /// Too few points for the motions to determine: no degrees of freedom are left for the noise.
    #[error("no degrees of freedom left for the noise (F({d1}, {d2})): measure more points than the {d1} motions to determine")]
    TooFewDegreesOfFreedom {
        /// Numerator degrees of freedom.
        d1: i64,
        /// Denominator degrees of freedom.
        d2: i64,
    },
    /// A geometric-element fit that cannot be made (too few or degenerate points, a method that
    /// does not apply, no convergence); the message says why.
    #[error("{0}")]
    Element(String),
    /// A GD&T specification that cannot be evaluated (unknown faces or datums, too few datums
    /// for a control, a modifier on a feature without size, ...); the message says which and
    /// what to do.
    #[error("{0}")]
    Gdt(String),
    /// An error of the model (an unknown face, a bad surface).
    #[error(transparent)]
    Surfaces(#[from] surfaces::Error),
    /// A numerical failure.
    #[error("numerical failure: {0}")]
    Numerical(&'static str),
    /// An error forming the subalgebras.
    #[error(transparent)]
    Lie(#[from] lie::Error),
    /// An error of the minimum-zone engine.
    #[error("minimum-zone fit: {0}")]
    Envelope(String),
    /// An error of the problem or of the foot points.
    #[error(transparent)]
    Localize(#[from] localize::Error),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
