//! The [`UpdateStrategy`] trait: one transform update with the foot points fixed (Step 1(b) of
//! thesis Algorithm 1). A strategy does not know how foot points are computed, how progress is
//! reported or when the loop stops.

use lie::SE3;
use nalgebra::Vector3;

/// What a strategy sees at iteration k: the current pose g^{k−1}, the measured points in the
/// machine frame y_i, the same points in the model frame y_i^{k−1} = (g^{k−1})⁻¹ y_i, their home
/// surface points x_i^k with outward normals n_i^k, and the weights.
#[derive(Debug, Clone, Copy)]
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
    /// w_i.
    pub weights: &'a [f64],
    /// The characteristic length L.
    pub length_scale: f64,
}

impl Correspondences<'_> {
    /// Σ w_i.
    pub fn total_weight(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// The weighted centroid of a set of points.
    pub fn centroid(&self, pts: &[Vector3<f64>]) -> Vector3<f64> {
        pts.iter()
            .zip(self.weights)
            .fold(Vector3::zeros(), |a, (p, w)| a + p * *w)
            / self.total_weight()
    }
}

/// The outcome of an update.
#[derive(Debug, Clone, PartialEq)]
pub enum Update {
    /// The new pose g^k.
    Pose(SE3<f64>),
    /// The strategy's own system is singular for these points (e.g. Menq's (YYᵀ)⁻¹ for coplanar
    /// points): the driver then falls back to the minimum-norm point-to-plane step.
    Singular,
}

/// Which objective a strategy minimizes with the foot points fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// Σ w‖g⁻¹y − x‖² (thesis eq. 2.7): Variational, Tangent, ICP, Menq.
    PointToPoint,
    /// Σ w⟨g⁻¹y − x, n⟩² (thesis eq. 2.28): Hong-Tan.
    PointToPlane,
}

/// One transform update of the alternating driver.
pub trait UpdateStrategy: Send + Sync + core::fmt::Debug {
    /// The algorithm's name as the command line spells it.
    fn name(&self) -> &'static str;
    /// The objective it minimizes.
    fn objective(&self) -> Objective;
    /// g^k from the correspondences.
    fn update(&self, c: &Correspondences<'_>) -> Update;
    /// The subspace of twists (model frame) the strategy moves in, when it is restricted (2.5D
    /// localization moves only in the plane of the machine table); `None` for all of se(3). The
    /// driver then tests degeneracy, and takes its fallback steps, inside this subspace.
    fn subspace(&self) -> Option<&[lie::Twist<f64>]> {
        None
    }
    /// True when the update itself takes a minimum-norm step on rank-deficient data (leaving the
    /// undetermined motions alone), so that the driver need not replace it by its point-to-plane
    /// fallback while the points are degenerate. Default false.
    fn handles_degeneracy(&self) -> bool {
        false
    }
}
