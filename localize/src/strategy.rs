//! The [`UpdateStrategy`] trait: what one iteration of the executor does (Step 1(b) of thesis
//! Algorithm 1, generalized), after argmin's `Solver`.
//!
//! A strategy keeps state between iterations (`&mut self`: a trust radius, robust weights, the
//! variables of its last subproblem), sees the [`Correspondences`] of the current pose and
//! proposes the next pose. It does not know how foot points are computed, how progress is
//! reported or when the loop stops: the executor ([`crate::localize`]) owns acceptance
//! ([`crate::Acceptance`]), stopping, observers, degeneracy and the termination reason, and
//! tells the strategy what became of its proposal ([`Feedback`]).

use crate::error::Result;
use crate::result::Status;
use homing::FootPoint;
use lie::SE3;
use nalgebra::Vector3;

/// What a strategy sees at iteration k: the current pose g^{k−1}, the measured points in the
/// machine frame y_i, the same points in the model frame y_i^{k−1} = (g^{k−1})⁻¹ y_i, their home
/// surface points x_i^k with outward normals n_i^k, where each foot point landed (face,
/// parameters, interior, edge or corner), and the weights.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Correspondences<'a> {
    /// g^{k−1}.
    pub pose: &'a SE3<f64>,
    /// y_i (machine frame).
    pub measured: &'a [Vector3<f64>],
    /// y_i^{k−1} = (g^{k−1})⁻¹ y_i (model frame).
    pub transformed: &'a [Vector3<f64>],
    /// x_i^k (model frame).
    pub feet: &'a [Vector3<f64>],
    /// n_i^k (model frame, unit, outward).
    pub normals: &'a [Vector3<f64>],
    /// The whole foot-point query results: parameters (u, v), signed distance, where the foot
    /// landed ([`homing::Location`]: interior, edge, corner) and whether it is unique.
    pub foot_points: &'a [FootPoint],
    /// The index (into the model's faces) of each point's home face.
    pub faces: &'a [usize],
    /// w_i.
    pub weights: &'a [f64],
    /// The characteristic length L.
    pub length_scale: f64,
}

impl<'a> Correspondences<'a> {
    /// Correspondences from their parts; all slices have one entry per point (the executor
    /// builds them; this constructor is for strategies tested on their own).
    ///
    /// # Panics
    /// When the slices have different lengths (a programming error, not an input error).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pose: &'a SE3<f64>,
        measured: &'a [Vector3<f64>],
        transformed: &'a [Vector3<f64>],
        feet: &'a [Vector3<f64>],
        normals: &'a [Vector3<f64>],
        foot_points: &'a [FootPoint],
        faces: &'a [usize],
        weights: &'a [f64],
        length_scale: f64,
    ) -> Self {
        let n = measured.len();
        assert!(
            [
                transformed.len(),
                feet.len(),
                normals.len(),
                foot_points.len(),
                faces.len(),
                weights.len()
            ]
            .iter()
            .all(|&k| k == n),
            "Correspondences::new: every slice needs one entry per point"
        );
        Self {
            pose,
            measured,
            transformed,
            feet,
            normals,
            foot_points,
            faces,
            weights,
            length_scale,
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.measured.len()
    }

    /// True without points (never inside the executor).
    pub fn is_empty(&self) -> bool {
        self.measured.is_empty()
    }

    /// The point-to-plane view of each correspondence: (y_i^{k−1}, x_i, n_i, w_i), the
    /// transformed point, its foot point, the normal there and the weight.
    pub fn planes(
        &self,
    ) -> impl Iterator<Item = (&'a Vector3<f64>, &'a Vector3<f64>, &'a Vector3<f64>, f64)> + '_
    {
        self.transformed
            .iter()
            .zip(self.feet)
            .zip(self.normals)
            .zip(self.weights)
            .map(|(((y, x), n), w)| (y, x, n, *w))
    }

    /// Σ w_i.
    pub fn total_weight(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// The weighted centroid of a set of points (one per measurement).
    pub fn centroid(&self, pts: &[Vector3<f64>]) -> Vector3<f64> {
        pts.iter()
            .zip(self.weights)
            .fold(Vector3::zeros(), |a, (p, w)| a + p * *w)
            / self.total_weight()
    }

    /// The signed distances d_i of y_i^{k−1} to their faces (positive outside the material).
    pub fn signed_distances(&self) -> impl Iterator<Item = f64> + '_ {
        self.foot_points.iter().map(|f| f.signed_distance)
    }

    /// E = Σ w_i d_i², the least-squares objective (thesis eq. 2.7 at the foot points).
    pub fn objective(&self) -> f64 {
        self.foot_points
            .iter()
            .zip(self.weights)
            .map(|(f, w)| w * f.signed_distance * f.signed_distance)
            .sum()
    }
}

/// What a strategy proposes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Proposal {
    /// The new pose g^k.
    Pose(SE3<f64>),
    /// A step of a model-based strategy (sequential convex programming): the new pose and the
    /// decrease of the merit its model predicts. Under [`crate::Acceptance::TrustRegion`] a
    /// rejected step whose predicted decrease is at the level of rounding ends the run as
    /// converged ([`crate::ConvergedBy::Stationary`]).
    Step {
        /// The trial pose.
        pose: SE3<f64>,
        /// The decrease of the merit the strategy's model predicts (≥ 0).
        predicted_decrease: f64,
    },
    /// The strategy's own system is singular for these points (e.g. Menq's (YYᵀ)⁻¹ for coplanar
    /// points): the executor then takes its minimum-norm point-to-plane step instead.
    Singular,
}

