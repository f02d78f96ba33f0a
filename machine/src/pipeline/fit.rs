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

/// Drops the touches whose residual at the fitted pose is a gross outlier (a probe that touched
/// another face than planned, e.g. near an edge): |d| > 5 max(1.4826·median |d|, 1e-6·L). Returns
/// how many were dropped (none when too few would be left).
fn reject_outliers(centers: &mut Touches, residuals: &[f64], l: f64) -> usize {
    let a: Vec<f64> = residuals.iter().map(|r| r.abs()).collect();
    let sigma = (1.4826 * localize::robust::median(&a)).max(1e-6 * l);
    let keep: Vec<bool> = residuals
        .iter()
        .map(|r| r.abs() <= OUTLIER_FACTOR * sigma)
        .collect();
    let dropped = keep.iter().filter(|k| !**k).count();
    if dropped == 0 || centers.len() - dropped < 7 {
        return 0;
    }
    let mut i = 0;
    centers.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    dropped
}

/// Localization with the compensation iteration and gross-outlier rejection (up to three times).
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
    let mut fit = localize_compensated(model, homing, centers, radius, start, &warm, options)?;
    for _ in 0..3 {
        let res = fit_residuals(&fit);
        let dropped = reject_outliers(centers, &res, model.size());
        if dropped == 0 {
            break;
        }
        let next = localize_compensated(model, homing, centers, radius, &fit.pose, &[], options)?;
        let mut history = std::mem::take(&mut fit.history);
        history.extend(next.history.iter().copied());
        fit = Fit {
            iterations: fit.iterations + next.iterations,
            rounds: fit.rounds + next.rounds,
            rejected: fit.rejected + dropped,
            history,
            ..next
        };
    }
    Ok(fit)
}

/// Localization of the stylus centers with the stylus-radius compensation inside the one loop:
/// each center is a measurement at offset r from its face (target x + r n, residual d − r), which
/// reaches the fixed point of the iteration of thesis §6.4.2 (compensate at the current pose,
/// localize, repeat): at every pose the compensated point c − rRn lies on the normal line of
/// the same foot point, so both objectives and their gradients agree there. A run that diverges
/// is an error, never a pose.
fn localize_compensated(
    model: &Model,
    homing: &ModelHoming,
    centers: &[(Vector3<f64>, usize)],
    radius: f64,
    start: &SE3<f64>,
    warm: &[Option<(f64, f64)>],
    options: &SetupOptions,
) -> Result<Fit, SetupError> {
    let r = if options.compensate { radius } else { 0.0 };
    let ids: Vec<&str> = model.faces().iter().map(|f| f.id()).collect();
    let m: Vec<Measurement> = centers
        .iter()
        .map(|(c, f)| Measurement::new(*c, ids[*f]).with_offset(r))
        .collect();
    let problem = Problem::with_homing(model.clone(), homing.clone(), &m)?;
    let local = LocalizeOptions::new().with_max_iterations(200);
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
        rounds: 1,
        history: res.objective_history,
        rejected: 0,
        feet: res.foot_points,
    })
}
