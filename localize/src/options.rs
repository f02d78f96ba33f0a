//! [`LocalizeOptions`]: documented defaults chosen from the problem's scale, and validation.

use crate::error::{Error, Result};

/// The relative termination test with δ1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RelativeTest {
    /// Stop when the objective decreased by less than δ1 relatively: 0 ≤ 1 − E_k/E_{k−1} < δ1
    /// (thesis Algorithm 1 Step 1(e)); an increase never stops the run.
    #[default]
    Decrease,
    /// Stop when the objective changed by less than δ1 relatively in either direction,
    /// |1 − E_k/E_{k−1}| ≤ δ1 (`symmetric-localization-convergence.txt`, Algorithm 2 step 6).
    Change,
}

/// Options of the alternating driver. Every tolerance left at `None` is chosen from the problem:
/// L is the model size and W = Σ w_i the total weight.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalizeOptions {
    /// Maximum number of iterations (default 500).
    pub max_iterations: usize,
    /// δ1 of Algorithm 1 Step 1(e): stop when 1 − E_k/E_{k−1} < δ1 (default 1e-12).
    pub relative_decrease: f64,
    /// Which relative test δ1 applies to (default [`RelativeTest::Decrease`]).
    pub relative_test: RelativeTest,
    /// δ2 of Remark 2(iii): stop when E_k < δ2 (default W·(1e-12·min(L, s))², s the points'
    /// [`crate::Problem::spread`]: with exact data the
    /// objective falls to ~1e-25 and the relative test alone never stops).
    pub objective_floor: Option<f64>,
    /// Stop when the step ‖(v, L ω)‖ of the update falls below this length (default 1e-13·L).
    pub step_tolerance: Option<f64>,
    /// Line-search safeguard (after `symmetric-localization-convergence.txt` §3): backtrack along
    /// the geodesic g·exp(t log(g⁻¹g_new)), t = 1, ½, ¼, …, until the objective (with the foot
    /// points of the trial pose) does not increase, which makes every strategy monotone
    /// (thesis eq. 2.30). Default off, so that each algorithm runs as published.
    pub line_search: bool,
    /// A singular value of the point-to-plane Jacobian (centered and scaled) below this fraction
    /// of the largest marks an undetermined motion (default 1e-6).
    pub rank_tolerance: f64,
    /// The run is `Diverged` when the objective exceeds this factor times its initial value
    /// (default 1e8), or any value becomes non-finite.
    pub divergence_factor: f64,
    /// The run is also `Diverged` when it ends with the centroid of the points, in the model
    /// frame, farther than this from where it started (default 10·L: a converging run moves the
    /// points by about the initial error, while a diverging one carries them away along an
    /// unbounded surface, as FSL does on the paraboloid of
    /// `symmetric-localization-convergence.txt`). Runs that wander off and come back are not
    /// affected.
    pub divergence_distance: Option<f64>,
}

impl Default for LocalizeOptions {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            relative_decrease: 1e-12,
            relative_test: RelativeTest::Decrease,
            objective_floor: None,
            step_tolerance: None,
            line_search: false,
            rank_tolerance: crate::DEFAULT_RANK_TOLERANCE,
            divergence_factor: 1e8,
            divergence_distance: None,
        }
    }
}

impl LocalizeOptions {
    /// Rejects nonsense before solving: zero iterations, negative or non-finite tolerances.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, value: String, reason: &'static str| {
            Err(Error::BadOption {
                name,
                value,
                reason,
            })
        };
        if self.max_iterations == 0 {
            return bad(
                "max_iterations",
                "0".into(),
                "at least one iteration is needed",
            );
        }
        if !(self.relative_decrease.is_finite() && self.relative_decrease >= 0.0) {
            return bad(
                "relative_decrease",
                self.relative_decrease.to_string(),
                "must be a non-negative number",
            );
        }
        for (name, v) in [
            ("objective_floor", self.objective_floor),
            ("step_tolerance", self.step_tolerance),
            ("divergence_distance", self.divergence_distance),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(name, v.to_string(), "must be a non-negative number");
                }
            }
        }
        if !(self.rank_tolerance.is_finite()
            && self.rank_tolerance > 0.0
            && self.rank_tolerance < 1.0)
        {
            return bad(
                "rank_tolerance",
                self.rank_tolerance.to_string(),
                "must lie in (0, 1)",
            );
        }
        if !(self.divergence_factor.is_finite() && self.divergence_factor > 1.0) {
            return bad(
                "divergence_factor",
                self.divergence_factor.to_string(),
                "must be greater than 1",
            );
        }
        Ok(())
    }
}
