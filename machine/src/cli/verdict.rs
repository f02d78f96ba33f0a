//! One exit-status policy for every subcommand, and the warnings that make a result's answer
//! untrustworthy though its run converged.
//!
//! | status | meaning |
//! |---|---|
//! | 0 | the run converged (or is degenerate only in motions it lists) and everything checked is within tolerance |
//! | 2 | bad input: nothing computed, a one-line message on stderr |
//! | 3 | the result is settled but out of tolerance: a GD&T control failed, a face's zone exceeds its tolerance, a required bound was not met |
//! | 4 | no answer to trust: the run did not converge (max_iterations, diverged, no_descent, time_limit, stopped), or it converged to a pose its residuals contradict (outliers pulled a least-squares fit, the points are in other units than the model) |
//!
//! 4 wins over 3: a verdict on tolerances from a pose that is not an answer is no verdict.

use localize::{LocalizeResult, Problem, Status};

/// No answer to trust.
pub(crate) const NOT_CONVERGED: u8 = 4;
/// Out of tolerance.
pub(crate) const OUT_OF_TOLERANCE: u8 = 3;

/// The exit status of a result: 4 unless `settled`, then 3 unless `within`, then 0.
pub(crate) fn exit_status(settled: bool, within: bool) -> u8 {
    if !settled {
        NOT_CONVERGED
    } else if !within {
        OUT_OF_TOLERANCE
    } else {
        0
    }
}

/// A run's status is an answer: converged, or degenerate (the pose is determined but for the
/// free motions the result lists, which the points cannot fix).
pub(crate) fn settled(status: Status) -> bool {
    status.is_converged() || status == Status::Degenerate
}

/// Why a localization is not to be trusted, one sentence each (empty: nothing seen): points in
/// other units than the model (whatever the status: such a run often ends at its iteration
/// limit); with `outlier_check` and a converged run, outliers pulling it. The caller turns the
/// check off for a weighted fit (--robust, --trim, --max-distance: it has chosen what to leave
/// out, and its kernel's tails keep far points at small weights; it is judged by its outliers
/// list) and for --accept-outliers (residuals the user knows for the part's real form).
pub(crate) fn localization_warnings(
    problem: &Problem,
    r: &LocalizeResult,
    outlier_check: bool,
) -> Vec<String> {
    let mut w = Vec::new();
    let l = problem.length_scale();
    let spread = r.residual_spread(1e-6 * l);
    if let Some(units) = units_warning(problem.spread(), l, spread.rms, problem.model().units()) {
        w.push(units);
    } else if outlier_check && settled(r.status) && spread.suggests_outliers() {
        w.push(format!(
            "the residuals hold outliers: rms {:.6} is {:.0}× the spread {:.6} of the typical point and {} of {} points lie beyond {}× it; the least-squares pose is pulled by them: fit robustly (--robust tukey, or --max-distance D), or give --accept-outliers if these residuals are the part's real form",
            spread.rms,
            spread.rms / spread.scale,
            spread.scale,
            spread.far,
            spread.points,
            localize::ResidualSpread::FAR,
        ));
    }
    w
}

/// Millimetres per inch.
const INCH: f64 = 25.4;

/// The points' spread (rms distance from their centroid) against the model's size `l`, when
/// the fit is poor (rms beyond a tenth of the points' spread: points of the wrong scale fit
/// no better than their own size): points 25.4 times smaller
/// than a part they fit badly are inches against a millimetre model, 25.4 times larger
/// millimetres against an inch model.
fn units_warning(points_spread: f64, l: f64, rms: f64, units: &str) -> Option<String> {
    if !(points_spread > 0.0 && l > 0.0 && rms > 0.1 * points_spread) {
        return None;
    }
    // The points of a part probed all over spread over a sizeable fraction of its size.
    let plausible = |s: f64| s > 0.05 * l && s < 2.0 * l;
    if !plausible(points_spread) && plausible(points_spread * INCH) {
        return Some(format!(
            "the points lie {points_spread:.4} (rms) from their centroid but the model ({units}) is {l:.4} across, and they fit it poorly (rms {rms:.6}): if they are in inches against a millimetre model, multiply them by 25.4"
        ));
    }
    if !plausible(points_spread) && plausible(points_spread / INCH) {
        return Some(format!(
            "the points lie {points_spread:.4} (rms) from their centroid but the model ({units}) is {l:.4} across, and they fit it poorly (rms {rms:.6}): if they are in millimetres against an inch model, divide them by 25.4"
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_policy_orders_its_statuses() {
        assert_eq!(exit_status(true, true), 0);
        assert_eq!(exit_status(true, false), 3);
        assert_eq!(exit_status(false, true), 4);
        assert_eq!(exit_status(false, false), 4);
        assert!(settled(Status::Degenerate));
        assert!(!settled(Status::MaxIterations));
        assert!(!settled(Status::TimeLimit));
    }

    #[test]
    fn units_are_suspected_only_for_a_poor_fit_at_a_factor_of_an_inch() {
        // A 100 mm part probed all over: spread 30.
        assert!(units_warning(30.0, 100.0, 5.0, "mm").is_none());
        // The same points in inches, fitting badly.
        let inch = units_warning(30.0 / 25.4, 100.0, 5.0, "mm").unwrap();
        assert!(inch.contains("inches"), "{inch}");
        // ... fitting well, or merely poorly: a small feature probed alone.
        assert!(units_warning(30.0 / 25.4, 100.0, 1e-3, "mm").is_none());
        assert!(units_warning(30.0 / 25.4, 100.0, 0.05, "mm").is_none());
        let mm = units_warning(30.0 * 25.4, 100.0, 500.0, "mm").unwrap();
        assert!(mm.contains("millimetres against an inch"), "{mm}");
    }
}
