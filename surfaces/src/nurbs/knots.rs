//! Knot-vector validation.

use super::basis::MAX_DEGREE;

/// Checks a knot vector for `n_ctrl` control points of degree `p`: finite, non-decreasing,
/// count n_ctrl + p + 1, no multiplicity above p + 1, degree at most
/// [`MAX_DEGREE`], and a
/// non-empty parameter range. Returns a message saying what is wrong.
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
    Ok(())
}
