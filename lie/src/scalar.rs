//! The scalar type of every group, and the numerical limits shared by the workspace.

/// The scalar type of every group: a real field that is `Copy` (f64, f32).
pub trait Real: nalgebra::RealField + Copy {}

/// The iteration limit of every SVD and symmetric eigendecomposition in the workspace: they
/// converge in tens of sweeps, and nalgebra's unlimited default never ends on non-finite
/// entries (a hang instead of an error).
pub const MAX_SWEEPS: usize = 10_000;
impl<T: nalgebra::RealField + Copy> Real for T {}

/// Converts an f64 literal into the scalar type.
#[inline]
pub(crate) fn lit<T: Real>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}