impl Proposal {
    /// The proposed pose, if any.
    pub fn pose(&self) -> Option<&SE3<f64>> {
        match self {
            Proposal::Pose(g) | Proposal::Step { pose: g, .. } => Some(g),
            Proposal::Singular => None,
        }
    }
}

/// What became of a proposal, told to the strategy before the next iteration (after Ceres'
/// `TrustRegionStrategy::StepAccepted`/`StepRejected`: the model's quality ρ comes with it).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Feedback {
    /// Whether the proposal (or a part of it when the executor backtracked, or its
    /// second-order correction) became the new pose; otherwise the pose stays.
    pub accepted: bool,
    /// The backtracking factor t ∈ (0, 1] of the accepted step (0 when rejected).
    pub factor: f64,
    /// The merit at the trial pose.
    pub trial_merit: f64,
    /// The merit's actual decrease, current − trial (negative when the trial raised it).
    pub actual_decrease: f64,
    /// The decrease the strategy's model predicted ([`Proposal::Step`]), if it gave one.
    pub predicted_decrease: Option<f64>,
    /// ρ = actual / predicted decrease, when a positive prediction was given.
    pub ratio: Option<f64>,
}

impl Feedback {
    /// An accepted proposal, with the backtracking factor, the merits and the prediction.
    pub(crate) fn new(
        accepted: bool,
        factor: f64,
        merit: f64,
        trial_merit: f64,
        predicted_decrease: Option<f64>,
    ) -> Self {
        let actual = merit - trial_merit;
        Self {
            accepted,
            factor: if accepted { factor } else { 0.0 },
            trial_merit,
            actual_decrease: actual,
            predicted_decrease,
            ratio: predicted_decrease
                .filter(|p| *p > 0.0 && p.is_finite())
                .map(|p| actual / p),
        }
    }
}

/// What the executor knows when it asks for a proposal (after argmin's `IterState`).
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct IterState<'a> {
    /// The iteration k (1-based).
    pub k: usize,
    /// The merit at the current pose.
    pub merit: f64,
    /// The merit at the previous accepted pose (none at the first iteration).
    pub previous_merit: Option<f64>,
    /// The relative singular-value threshold of undetermined motions.
    pub rank_tolerance: f64,
    /// The characteristic length L.
    pub length_scale: f64,
    /// Time since the start of the run.
    pub elapsed: std::time::Duration,
    /// The motions the pose may take now (body twists, model frame): the strategy's own
    /// subspace and a DOF lock together ([`crate::LocalizeOptions::lock`]); `None` for all of
    /// se(3). A strategy that honours it ([`UpdateStrategy::honours_subspace`]) solves in it;
    /// for the others the executor takes its point-to-plane step in it.
    pub subspace: Option<&'a [lie::Twist<f64>]>,
}

impl<'a> IterState<'a> {
    /// The state of a first iteration at the correspondences `c` (merit E = Σ w d², no previous
    /// merit, the default rank tolerance, all of se(3)): for strategies tested on their own.
    pub fn first(c: &Correspondences<'_>) -> Self {
        Self {
            k: 1,
            merit: c.objective(),
            previous_merit: None,
            rank_tolerance: crate::options::DEFAULT_RANK_TOLERANCE,
            length_scale: c.length_scale,
            elapsed: std::time::Duration::ZERO,
            subspace: None,
        }
    }

