//! Knot-vector validation.

use super::basis::MAX_DEGREE;

/// The smallest and largest extent of a knot vector (its last knot less its first).
pub const KNOT_MIN_RANGE: f64 = 1e-12;
/// See [`KNOT_MIN_RANGE`].
pub const KNOT_MAX_RANGE: f64 = 1e12;
/// The smallest non-zero knot span, relative to the knot range.
pub const KNOT_MIN_SPAN: f64 = 1e-15;

/// Checks a knot vector for `n_ctrl` control points of degree `p`: finite, non-decreasing,
/// count n_ctrl + p + 1, no multiplicity above p + 1, degree at most
/// [`MAX_DEGREE`], a non-empty parameter range, a knot range within
/// [`KNOT_MIN_RANGE`]..=[`KNOT_MAX_RANGE`], and no non-zero span below [`KNOT_MIN_SPAN`] of the range. Returns a message saying what is wrong.
pub fn validate_knots(knots: &[f64], n_ctrl: usize, p: usize) -> Result<(), String> {
    if p == 0 || p > MAX_DEGREE {
        return Err(format!(
            "degree must be between 1 and {MAX_DEGREE}, got {p}"
        ));
    }
    if n_ctrl < p + 1 {
        return Err(format!(
            "degree {p} needs at least {} control points, got {n_ctrl}",
            p + 1
        ));
    }
    let expected = n_ctrl + p + 1;
    if knots.len() != expected {
        return Err(format!(
            "wrong count: {} knots, but {n_ctrl} control points of degree {p} need {expected} (control points + degree + 1)",
            knots.len()
        ));
    }
    if let Some(i) = knots.iter().position(|k| !k.is_finite()) {
        return Err(format!("knot {i} is not finite"));
    }
    if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
        return Err(format!(
            "decreasing at index {}: {} after {}",
            i + 1,
            knots[i + 1],
            knots[i]
        ));
    }
    let mut i = 0;
    while i < knots.len() {
        let mut j = i;
        while j + 1 < knots.len() && knots[j + 1] == knots[i] {
            j += 1;
        }
        let mult = j - i + 1;
        if mult > p + 1 {
            return Err(format!(
                "knot {} has multiplicity {mult}, above degree + 1 = {}",
                knots[i],
                p + 1
            ));
        }
        i = j + 1;
    }
    if knots[n_ctrl] <= knots[p] {
        return Err(
            "empty parameter range: knots[degree] must be below knots[control points]".into(),
        );
    }
    // A parameter range or a knot span the arithmetic cannot resolve (a denormal span divides
    // the basis functions by ~1e-308): refused here rather than NaN in a foot point later.
    let (first, last) = (knots[0], knots[knots.len() - 1]);
    let range = last - first;
    if !(KNOT_MIN_RANGE..=KNOT_MAX_RANGE).contains(&range)
        || first.abs().max(last.abs()) > KNOT_MAX_RANGE
    {
        return Err(format!(
            "the knots span {first:e} to {last:e}: the range must lie within {KNOT_MIN_RANGE:e} to {KNOT_MAX_RANGE:e} (rescale the parameters)"
        ));
    }
    if let Some(i) = knots
        .windows(2)
        .position(|w| w[1] > w[0] && w[1] - w[0] < KNOT_MIN_SPAN * range)
    {
        return Err(format!(
            "knots {i} and {} differ by {:e}, below {KNOT_MIN_SPAN:e} of the knot range: make them equal (a multiple knot) or space them apart",
            i + 1,
            knots[i + 1] - knots[i]
        ));
    }
    Ok(())
}
