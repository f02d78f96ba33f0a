//! Global localization (thesis §2.7, Algorithm 7, Table 2.1).
//!
//! The alternating driver converges from orientation errors up to about 45° (Hong-Tan) or 30°
//! (the least-squares updates). To localize a part clamped in any orientation, the driver is
//! started from the 16 orientations of thesis Table 2.1 (yaw α ∈ {±45°, ±135°}, pitch β = 45°,
//! roll γ ∈ {±45°, ±135°}), then from a deterministic, uniform cover of SO(3) (a super-Fibonacci
//! spiral of unit quaternions), each with the translation that matches the centroids
//! (p0 = ȳ − R0 x̄, Remark 2(i)). A result is *accepted* when its residual rms is at most
//! `acceptance_rms` (the global acceptance criterion, e.g. three times the probing noise); the
//! search then stops early. A start that converges to an unacceptable local minimum is perturbed
//! by rotations of `perturbation_angle` about the model axes and restarted (Algorithm 7, step
//! 1(d)). Without an acceptance threshold every start runs and the best objective wins.

use crate::driver::localize;
use crate::error::Result;
use crate::options::LocalizeOptions;
use crate::problem::{face_center, Problem};
use crate::result::LocalizeResult;
use crate::strategy::UpdateStrategy;
use lie::{SE3, SO3};
use nalgebra::Vector3;

/// Options of [`global_localize`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct GlobalOptions {
    /// Options of each local run.
    pub local: LocalizeOptions,
    /// Accept (and stop at) the first result whose residual rms is at most this; `None` runs
    /// every start and keeps the best.
    pub acceptance_rms: Option<f64>,
    /// Orientations of the SO(3) cover tried after Table 2.1 (default 400: every orientation
    /// is then within 30° of one of them, inside the basin of the local updates).
    pub cover: usize,
    /// Perturbed restarts per start that ends above the acceptance threshold (default 3).
    pub perturbations: usize,
    /// The angle of those perturbations (default 20°, radians).
    pub perturbation_angle: f64,
}

impl GlobalOptions {
    /// The defaults, as the start of a builder chain.
    pub fn new() -> Self {
        Self::default()
    }
    /// With these options of each local run.
    pub fn with_local(mut self, local: LocalizeOptions) -> Self {
        self.local = local;
        self
    }
    /// Accept the first result whose residual rms is at most `rms`.
    pub fn with_acceptance_rms(mut self, rms: f64) -> Self {
        self.acceptance_rms = Some(rms);
        self
    }
    /// With this many orientations of the SO(3) cover.
    pub fn with_cover(mut self, n: usize) -> Self {
        self.cover = n;
        self
    }
    /// With this many perturbed restarts of the given angle (radians).
    pub fn with_perturbations(mut self, n: usize, angle: f64) -> Self {
        self.perturbations = n;
        self.perturbation_angle = angle;
        self
    }
}

impl Default for GlobalOptions {
    fn default() -> Self {
        Self {
            local: LocalizeOptions::new().with_max_iterations(100),
            acceptance_rms: None,
            cover: 400,
            perturbations: 3,
            perturbation_angle: 20f64.to_radians(),
        }
    }
}

/// Which start won.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Start {
    /// Row-major index 0..16 into thesis Table 2.1.
    Table(usize),
    /// Index into the SO(3) cover.
    Cover(usize),
    /// A perturbed restart: (the start it came from, perturbation index).
    Perturbed(usize, usize),
}

/// The result of [`global_localize`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GlobalResult {
    /// The best (or first accepted) local result.
    pub best: LocalizeResult,
    /// Which start produced it.
    pub start: Start,
    /// How many local runs were made.
    pub tried: usize,
    /// True when `best` met the acceptance criterion.
    pub accepted: bool,
}

