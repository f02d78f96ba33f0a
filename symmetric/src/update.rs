//! The four symmetric updates as one [`UpdateStrategy`] over 𝓜0.

use crate::line_search::{step_length, Along, LineSearch};
use crate::lsp::{Linearization, ReducedSystem};
use lie::Twist;
use localize::{Correspondences, Proposal, UpdateStrategy};

/// The algorithms of `symmetric-localization-convergence.txt`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Algorithm {
    /// Tangent symmetric localization: the point-to-point LSP (paper eq. 5-7), full step.
    Tsl,
    /// Fast symmetric localization: the point-to-tangent-plane LSP (paper eq. 8-10), full step;
    /// with a ball radius it is "FSL with bound constraints" (eq. 15 without the line search).
    Fsl,
    /// Stabilized TSL: TSL plus the line search of eq. 12.
    Stsl,
    /// Stabilized FSL: the ball-constrained LSP of eq. 15 plus the line search of eq. 13.
    Sfsl,
}

impl Algorithm {
    /// Every symmetric algorithm, in the paper's order.
    pub const ALL: [Algorithm; 4] = [Self::Tsl, Self::Fsl, Self::Stsl, Self::Sfsl];

    /// The names the command line takes (from [`Algorithm::as_str`]).
    pub const NAMES: [&'static str; 4] = [
        Self::ALL[0].as_str(),
        Self::ALL[1].as_str(),
        Self::ALL[2].as_str(),
        Self::ALL[3].as_str(),
    ];

    /// The algorithm with this command-line name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.as_str() == name)
    }

    /// The command-line name.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Tsl => "tsl",
            Self::Fsl => "fsl",
            Self::Stsl => "stsl",
            Self::Sfsl => "sfsl",
        }
    }

    fn linearization(&self) -> Linearization {
        match self {
            Self::Tsl | Self::Stsl => Linearization::PointToPoint,
            Self::Fsl | Self::Sfsl => Linearization::PointToPlane,
        }
    }

    /// The line search the algorithm uses by default.
    pub fn default_line_search(&self) -> LineSearch {
        match self {
            Self::Tsl | Self::Fsl => LineSearch::None,
            Self::Stsl => LineSearch::Wolfe,
            Self::Sfsl => LineSearch::Safeguard,
        }
    }
}

/// SFSL's ball radius when none is given, as a fraction of ρ, the root-mean-square distance of the
/// points from their centroid: a step moves the points by at most ρ/2 (RMS, to first order), a
/// rotation of at most half a radian (about 29°).
pub const DEFAULT_BALL_FRACTION: f64 = 0.5;

/// One symmetric update g^{k+1} = g^k exp(λ m̂), m ∈ 𝓜0 (paper Algorithm 2 steps 3-5).
#[derive(Debug, Clone)]
pub struct SymmetricUpdate {
    algorithm: Algorithm,
    m0: Vec<Twist<f64>>,
    ball_radius: Option<f64>,
    line_search: LineSearch,
    translations_only: bool,
    rank_tolerance: f64,
}

impl SymmetricUpdate {
    /// The update of `algorithm` over the span of `m0` (twists about the model origin, model
    /// frame), with the ball ‖m‖ ≤ `ball_radius` (a length); SFSL without a
    /// radius uses [`DEFAULT_BALL_FRACTION`]·ρ. The radius must be positive and finite (checked
    /// by [`crate::SymmetricOptions::validate`]).
    pub fn new(algorithm: Algorithm, m0: Vec<Twist<f64>>, ball_radius: Option<f64>) -> Self {
        let translations_only = m0.iter().all(|t| t.omega.norm() <= 1e-12 * t.v.norm());
        Self {
            algorithm,
            m0,
            ball_radius,
            line_search: algorithm.default_line_search(),
            translations_only,
            rank_tolerance: localize::DEFAULT_RANK_TOLERANCE,
        }
    }

    /// Replaces the line search (e.g. [`LineSearch::Exact`] to compare with published runs).
    pub fn with_line_search(mut self, line_search: LineSearch) -> Self {
        self.line_search = line_search;
        self
    }

    /// The algorithm.
    pub fn algorithm(&self) -> Algorithm {
        self.algorithm
    }

    /// The line search in use; [`LineSearch::None`] when 𝓜0 holds translations only, where
    /// e^{m̂} = I + m̂ exactly and the search is skipped (paper Remark 3).
    pub fn line_search(&self) -> LineSearch {
        if self.translations_only {
            LineSearch::None
        } else {
            self.line_search
        }
    }
}

impl UpdateStrategy for SymmetricUpdate {
    fn name(&self) -> &'static str {
        self.algorithm.as_str()
    }
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        state: &localize::IterState<'_>,
    ) -> localize::Result<Proposal> {
        let linearization = self.algorithm.linearization();
        // 𝓜0, or its part a DOF lock leaves free (the executor's subspace).
        let basis = state.subspace.unwrap_or(&self.m0);
        let system = ReducedSystem::new(c, basis, linearization);
        let radius = match (self.algorithm, self.ball_radius) {
            (_, Some(a)) => Some(a),
            (Algorithm::Sfsl, None) => Some(DEFAULT_BALL_FRACTION * system.scale()),
            _ => None,
        };
        let step = system.solve(radius, self.rank_tolerance);
        let along = match linearization {
            Linearization::PointToPoint => Along::PointToPoint,
            Linearization::PointToPlane => Along::PointToPlane,
        };
        let lambda = step_length(self.line_search(), c, &step.twist, along);
        Ok(Proposal::Pose(
            *c.pose * lie::SE3::exp(&step.twist.scale(lambda)),
        ))
    }
    fn subspace(&self) -> Option<&[Twist<f64>]> {
        Some(&self.m0)
    }
    fn handles_degeneracy(&self) -> bool {
        true
    }
    fn honours_subspace(&self) -> bool {
        true
    }
    /// STSL and SFSL (the safeguarded line search) need the executor's backtracking.
    fn acceptance(&self) -> Option<localize::Acceptance> {
        (self.line_search() == LineSearch::Safeguard).then_some(localize::Acceptance::Backtracking)
    }
}
