//! Minimum-zone (minimax) fits by the engine: [`minimum_zone`], [`minimum_zone_with`].

use crate::engine::{slp, SlpOptions};
use crate::error::Result;
use crate::strategies::MinimumZone;
use lie::{CosetSpace, Subalgebra, SE3};
use localize::Problem;
use surfaces::Role;

/// A minimum-zone fit.
#[derive(Debug, Clone)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MinimumZoneFit {
    /// The pose of the fit.
    pub pose: SE3<f64>,
    /// Per finished face with points (model face order): (face index, min, max signed deviation,
    /// the profile zone 2·max |d|).
    pub faces: Vec<(usize, f64, f64, f64)>,
    /// Σ w_j t_j at the fit (t_j the half-widths).
    pub objective: f64,
    /// Engine iterations.
    pub iterations: usize,
    /// How the engine run ended.
    pub status: localize::Status,
    /// Subproblems clarabel solved only at reduced accuracy.
    pub almost_solved: usize,
}

/// The minimum-zone (Chebyshev) fit of the problem's points on its finished faces, over the
/// motions the faces determine (the complement 𝓜0 of 𝒢0), starting from `start` (e.g. the
/// least-squares fit): minimize Σ_j w_j t_j with −t_j ≤ d_ji ≤ t_j (thesis SMZL, Algorithm 10),
/// w_j = 1 for every face.
pub fn minimum_zone(
    problem: &Problem,
    start: &SE3<f64>,
    g0: &Subalgebra<f64>,
) -> Result<MinimumZoneFit> {
    minimum_zone_with(problem, start, g0, &SlpOptions::default())
}

/// [`minimum_zone`] with the engine's options (an iteration limit, trust radii).
pub fn minimum_zone_with(
    problem: &Problem,
    start: &SE3<f64>,
    g0: &Subalgebra<f64>,
    options: &SlpOptions,
) -> Result<MinimumZoneFit> {
    let faces = problem.model().faces();
    let mut group_of_face = vec![None; faces.len()];
    let mut groups = 0;
    for (i, f) in faces.iter().enumerate() {
        if f.role() == Role::Finished && problem.faces().contains(&i) {
            group_of_face[i] = Some(groups);
            groups += 1;
        }
    }
    let strategy = MinimumZone {
        group_of_face: group_of_face.clone(),
        weights: vec![1.0; groups],
    };
    let near = start.inverse_act_point(&problem.centroid());
    let m0 = CosetSpace::reductive(g0.clone(), &near).m0().basis();
    let r = slp(problem, &m0, &strategy, start, options)?;
    let mut out = Vec::new();
    for (i, g) in group_of_face.iter().enumerate() {
        if g.is_none() {
            continue;
        }
        let d: Vec<f64> = r
            .residuals
            .iter()
            .zip(problem.faces())
            .filter(|(_, f)| **f == i)
            .map(|(d, _)| *d)
            .collect();
        let min = d.iter().copied().fold(f64::INFINITY, f64::min);
        let max = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        out.push((i, min, max, 2.0 * min.abs().max(max.abs())));
    }
    Ok(MinimumZoneFit {
        pose: r.pose,
        objective: r.merit_history.last().copied().unwrap_or(f64::NAN),
        faces: out,
        iterations: r.iterations,
        status: r.status,
        almost_solved: r.almost_solved,
    })
}