    /// The same state with the motions restricted to the span of `subspace`.
    pub fn with_subspace(self, subspace: &'a [lie::Twist<f64>]) -> Self {
        Self {
            subspace: Some(subspace),
            ..self
        }
    }
}

/// What the executor may assume of a strategy's merit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum MeritKind {
    /// A non-negative sum of squares such as E = Σ w d² (the default): the objective floor δ2,
    /// the relative test 1 − E_k/E_{k−1} < δ1 and the divergence factor apply to it.
    #[default]
    SumOfSquares,
    /// Any real value (a zone width, minus a clearance, an exact penalty): the executor only
    /// compares it; the relative test becomes 0 ≤ E_{k−1} − E_k ≤ δ1·(1 + |E_k|), and the floor
    /// and divergence factor are not applied (a run still diverges when a value becomes
    /// non-finite or the points are carried away).
    General,
}

/// One iteration of the executor: a strategy (thesis Algorithm 1 Step 1(b); the symmetric
/// updates of `symmetric`; the sequential convex programs of `envelope`).
pub trait UpdateStrategy: Send + Sync + core::fmt::Debug {
    /// The algorithm's name as the command line spells it.
    fn name(&self) -> &'static str;

    /// Called once at the start of a run with the correspondences of the initial pose, to reset
    /// state kept from an earlier run and to prepare (a step basis, a trust radius). Default:
    /// nothing.
    fn init(&mut self, _c: &Correspondences<'_>) -> Result<()> {
        Ok(())
    }

    /// The next pose from the correspondences of the current one, and what the executor knows
    /// of the run so far.
    fn propose(&mut self, c: &Correspondences<'_>, state: &IterState<'_>) -> Result<Proposal>;

    /// The acceptance rule the strategy needs (a trust-region method's own, a line search's
    /// backtracking), overriding [`crate::LocalizeOptions::acceptance`]; `None` (the default)
    /// takes the options'.
    fn acceptance(&self) -> Option<crate::Acceptance> {
        None
    }

    /// The strategy's own state for observers (a trust radius, a damping λ), by name. Default:
    /// none.
    fn state(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// True when the strategy solves inside [`IterState::subspace`] itself (a DOF lock, or its
    /// own subspace); otherwise the executor replaces its proposal under a lock by the
    /// minimum-norm point-to-plane step in the subspace. Default false.
    fn honours_subspace(&self) -> bool {
        false
    }

    /// The merit the executor compares for acceptance and records in the history. Default: the
    /// least-squares objective E = Σ w d² ([`Correspondences::objective`]).
    fn merit(&self, c: &Correspondences<'_>) -> f64 {
        c.objective()
    }

    /// What the executor may assume of [`UpdateStrategy::merit`]. Default
    /// [`MeritKind::SumOfSquares`].
    fn merit_kind(&self) -> MeritKind {
        MeritKind::SumOfSquares
    }

    /// A second-order correction of a trial that did not lower the merit, from the
    /// correspondences at the trial (a step back onto constraints that curve away from their
    /// linearization: the Maratos effect). Used by [`crate::Acceptance::TrustRegion`].
    /// Default: none.
    fn correct(&mut self, _trial: &Correspondences<'_>) -> Result<Option<SE3<f64>>> {
        Ok(None)
    }

    /// What became of the last proposal. Default: nothing.
    fn feedback(&mut self, _outcome: Feedback) {}

    /// A termination decided by the strategy's own state, asked before every iteration (e.g.
    /// a trust region that collapsed: [`Status::NoDescent`]). Default: none.
    fn terminate(&self) -> Option<Status> {
        None
    }

    /// The subspace of twists (model frame) the strategy moves in, when it is restricted (2.5D
    /// localization moves only in the plane of the machine table); `None` for all of se(3). The
    /// executor then tests degeneracy, and takes its fallback steps, inside this subspace.
    fn subspace(&self) -> Option<&[lie::Twist<f64>]> {
        None
    }

    /// True when the update itself takes a minimum-norm step on rank-deficient data (leaving the
    /// undetermined motions alone), so that the executor need not replace it by its
    /// point-to-plane fallback while the points are degenerate. Default false.
    fn handles_degeneracy(&self) -> bool {
        false
    }
}
