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
    /// does not apply, no convergence).
    #[error(transparent)]
    Element(#[from] ElementError),
    /// A GD&T specification that cannot be evaluated (unknown faces or datums, too few datums
    /// for a control, a modifier on a feature without size, a datum or feature whose fit
    /// failed): which datum or control, what is wrong and what to do, and the failed fit as
    /// the source.
    #[error("{what}: {reason}")]
    Gdt {
        /// The datum, control or feature ("datum A", "control 3 (flatness)", …).
        what: String,
        /// What is wrong, and what to do.
        reason: String,
        /// The error of the fit it needed, when one failed.
        #[source]
        cause: Option<Box<Error>>,
    },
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
    Envelope(#[source] Box<envelope::Error>),
    /// An error of the problem or of the foot points.
    #[error(transparent)]
    Localize(#[from] localize::Error),
}

impl From<envelope::Error> for Error {
    fn from(e: envelope::Error) -> Self {
        Self::Envelope(Box::new(e))
    }
}

impl Error {
    /// An element fit that returned another kind of element than asked for (a bug).
    pub(crate) fn wrong_element() -> Self {
        Self::Element(ElementError::Internal(
            "the fit returned another kind of element than it was asked for",
        ))
    }

    /// A GD&T error of `what` (a datum, a control): `reason`.
    pub(crate) fn gdt(what: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Self::Gdt {
            what: what.to_string(),
            reason: reason.into(),
            cause: None,
        }
    }

    /// A GD&T error of `what` caused by the failure `cause` of a fit it needed.
    pub(crate) fn gdt_because(what: impl std::fmt::Display, cause: Error) -> Self {
        Self::Gdt {
            what: what.to_string(),
            reason: cause.to_string(),
            cause: Some(Box::new(cause)),
        }
    }
}

/// Why a geometric-element fit cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ElementError {
    /// A name (element kind, fit method) that is not known.
    #[error("unknown {what} '{name}'; expected one of {expected}")]
    UnknownName {
        /// "element" or "fit method".
        what: &'static str,
        /// The name given.
        name: String,
        /// The names known.
        expected: String,
    },
    /// Fewer points than the element's parameters.
    #[error("{got} points cannot determine a {kind}: it needs at least {needed}")]
    TooFewPoints {
        /// The element.
        kind: String,
        /// Points given.
        got: usize,
        /// Points needed.
        needed: usize,
    },
    /// A point with a NaN or infinite coordinate.
    #[error("point {index} has a NaN or infinite coordinate")]
    NonFinite {
        /// The point's index.
        index: usize,
    },
    /// A method that does not apply to the element.
    #[error("a {method} fit exists for circles, spheres and cylinders, not a {kind}")]
    MethodNotApplicable {
        /// The method.
        method: &'static str,
        /// The element.
        kind: String,
    },
    /// Points that cannot carry the element: all at one place, collinear, coplanar, not
    /// surrounding an inscribed element.
    #[error("{0}")]
    Degenerate(String),
    /// No start converged, or the iteration limit was reached.
    #[error("{0}")]
    NotConverged(String),
    /// The convex subproblem of a zone fit failed.
    #[error("the LP of a zone fit failed: {0}")]
    Solver(#[from] envelope::lp::SubproblemError),
    /// An invariant of the library that did not hold: a bug, reported rather than a panic.
    #[error("internal: {0}")]
    Internal(&'static str),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
