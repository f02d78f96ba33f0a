//! The range of sizes a model may hold: every length (a radius, a coordinate, a knot span)
//! is checked where it enters, so that a model that cannot be computed on is refused when it
//! is read, naming the field, not later while the points are fitted.

use crate::error::{Error, Result};

/// The largest coordinate or dimension of a model, in its units (1e9: a kilometre in
/// micrometres). Beyond it, squared distances and the foot-point equations lose their digits.
pub const MAX_SIZE: f64 = 1e9;

/// The smallest dimension (a radius, a semi-axis) of a model, in its units.
pub const MIN_SIZE: f64 = 1e-9;

/// Checks that a dimension is finite, positive and within [`MIN_SIZE`] ..= [`MAX_SIZE`].
pub(crate) fn positive(what: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() && (MIN_SIZE..=MAX_SIZE).contains(&x) {
        Ok(x)
    } else if x.is_finite() && x > 0.0 {
        Err(Error::Invalid {
            what,
            message: format!(
                "{} is outside the supported sizes {MIN_SIZE:e} to {MAX_SIZE:e} (check the model's units)",
                short(x)
            ),
        })
    } else {
        Err(Error::Invalid {
            what,
            message: format!("must be a positive finite number, got {}", short(x)),
        })
    }
}

/// A number for a message: at most 6 significant digits, in exponent form when large or small
/// (never the 309 digits of `{}` on 1e308).
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.5e}")
    }
}
