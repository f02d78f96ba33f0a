//! Errors of the `lie` crate: every fallible public function returns [`Error`].

/// What was wrong with the input, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input contained NaN or an infinite value.
    #[error("{what} contains a NaN or infinite value; pass finite numbers")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A direction or axis had (numerically) zero length.
    #[error("{what} has zero length; pass a non-zero direction")]
    ZeroDirection {
        /// Which input.
        what: &'static str,
    },
    /// A matrix that should be a rotation is not orthonormal with determinant +1.
    #[error(
        "matrix is not a rotation: |RᵀR − I| = {orthogonality_error:.3e}, det = {determinant:.6} \
         (allowed deviation {tolerance:.1e}); re-orthonormalize it with SO3::from_matrix_nearest"
    )]
    NotARotation {
        /// Frobenius norm of RᵀR − I.
        orthogonality_error: f64,
        /// Determinant of the matrix.
        determinant: f64,
        /// The tolerance that was exceeded.
        tolerance: f64,
    },
    /// A 4×4 matrix whose last row is not (0, 0, 0, 1).
    #[error("homogeneous matrix has last row {row:?}, expected [0, 0, 0, 1]")]
    NotHomogeneous {
        /// The offending last row.
        row: [f64; 4],
    },
    /// A length scale, tolerance or similar parameter that must be positive was not.
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// Two subspaces that must form a direct sum M0 ⊕ G0 = se(3) do not.
    #[error(
        "M0 (dim {m0}) and G0 (dim {g0}) do not form a direct sum of se(3); \
         use Subalgebra::complement to build a valid M0"
    )]
    NotComplementary {
        /// Dimension of the proposed complement.
        m0: usize,
        /// Dimension of the subalgebra.
        g0: usize,
    },
    /// An iterative computation (coset split, coset distance) did not converge.
    #[error(
        "{what} did not converge after {iterations} iterations (residual {residual:.3e}); {hint}"
    )]
    NoConvergence {
        /// Which computation.
        what: &'static str,
        /// Iterations spent.
        iterations: usize,
        /// Residual at the end.
        residual: f64,
        /// What to try.
        hint: &'static str,
    },
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;

/// Checks that every value is finite.
pub(crate) fn check_finite<T: crate::scalar::Real>(what: &'static str, values: &[T]) -> Result<()> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { what })
    }
}

/// Converts a scalar for an error message.
pub(crate) fn to_f64<T: crate::scalar::Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// The unit vector of `d`, or an error naming `what` when it is zero or not finite.
pub(crate) fn unit_vector<T: crate::scalar::Real>(
    what: &'static str,
    d: &nalgebra::Vector3<T>,
) -> Result<nalgebra::Vector3<T>> {
    check_finite(what, d.as_slice())?;
    let n = d.norm();
    if n == T::zero() {
        return Err(Error::ZeroDirection { what });
    }
    Ok(d / n)
}
