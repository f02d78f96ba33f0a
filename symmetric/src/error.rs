//! Errors of the `symmetric` crate.

/// What was wrong with a symmetric localization request, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A ball radius that is not a positive number.
    #[error("ball radius {0}: it must be a positive length (the largest step per iteration, in model units)")]
    BadBallRadius(f64),
    /// A given 𝒢0 that is not closed under the Lie bracket, hence not the algebra of a subgroup.
    #[error("the given symmetry subalgebra (dimension {dim}) is not closed under the Lie bracket: it is not the symmetry of any feature; give a subalgebra from lie::Subalgebra's feature constructors or their intersections")]
    NotASubgroup {
        /// Its dimension.
        dim: usize,
    },
    /// An error of the problem or the driver.
    #[error(transparent)]
    Localize(#[from] localize::Error),
    /// An error forming the subalgebras.
    #[error(transparent)]
    Lie(#[from] lie::Error),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
