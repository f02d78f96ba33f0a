//! [`LocalizeOptions`]: documented defaults chosen from the problem's scale, and validation.

use crate::error::{Error, Result};
use crate::weighting::Weighting;
use lie::Twist;
use std::time::Duration;

/// Default relative singular-value threshold below which a motion counts as undetermined.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-6;

/// The frame a [`Lock`]'s motions are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum LockFrame {
    /// The model frame: the pose moves as g·exp(ξ̂) with ξ in the free motions (default).
    #[default]
    Model,
    /// The machine frame: the pose moves as exp(η̂)·g with η in the free motions (at every
    /// iterate the body twists Ad_{g⁻¹}η).
    Machine,
}

/// One of the six coordinate motions of a frame: translations along and rotations about its
/// axes (through its origin).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Motion {
    /// Translation along x.
    X,
    /// Translation along y.
    Y,
    /// Translation along z.
    Z,
    /// Rotation about x.
    Rx,
    /// Rotation about y.
    Ry,
    /// Rotation about z.
    Rz,
}

impl Motion {
    /// All six, translations first.
    pub const ALL: [Motion; 6] = [Self::X, Self::Y, Self::Z, Self::Rx, Self::Ry, Self::Rz];

    /// The name on the command line: x, y, z, rx, ry, rz.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::X => "x",
            Self::Y => "y",
            Self::Z => "z",
            Self::Rx => "rx",
            Self::Ry => "ry",
            Self::Rz => "rz",
        }
    }

    /// The unit twist of the motion.
    pub fn twist(&self) -> Twist<f64> {
        use nalgebra::Vector3;
        let (v, w) = match self {
            Self::X => (Vector3::x(), Vector3::zeros()),
            Self::Y => (Vector3::y(), Vector3::zeros()),
            Self::Z => (Vector3::z(), Vector3::zeros()),
            Self::Rx => (Vector3::zeros(), Vector3::x()),
            Self::Ry => (Vector3::zeros(), Vector3::y()),
            Self::Rz => (Vector3::zeros(), Vector3::z()),
        };
        Twist::new(v, w)
    }
}

impl std::str::FromStr for Motion {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|m| m.as_str().eq_ignore_ascii_case(s.trim()))
            .ok_or(Error::BadOption {
                name: "lock",
                value: s.to_string(),
                reason: "a motion is one of x, y, z, rx, ry, rz",
            })
    }
}

/// A constrained fit (a DOF lock): the pose moves only along the motions left free. The
/// locked motions are reported as fixed and the bounds are formed in the free ones.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Lock {
    /// A basis of the free motions, in `frame`.
    pub free: Vec<Twist<f64>>,
    /// The frame of `free`.
    pub frame: LockFrame,
}

impl Lock {
    /// The lock of the coordinate motions `locked` of `frame` (the others stay free).
    pub fn motions(locked: &[Motion], frame: LockFrame) -> Self {
        Self {
            free: Motion::ALL
                .iter()
                .filter(|m| !locked.contains(m))
                .map(Motion::twist)
                .collect(),
            frame,
        }
    }

    /// The lock that leaves the motions `free` (twists in `frame`) free.
    pub fn free(free: Vec<Twist<f64>>, frame: LockFrame) -> Self {
        Self { free, frame }
    }

    /// The free motions as body twists (model frame) at the pose `g`.
    pub fn free_at(&self, g: &lie::SE3<f64>) -> Vec<Twist<f64>> {
        match self.frame {
            LockFrame::Model => self.free.clone(),
            LockFrame::Machine => {
                let back = g.inverse();
                self.free.iter().map(|t| back.adjoint_act(t)).collect()
            }
        }
    }
}

/// The relative termination test with δ1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum RelativeTest {
    /// Stop when the objective decreased by less than δ1 relatively: 0 ≤ 1 − E_k/E_{k−1} < δ1
    /// (thesis Algorithm 1 Step 1(e)); an increase never stops the run.
    #[default]
    Decrease,
    /// Stop when the objective changed by less than δ1 relatively in either direction,
    /// |1 − E_k/E_{k−1}| ≤ δ1 (`symmetric-localization-convergence.txt`, Algorithm 2 step 6).
    Change,
}

/// How the executor decides whether a proposal becomes the next pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Acceptance {
    /// Every proposal is taken: each algorithm runs as published (the default).
    #[default]
    None,
    /// The line-search safeguard (after `symmetric-localization-convergence.txt` §3): backtrack
    /// along the geodesic g·exp(t log(g⁻¹g_new)), t = 1, ½, ¼, … (at most 30 halvings), until
    /// the merit (with the foot points of the trial pose) does not increase, which makes every
    /// strategy monotone (thesis eq. 2.30). When no t gives descent the run ends with
    /// [`crate::Status::NoDescent`].
    Backtracking,
    /// Trust region: a proposal is taken only when it lowers the merit by more than rounding,
    /// E_new ≤ E − 10⁻¹⁵(1 + |E|) (or leaves the pose unchanged without raising it); a rejected
    /// trial first gets the strategy's second-order correction
    /// ([`crate::UpdateStrategy::correct`]); otherwise the pose stays and the strategy is told
    /// ([`crate::Feedback`] with `accepted` false) so that it shrinks its region. A rejected step whose
    /// predicted decrease is at the level of rounding ends the run as converged
    /// ([`crate::ConvergedBy::Stationary`]).
    TrustRegion,
}

