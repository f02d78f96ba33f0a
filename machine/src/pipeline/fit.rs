//! The localization of the touches: stylus compensation inside the one loop, gross-outlier
//! rejection, and the compensated surface points for reports.

use super::options::{SetupError, SetupOptions};
use homing::ModelHoming;
use lie::SE3;
use localize::{localize_warm, HongTan, LocalizeOptions, Measurement, Problem, Status};
use nalgebra::Vector3;
use surfaces::Model;

/// The compensated points y_i = c_i − r R n_i, n_i the contact normal at the foot point of
/// g⁻¹c_i on its face: the stylus center lies on the offset surface, g⁻¹c = x + r n(x), and the
/// foot point of g⁻¹c on the face is the contact point x (for r below the radii of curvature on
/// the side of the stylus). Both c and the result are in the machine frame; the normal is
/// rotated by R into it (the printed formula applies the model-frame normal directly). The
/// contact normal is the face's normal inside the face and, for a stylus touching an edge, the
/// direction from the edge point to the center ([`localize::problem::distance_gradient`]).
pub fn compensate(
    homing: &ModelHoming,
    centers: &[(Vector3<f64>, usize)],
    radius: f64,
    pose: &SE3<f64>,
) -> Result<Vec<Vector3<f64>>, SetupError> {
    if radius == 0.0 {
        return Ok(centers.iter().map(|(c, _)| *c).collect());
    }
    let q: Vec<Vector3<f64>> = centers
        .iter()
        .map(|(c, _)| pose.inverse_act_point(c))
        .collect();
    let faces: Vec<usize> = centers.iter().map(|(_, f)| *f).collect();
    let feet = homing
        .foot_points(&q, &faces, &[])
        .map_err(localize::Error::from)?;
    let l = homing.scale();
    Ok(centers
        .iter()
        .zip(&feet)
        .zip(&q)
        .map(|(((c, _), f), qi)| {
            c - pose
                .rotation()
                .act(&localize::problem::distance_gradient(f, qi, l))
                * radius
        })
        .collect())
}

/// A localization of the probed centers.
pub(super) struct Fit {
    pub(super) pose: SE3<f64>,
    pub(super) problem: Problem,
    pub(super) iterations: usize,
    pub(super) rounds: usize,
    pub(super) history: Vec<f64>,
    pub(super) rejected: usize,
    /// The touches the weighting stage rejected (ascending indices), before they are dropped.
    outliers: Vec<usize>,
    /// The foot points at `pose` (offsets applied), one per touch.
    pub(super) feet: Vec<homing::FootPoint>,
}

/// What a stage reports of its localization.
pub(crate) struct FitReport {
    pub(super) pose: SE3<f64>,
    pub(super) iterations: usize,
    pub(super) rounds: usize,
    pub(super) history: Vec<f64>,
    pub(super) rejected: usize,
}

impl Fit {
    pub(super) fn report(&self) -> FitReport {
        FitReport {
            pose: self.pose,
            iterations: self.iterations,
            rounds: self.rounds,
            history: self.history.clone(),
            rejected: self.rejected,
        }
    }
}

/// A touch is a gross outlier beyond this many robust standard deviations (1.4826·median |d|).
/// Probe noise beyond 5σ has probability 6e-7 per point; a touch of the wrong face near an edge
/// may lie only 5-6σ off, which the earlier factor 8 let through (bracket, seed 5: 0.012 mm at
/// σ = 0.002 biased the pose by 0.008 mm).
const OUTLIER_FACTOR: f64 = 5.0;

/// The fewest touches a rejection may leave (fewer: no touch is rejected).
const MIN_KEPT: usize = 7;

/// Touches with their planned faces (machine frame stylus centers).
pub(super) type Touches = Vec<(Vector3<f64>, usize)>;

/// The signed distances of the fit's points at its pose.
pub(super) fn fit_residuals(fit: &Fit) -> Vec<f64> {
    fit.feet.iter().map(|f| f.signed_distance).collect()
}

/// Warm starts for `n` touches whose first `fit.feet.len()` are those of `fit` (in order):
/// their last foot-point parameters, none for the touches added since.
fn warm_starts(fit: Option<&Fit>, n: usize) -> Vec<Option<(f64, f64)>> {
    let mut w: Vec<Option<(f64, f64)>> = fit
        .map(|f| f.feet.iter().map(|x| Some((x.u, x.v))).collect())
        .unwrap_or_default();
    w.truncate(n);
    w.resize(n, None);
    w
}

