//! The scalar type of every group, the numerical limits shared by the workspace, and its one
//! line minimizer ([`golden_section`]).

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

/// The minimizer of a unimodal function `f` on [a, b] by golden-section search (Kiefer 1953):
/// each step keeps the part of the bracket that holds the lower of two interior values,
/// shrinking it by 1/φ with one new evaluation, until it is no wider than `tol` (at most 200
/// steps); the bracket's midpoint is returned.
///
/// The one line minimizer of the workspace: the exact line search of the symmetric
/// strategies, the nearest point of an elliptic edge, the datum turns and shifts of GD&T, each
/// after a scan that brackets the minimum.
///
/// ```
/// let t = lie::scalar::golden_section(|t| (t - 0.3) * (t - 0.3), 0.0, 1.0, 1e-12);
/// assert!((t - 0.3).abs() < 1e-9);
/// ```
pub fn golden_section(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if !(b - a > tol) {
            break;
        }
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
    0.5 * (a + b)
}
