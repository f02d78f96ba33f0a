//! Least-squares tolerance zones of the finished faces after localization (thesis §4.5, the LS
//! columns of Tables 4.6-4.9), and tolerance-weighted localization.

use crate::error::Result;
use lie::SE3;
use localize::{Measurement, Problem};
use surfaces::Role;

/// The deviations of one finished face's points from its nominal surface.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FaceZone {
    /// The face id.
    pub id: String,
    /// The number of points on it.
    pub points: usize,
    /// The smallest signed deviation (negative: inside the material).
    pub min: f64,
    /// The largest signed deviation.
    pub max: f64,
    /// The mean signed deviation.
    pub mean: f64,
    /// The root mean square of the signed deviations.
    pub rms: f64,
    /// The form zone, max − min: the width of the thinnest band parallel to the nominal surface,
    /// offset freely, that holds the points (for the least-squares pose).
    pub form_zone: f64,
    /// The profile zone, 2·max |d|: the width of the band centered on the nominal surface that
    /// holds the points (ISO 1101 profile of a surface, least-squares pose).
    pub profile_zone: f64,
    /// The face's profile tolerance, if the model gives one.
    pub tolerance: Option<f64>,
    /// Whether the profile zone is within the tolerance (None without a tolerance).
    pub within_tolerance: Option<bool>,
}

/// The zones of every finished face that carries points, in the model's face order, for the
/// points placed by `pose` (the signed distances of g⁻¹y_i to their faces).
///
/// For a symmetric problem (G0 ≠ {I}) the deviations are taken from the untrimmed symmetric
/// faces: the pose is then a coset representative, arbitrary along G0, and a trim box would
/// measure the distance to a patch's edge instead of to its surface.
pub fn tolerance_zones(problem: &Problem, pose: &SE3<f64>) -> Result<Vec<FaceZone>> {
    let problem = &*problem.for_coset_poses()?;
    let (_, feet) = problem.feet_at(pose)?;
    let mut out = Vec::new();
    for (index, face) in problem.model().faces().iter().enumerate() {
        if face.role() != Role::Finished {
            continue;
        }
        let d: Vec<f64> = problem
            .faces()
            .iter()
            .zip(&feet)
            .filter(|(f, _)| **f == index)
            .map(|(_, foot)| foot.signed_distance)
            .collect();
        if d.is_empty() {
            continue;
        }
        out.push(face_zone(face, &d));
    }
    Ok(out)
}

/// The zone of face `face` from the signed deviations `d` of its points (at least one): min,
/// max, mean, rms, the form zone max − min, the profile zone 2·max |d| and, when the face has a
/// profile tolerance, whether the profile zone is within it. The one place a face's zone is
/// formed ([`tolerance_zones`], `cas deviations`).
pub fn face_zone(face: &surfaces::Face, d: &[f64]) -> FaceZone {
    let n = d.len().max(1) as f64;
    let min = d.iter().copied().fold(f64::INFINITY, f64::min);
    let max = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let profile_zone = 2.0 * min.abs().max(max.abs());
    let tolerance = face.tolerance();
    FaceZone {
        id: face.id().to_string(),
        points: d.len(),
        min,
        max,
        mean: d.iter().sum::<f64>() / n,
        rms: (d.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        form_zone: max - min,
        profile_zone,
        tolerance,
        within_tolerance: tolerance.map(|t| profile_zone <= t),
    }
}

/// The problem with each point weighted by its face's tolerance, w = (t_min / t_face)², t_min the
/// smallest tolerance among the measured faces (faces without a tolerance count as t_min): a
/// face held to a tight tolerance pulls the fit harder, as the weighted best fits of CMM
/// software do. The weights multiply the points' own weights.
pub fn tolerance_weighted(problem: &Problem) -> Result<Problem> {
    let faces = problem.model().faces();
    let t_min = problem
        .faces()
        .iter()
        .filter_map(|f| faces[*f].tolerance())
        .fold(f64::INFINITY, f64::min);
    let measurements: Vec<Measurement> = problem
        .measurements()
        .into_iter()
        .zip(problem.faces())
        .map(|(mut m, f)| {
            if t_min.is_finite() {
                let t = faces[*f].tolerance().unwrap_or(t_min);
                m.weight *= (t_min / t).powi(2);
            }
            m
        })
        .collect();
    Ok(Problem::new(problem.model().clone(), &measurements)?)
}

/// The minimum-zone (minimax, ISO 1101 Chebyshev) zones of the finished faces: the fit of
/// `envelope`'s SMZL over the motions the faces determine (started from `start`, e.g. the
/// least-squares pose), then the same per-face figures as [`tolerance_zones`] at that fit. The
/// profile zones are never wider in sum than the least-squares ones at the least-squares pose
/// (the minimax fit minimizes their sum).
pub fn minimum_zones(problem: &Problem, start: &SE3<f64>) -> Result<(SE3<f64>, Vec<FaceZone>)> {
    let (fit, zones) = minimum_zone_fit(problem, start, &envelope::engine::SlpOptions::default())?;
    Ok((fit.pose, zones))
}

/// [`minimum_zones`] with the engine's options, and the engine's fit itself (its status and
/// iterations: a fit that did not converge leaves the zones an upper bound, not the minimum).
pub fn minimum_zone_fit(
    problem: &Problem,
    start: &SE3<f64>,
    options: &envelope::engine::SlpOptions,
) -> Result<(envelope::zones::MinimumZoneFit, Vec<FaceZone>)> {
    let problem = &*problem.for_coset_poses()?;
    let fit = envelope::zones::minimum_zone_with(problem, start, problem.symmetry(), options)?;
    let zones = tolerance_zones(problem, &fit.pose)?;
    Ok((fit, zones))
}