/// The gross-outlier rejection of the touches, as the executor's weighting stage: a touch whose
/// residual is beyond 5 max(1.4826·median |d|, 10⁻⁶ L) at a level's converged pose gets weight
/// 0 for the next level (a probe that touched another face than planned, e.g. near an edge),
/// and comes back when a later level finds it within the bound.
fn rejection(l: f64) -> localize::Weighting {
    localize::Weighting::new(None)
        .with_reject(OUTLIER_FACTOR)
        .with_min_scale(1e-6 * l)
}

/// Localization with the compensation inside the loop and gross-outlier rejection, in one run
/// of the executor; the rejected touches are then dropped from `centers` (and from the fit's
/// problem, on which the reliability bounds are formed). When the rejection would leave fewer
/// than 7 touches, none is rejected.
pub(super) fn localize_robust(
    model: &Model,
    homing: &ModelHoming,
    centers: &mut Touches,
    radius: f64,
    start: &SE3<f64>,
    previous: Option<&Fit>,
    options: &SetupOptions,
) -> Result<Fit, SetupError> {
    let warm = warm_starts(previous, centers.len());
    let weighting = (centers.len() > MIN_KEPT).then(|| rejection(model.size()));
    let fit = localize_compensated(
        model, homing, centers, radius, start, &warm, weighting, options,
    );
    let fit = match fit {
        Err(SetupError::Localize(localize::Error::TooFewKept { .. })) => {
            localize_compensated(model, homing, centers, radius, start, &warm, None, options)?
        }
        other => other?,
    };
    if fit.outliers.is_empty() {
        return Ok(fit);
    }
    if centers.len() - fit.outliers.len() < MIN_KEPT {
        return localize_compensated(model, homing, centers, radius, start, &warm, None, options);
    }
    let mut i = 0;
    let outliers = &fit.outliers;
    centers.retain(|_| {
        i += 1;
        outliers.binary_search(&(i - 1)).is_err()
    });
    let r = if options.compensate { radius } else { 0.0 };
    let problem = Problem::with_homing(
        model.clone(),
        homing.clone(),
        &measurements(model, centers, r),
    )?;
    let feet = fit
        .feet
        .iter()
        .enumerate()
        .filter(|(k, _)| outliers.binary_search(k).is_err())
        .map(|(_, f)| *f)
        .collect();
    Ok(Fit {
        problem,
        feet,
        rejected: outliers.len(),
        outliers: Vec::new(),
        ..fit
    })
}

/// The measurements of stylus centers at offset r from their planned faces.
fn measurements(model: &Model, centers: &[(Vector3<f64>, usize)], r: f64) -> Vec<Measurement> {
    let ids: Vec<&str> = model.faces().iter().map(|f| f.id()).collect();
    centers
        .iter()
        .map(|(c, f)| Measurement::new(*c, ids[*f]).with_offset(r))
        .collect()
}

/// Localization of the stylus centers with the stylus-radius compensation inside the one loop:
/// each center is a measurement at offset r from its face (target x + r n, residual d − r), which
/// reaches the fixed point of the iteration of thesis §6.4.2 (compensate at the current pose,
/// localize, repeat): at every pose the compensated point c − rRn lies on the normal line of
/// the same foot point, so both objectives and their gradients agree there. A run that diverges
/// is an error, never a pose.
#[allow(clippy::too_many_arguments)]
fn localize_compensated(
    model: &Model,
    homing: &ModelHoming,
    centers: &[(Vector3<f64>, usize)],
    radius: f64,
    start: &SE3<f64>,
    warm: &[Option<(f64, f64)>],
    weighting: Option<localize::Weighting>,
    options: &SetupOptions,
) -> Result<Fit, SetupError> {
    let r = if options.compensate { radius } else { 0.0 };
    let problem = Problem::with_homing(
        model.clone(),
        homing.clone(),
        &measurements(model, centers, r),
    )?;
    let mut local = LocalizeOptions::new().with_max_iterations(200);
    if let Some(w) = weighting {
        local = local.with_weighting(w);
    }
    let res = localize_warm(&problem, &mut HongTan, start, warm, &local, None)?;
    if res.status == Status::Diverged {
        return Err(SetupError::Diverged {
            points: centers.len(),
            iterations: res.iterations,
        });
    }
    Ok(Fit {
        pose: res.pose,
        problem,
        iterations: res.iterations,
        rounds: res.scale_path.len().max(1),
        history: res.objective_history,
        rejected: 0,
        outliers: res.outliers,
        feet: res.foot_points,
    })
}