/// The 16 initial orientations of thesis Table 2.1 as (yaw, pitch, roll) in degrees.
pub fn table_2_1() -> [(f64, f64, f64); 16] {
    let mut out = [(0.0, 0.0, 0.0); 16];
    let mut k = 0;
    for a in [45.0, 135.0, -45.0, -135.0] {
        for g in [45.0, 135.0, -45.0, -135.0] {
            out[k] = (a, 45.0, g);
            k += 1;
        }
    }
    out
}

/// `n` rotations covering SO(3) uniformly: the super-Fibonacci spiral of unit quaternions
/// (Alexa 2022), deterministic and without clustering.
pub fn so3_cover(n: usize) -> Vec<SO3<f64>> {
    let phi = 2f64.sqrt();
    let psi = 1.533_751_168_755_204_3;
    (0..n)
        .map(|i| {
            let s = i as f64 + 0.5;
            let r = (s / n as f64).sqrt();
            let big = (1.0 - s / n as f64).sqrt();
            let a = core::f64::consts::TAU * s / phi;
            let b = core::f64::consts::TAU * s / psi;
            SO3::from_quaternion_components([
                r * a.sin(),
                r * a.cos(),
                big * b.sin(),
                big * b.cos(),
            ])
            .unwrap_or_default()
        })
        .collect()
}

/// Global localization: see the module docs.
pub fn global_localize(
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
    options: &GlobalOptions,
) -> Result<GlobalResult> {
    options.local.validate()?;
    let w: f64 = problem.weights().iter().sum();
    let centers: Vec<Vector3<f64>> = problem.model().faces().iter().map(face_center).collect();
    let xbar = problem
        .faces()
        .iter()
        .zip(problem.weights())
        .fold(Vector3::zeros(), |a, (f, wi)| a + centers[*f] * *wi)
        / w;
    let ybar = problem.centroid();
    let with_centroids = |r: SO3<f64>| SE3::from_parts(r, ybar - r.act(&xbar));
    let mut starts: Vec<(Start, SE3<f64>)> = table_2_1()
        .iter()
        .enumerate()
        .map(|(i, (a, b, g))| {
            (
                Start::Table(i),
                with_centroids(SO3::from_yaw_pitch_roll(
                    a.to_radians(),
                    b.to_radians(),
                    g.to_radians(),
                )),
            )
        })
        .collect();
    starts.extend(
        so3_cover(options.cover)
            .into_iter()
            .enumerate()
            .map(|(i, r)| (Start::Cover(i), with_centroids(r))),
    );
    let accept = |r: &LocalizeResult| options.acceptance_rms.is_some_and(|a| r.rms() <= a);
    let axes = [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::x(),
        -Vector3::y(),
        -Vector3::z(),
    ];
    let mut best: Option<(LocalizeResult, Start)> = None;
    let mut tried = 0;
    for (index, (start, g0)) in starts.iter().enumerate() {
        let mut candidates = vec![(*start, *g0)];
        let mut k = 0;
        while let Some((s, g)) = candidates.pop() {
            let r = localize(problem, strategy, &g, &options.local, None)?;
            tried += 1;
            let end = r.pose;
            if accept(&r) {
                return Ok(GlobalResult {
                    best: r,
                    start: s,
                    tried,
                    accepted: true,
                });
            }
            if best
                .as_ref()
                .is_none_or(|(b, _)| r.objective() < b.objective())
            {
                best = Some((r, s));
            }
            // Perturb a start that settled in an unacceptable minimum (only with a threshold).
            if options.acceptance_rms.is_some()
                && k < options.perturbations
                && matches!(s, Start::Table(_) | Start::Cover(_))
            {
                let axis = axes[k % axes.len()];
                let kick = SE3::from_rotation(SO3::exp(&(axis * options.perturbation_angle)));
                candidates.push((Start::Perturbed(index, k), end * kick));
                k += 1;
            }
        }
    }
    match best {
        Some((best, start)) => Ok(GlobalResult {
            best,
            start,
            tried,
            accepted: false,
        }),
        None => Err(crate::error::Error::NoStart(
            "global localization had no start to run",
        )),
    }
}