/// Options of the alternating driver. Every tolerance left at `None` is chosen from the problem:
/// L is the model size and W = Σ w_i the total weight.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
#[non_exhaustive]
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
    /// How proposals are accepted (default [`Acceptance::None`], so that each algorithm runs
    /// as published; [`Acceptance::Backtracking`] is the line-search safeguard).
    pub acceptance: Acceptance,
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
    /// The weighting stage (robust kernels, trim, gate; [`crate::weighting`]); none by
    /// default.
    pub weighting: Option<Weighting>,
    /// A DOF lock: the motions the pose may take ([`Lock`]); all by default.
    pub lock: Option<Lock>,
    /// Stop with [`crate::Status::TimeLimit`] when the run has taken this long (checked
    /// between iterations); none by default.
    pub time_limit: Option<Duration>,
}

impl Default for LocalizeOptions {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            relative_decrease: 1e-12,
            relative_test: RelativeTest::Decrease,
            objective_floor: None,
            step_tolerance: None,
            acceptance: Acceptance::None,
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            divergence_factor: 1e8,
            divergence_distance: None,
            weighting: None,
            lock: None,
            time_limit: None,
        }
    }
}

impl LocalizeOptions {
    /// The defaults (the same as [`Default::default`]), as the start of a builder chain.
    pub fn new() -> Self {
        Self::default()
    }
    /// With this iteration limit.
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    /// With this δ1.
    pub fn with_relative_decrease(mut self, delta: f64) -> Self {
        self.relative_decrease = delta;
        self
    }
    /// With this relative test.
    pub fn with_relative_test(mut self, test: RelativeTest) -> Self {
        self.relative_test = test;
        self
    }
    /// With this objective floor δ2.
    pub fn with_objective_floor(mut self, floor: f64) -> Self {
        self.objective_floor = Some(floor);
        self
    }
    /// With this step tolerance.
    pub fn with_step_tolerance(mut self, tolerance: f64) -> Self {
        self.step_tolerance = Some(tolerance);
        self
    }
    /// With this acceptance rule.
    pub fn with_acceptance(mut self, acceptance: Acceptance) -> Self {
        self.acceptance = acceptance;
        self
    }
    /// With this rank tolerance.
    pub fn with_rank_tolerance(mut self, tolerance: f64) -> Self {
        self.rank_tolerance = tolerance;
        self
    }
    /// With this divergence factor.
    pub fn with_divergence_factor(mut self, factor: f64) -> Self {
        self.divergence_factor = factor;
        self
    }
    /// With this divergence distance.
    pub fn with_divergence_distance(mut self, distance: f64) -> Self {
        self.divergence_distance = Some(distance);
        self
    }
    /// With this weighting stage (robust kernels, trim, gate).
    pub fn with_weighting(mut self, weighting: Weighting) -> Self {
        self.weighting = Some(weighting);
        self
    }
    /// With this DOF lock.
    pub fn with_lock(mut self, lock: Lock) -> Self {
        self.lock = Some(lock);
        self
    }
    /// With this time limit.
    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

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
                surfaces::limits::short(self.relative_decrease),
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
                    return bad(
                        name,
                        surfaces::limits::short(v),
                        "must be a non-negative number",
                    );
                }
            }
        }
        if !(self.rank_tolerance.is_finite()
            && self.rank_tolerance > 0.0
            && self.rank_tolerance < 1.0)
        {
            return bad(
                "rank_tolerance",
                surfaces::limits::short(self.rank_tolerance),
                "must lie in (0, 1)",
            );
        }
        if !(self.divergence_factor.is_finite() && self.divergence_factor > 1.0) {
            return bad(
                "divergence_factor",
                surfaces::limits::short(self.divergence_factor),
                "must be greater than 1",
            );
        }
        if let Some(w) = &self.weighting {
            w.validate()?;
        }
        if let Some(l) = &self.lock {
            if l.free.is_empty() {
                return bad(
                    "lock",
                    "every motion".into(),
                    "a lock must leave at least one motion free",
                );
            }
            if l.free
                .iter()
                .any(|t| !t.to_vector().iter().all(|x| x.is_finite()))
            {
                return bad("lock", "a free motion".into(), "must be finite");
            }
        }
        Ok(())
    }
}
