//! The hybrid localization/envelopment algorithm (thesis Fig. 4.3, Algorithm 9) and the hybrid
//! localization/inspection/machinability algorithm (Algorithm 12), with the satisfactory
//! transformation (Problem 4.4.2) when the finished faces fix the pose.

use crate::engine::{restore, slp, SlpOptions, SlpResult};
use crate::error::{Error, Result};
use crate::strategies::{
    min_margin, Envelopment, EnvelopmentObjective, Machinability, Satisfactory,
};
use crate::zones::minimum_zone_with;
use lie::{CosetSpace, Subalgebra, Twist, SE3};
use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem, Status};
use surfaces::{Model, Role};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

/// How the finished faces are fitted and the unfinished ones enveloped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Method {
    /// Least squares: symmetric localization (SFSL), then envelopment (every allowance kept;
    /// thesis Fig. 4.3, eq. 4.12-4.13) with an [`EnvelopmentObjective`].
    LeastSquares,
    /// Minimax: minimum-zone localization (SMZL), then machinability (the largest smallest
    /// clearance; thesis Algorithm 12), ties broken by the least stock beyond the raised
    /// allowances.
    Minimax,
}

impl Method {
    /// The command-line names.
    pub const NAMES: [&'static str; 2] = ["ls", "minimax"];

    /// `ls` or `minimax`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "ls" => Some(Self::LeastSquares),
            "minimax" => Some(Self::Minimax),
            _ => None,
        }
    }

    /// The command-line name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::LeastSquares => "ls",
            Self::Minimax => "minimax",
        }
    }
}

impl core::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::from_name(s).ok_or_else(|| Error::UnknownName {
            what: "method",
            name: s.to_string(),
            expected: Self::NAMES.join(", "),
        })
    }
}

/// One run of an iterative stage of the hybrid algorithm: how it ended.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct StageRun {
    /// fit, minimum zone, satisfactory transformation, machinability, envelopment.
    pub stage: &'static str,
    /// How it ended ([`Status::reason`] names the termination reason).
    pub status: Status,
    /// Iterations, accepted and rejected.
    pub iterations: usize,
    /// Subproblems clarabel solved only at reduced accuracy.
    pub almost_solved: usize,
}

impl StageRun {
    /// A stage named `stage` that ended with `status` after `iterations` (a run of another
    /// crate's loop: a localization before a minimum zone).
    pub fn new(stage: &'static str, status: Status, iterations: usize) -> Self {
        Self {
            stage,
            status,
            iterations,
            almost_solved: 0,
        }
    }
    fn of(stage: &'static str, r: &SlpResult) -> Self {
        Self {
            stage,
            status: r.status,
            iterations: r.iterations,
            almost_solved: r.almost_solved,
        }
    }
}

/// The outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum HybridStatus {
    /// Every finished face within its tolerance and every unfinished face keeping its allowance.
    Satisfactory,
    /// A finished face exceeds its tolerance (at the fit of the finished faces).
    OutOfTolerance,
    /// No motion along G0 keeps every allowance.
    InsufficientAllowance,
    /// With G0 = {I}: no pose meets every tolerance and allowance.
    Infeasible,
}

impl HybridStatus {
    /// The JSON name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Satisfactory => "satisfactory",
            Self::OutOfTolerance => "out_of_tolerance",
            Self::InsufficientAllowance => "insufficient_allowance",
            Self::Infeasible => "infeasible",
        }
    }
}

/// One face at the final pose.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct FaceReport {
    /// Face id.
    pub id: String,
    /// Finished or unfinished.
    pub role: Role,
    /// Points on it.
    pub points: usize,
    /// Smallest signed deviation.
    pub min: f64,
    /// Largest signed deviation.
    pub max: f64,
    /// Finished faces: the profile zone 2·max |d| (by the method's fit); unfinished: `None`.
    pub zone: Option<f64>,
    /// The face's allowance (unfinished) or tolerance (finished), if the model gives one.
    pub limit: Option<f64>,
    /// Whether the zone is within the tolerance / the smallest deviation keeps the allowance.
    pub met: Option<bool>,
}

/// The result.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct HybridResult {
    /// The fit of the finished faces (the coset representative g0).
    pub representative: SE3<f64>,
    /// The final pose.
    pub pose: SE3<f64>,
    /// The outcome.
    pub status: HybridStatus,
    /// A basis of 𝒢0 of the finished faces (model frame).
    pub free_twists: Vec<Twist<f64>>,
    /// Per face with points, in model order.
    pub faces: Vec<FaceReport>,
    /// The smallest clearance above the allowance over the unfinished points (None without).
    pub min_clearance: Option<f64>,
    /// The faces whose constraint is violated.
    pub violated: Vec<String>,
    /// How each iterative stage ended, in order.
    pub stages: Vec<StageRun>,
}

impl HybridResult {
    /// Whether every stage converged. The outcome ([`HybridResult::status`]) is checked at the
    /// final pose whatever the stages did, but a stage that did not converge leaves its
    /// optimum (the best clearance, the least stock) uncertified.
    pub fn converged(&self) -> bool {
        self.stages.iter().all(|s| s.status.is_converged())
    }
}

fn subset(problem: &Problem, role: Role) -> Vec<Measurement> {
    let faces = problem.model().faces();
    problem
        .measurements()
        .into_iter()
        .zip(problem.faces())
        .filter(|(_, f)| faces[**f].role() == role)
        .map(|(m, _)| m)
        .collect()
}

fn allowances(model: &Model) -> Vec<Option<f64>> {
    model
        .faces()
        .iter()
        .map(|f| (f.role() == Role::Unfinished).then(|| f.allowance().unwrap_or(0.0)))
        .collect()
}

/// The face reports of the problem's points at `pose`.
pub fn face_reports(problem: &Problem, pose: &SE3<f64>) -> Result<Vec<FaceReport>> {
    let (_, feet) = problem.feet_at(pose)?;
    let mut out = Vec::new();
    for (i, face) in problem.model().faces().iter().enumerate() {
        let d: Vec<f64> = feet
            .iter()
            .zip(problem.faces())
            .filter(|(_, f)| **f == i)
            .map(|(fp, _)| fp.signed_distance)
            .collect();
        if d.is_empty() {
            continue;
        }
        let min = d.iter().copied().fold(f64::INFINITY, f64::min);
        let max = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (zone, limit, met) = match face.role() {
            Role::Finished => {
                let z = 2.0 * min.abs().max(max.abs());
                (
                    Some(z),
                    face.tolerance(),
                    face.tolerance().map(|t| z <= t + 1e-12),
                )
            }
            Role::Unfinished => {
                let a = face.allowance().unwrap_or(0.0);
                (None, Some(a), Some(min >= a - 1e-9))
            }
            // A role this crate does not know yet carries no zone and no limit.
            _ => (None, None, None),
        };
        out.push(FaceReport {
            id: face.id().to_string(),
            role: face.role(),
            points: d.len(),
            min,
            max,
            zone,
            limit,
            met,
        });
    }
    Ok(out)
}

/// Runs the hybrid algorithm on the problem's points (finished and unfinished faces by their
/// roles in the model) from the initial pose.
///
/// Foot points are computed on the untrimmed surfaces of the faces that have a symmetry (planes,
/// cylinders, …): G0 belongs to the whole surface, and a motion along it must not drag points
/// onto a patch's edge; sculptured faces keep their trims.
///
/// Every check is made and reported: the status is `out_of_tolerance` when a finished face
/// misses its tolerance (the pose is still enveloped, so that it is useful), otherwise
/// `insufficient_allowance` (or `infeasible` when G0 = {I}) when no pose keeps every
/// allowance, otherwise `satisfactory`.
pub fn hybrid(problem: &Problem, method: Method, initial: &SE3<f64>) -> Result<HybridResult> {
    hybrid_with(problem, method, initial, EnvelopmentObjective::default())
}

/// [`hybrid`] with the least-squares envelopment objective chosen: the balanced stock (the
/// default of [`hybrid`]), the printed Σ d² (thesis eq. 4.12), or Σ (d − δ)². The minimax
/// method's tie-break always uses Σ (d − δ)² with the raised allowances.
///
/// A fit of the finished faces that diverges is an error: its pose is never used.
pub fn hybrid_with(
    problem: &Problem,
    method: Method,
    initial: &SE3<f64>,
    objective: EnvelopmentObjective,
) -> Result<HybridResult> {
    hybrid_with_options(
        problem,
        method,
        initial,
        &HybridOptions::default().with_objective(objective),
    )
}

/// The options of [`hybrid_with_options`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct HybridOptions {
    /// The least-squares envelopment objective.
    pub objective: EnvelopmentObjective,
    /// The most iterations of every stage (none: each stage's default, 100 for the SLP
    /// stages and the executor's for the fit). A stage that reaches it ends
    /// `max_iterations`, which [`HybridResult::stages`] shows.
    pub max_iterations: Option<usize>,
}

impl HybridOptions {
    /// With this envelopment objective.
    pub fn with_objective(mut self, objective: EnvelopmentObjective) -> Self {
        self.objective = objective;
        self
    }
    /// With this iteration limit for every stage.
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = Some(n);
        self
    }
    fn slp(&self) -> SlpOptions {
        let o = SlpOptions::default();
        match self.max_iterations {
            Some(n) => o.with_max_iterations(n),
            None => o,
        }
    }
}

/// [`hybrid`] with its options (the envelopment objective, an iteration limit per stage).
pub fn hybrid_with_options(
    problem: &Problem,
    method: Method,
    initial: &SE3<f64>,
    options: &HybridOptions,
) -> Result<HybridResult> {
    let objective = options.objective;
    let l = problem.length_scale();
    let extended = problem.with_symmetric_faces_untrimmed()?;
    let problem = &extended;
    let finished = subset(problem, Role::Finished);
    let unfinished = subset(problem, Role::Unfinished);
    let mut stages = Vec::new();
    // The fit of the finished faces, and their symmetry.
    let (g0_alg, representative) = if finished.is_empty() {
        (Subalgebra::full(l)?, *initial)
    } else {
        fit_finished(problem, &finished, method, initial, options, &mut stages)?
    };
    let at = Outcome {
        problem,
        representative,
        free_twists: g0_alg.basis(),
    };
    // G0 = {I}: the satisfactory transformation over all of se(3) (Problem 4.4.2).
    if g0_alg.dim() == 0 {
        return satisfactory(&at, stages, options);
    }
    // The tolerance check of the finished faces at their fit (motions along G0 do not change it).
    let at_fit = face_reports(problem, &representative)?;
    let tolerance_ok = !at_fit
        .iter()
        .any(|f| f.role == Role::Finished && f.met == Some(false));
    let ok = |s: HybridStatus| {
        if tolerance_ok || s != HybridStatus::Satisfactory {
            s
        } else {
            HybridStatus::OutOfTolerance
        }
    };
    if unfinished.is_empty() {
        return at.result(representative, ok(HybridStatus::Satisfactory), stages);
    }
    let (pose, status) = envelop(
        problem,
        &unfinished,
        &g0_alg,
        &representative,
        method,
        objective,
        options,
        &mut stages,
    )?;
    at.result(pose, ok(status), stages)
}

/// The fit of the finished faces (least squares, symmetric where they have a symmetry; then the
/// minimum zone for the minimax method): their symmetry algebra and the fitted pose.
fn fit_finished(
    problem: &Problem,
    finished: &[Measurement],
    method: Method,
    initial: &SE3<f64>,
    options: &HybridOptions,
    stages: &mut Vec<StageRun>,
) -> Result<(Subalgebra<f64>, SE3<f64>)> {
    let f = problem.with_measurements(finished)?;
    let g0 = f.symmetry().clone();
    let limit = |o: LocalizeOptions| match options.max_iterations {
        Some(n) => o.with_max_iterations(n),
        None => o,
    };
    let (fit, run) = if g0.dim() == 0 {
        let r = localize(
            &f,
            &mut HongTan,
            initial,
            &limit(LocalizeOptions::default()),
            None,
        )?;
        (r.pose, r)
    } else {
        let mut so = SymmetricOptions::default();
        so.local = limit(so.local);
        let r = symmetric_localize(&f, Algorithm::Sfsl, initial, &so, None)?;
        (r.representative, r.run)
    };
    if run.status == Status::Diverged {
        return Err(Error::Diverged {
            stage: "finished faces",
            iterations: run.iterations,
        });
    }
    stages.push(StageRun {
        stage: "fit",
        status: run.status,
        iterations: run.iterations,
        almost_solved: 0,
    });
    let fit = match method {
        Method::LeastSquares => fit,
        Method::Minimax => {
            let z = minimum_zone_with(&f, &fit, &g0, &options.slp())?;
            stages.push(StageRun {
                stage: "minimum zone",
                status: z.status,
                iterations: z.iterations,
                almost_solved: z.almost_solved,
            });
            z.pose
        }
    };
    Ok((g0, fit))
}

/// What every outcome of a hybrid run shares: the problem, the fit's representative, and the
/// motions the finished faces leave free.
struct Outcome<'a> {
    problem: &'a Problem,
    representative: SE3<f64>,
    free_twists: Vec<Twist<f64>>,
}

impl Outcome<'_> {
    /// The result at `pose`; the smallest clearance is read off the face reports.
    fn result(
        &self,
        pose: SE3<f64>,
        status: HybridStatus,
        stages: Vec<StageRun>,
    ) -> Result<HybridResult> {
        let faces = face_reports(self.problem, &pose)?;
        let min_clearance = faces
            .iter()
            .filter(|f| f.role == Role::Unfinished)
            .map(|f| f.min - f.limit.unwrap_or(0.0))
            .reduce(f64::min);
        let violated = faces
            .iter()
            .filter(|f| f.met == Some(false))
            .map(|f| f.id.clone())
            .collect();
        Ok(HybridResult {
            representative: self.representative,
            pose,
            status,
            free_twists: self.free_twists.clone(),
            faces,
            min_clearance,
            violated,
            stages,
        })
    }
}

/// The satisfactory transformation over all of se(3) (Problem 4.4.2), when the finished faces
/// leave no motion free: the fit itself when it meets every tolerance and allowance.
fn satisfactory(
    at: &Outcome<'_>,
    mut stages: Vec<StageRun>,
    options: &HybridOptions,
) -> Result<HybridResult> {
    let problem = at.problem;
    let model = problem.model();
    let reports = face_reports(problem, &at.representative)?;
    if reports.iter().all(|f| f.met != Some(false)) {
        return at.result(at.representative, HybridStatus::Satisfactory, stages);
    }
    let half: Vec<Option<f64>> = model
        .faces()
        .iter()
        .map(|f| {
            (f.role() == Role::Finished)
                .then(|| f.tolerance().map(|t| 0.5 * t))
                .flatten()
        })
        .collect();
    let strategy = Satisfactory {
        half_tolerance_of_face: half,
        allowance_of_face: allowances(model),
    };
    let full = Subalgebra::full(problem.length_scale())?.basis();
    let r = slp(
        problem,
        &full,
        &strategy,
        &at.representative,
        &options.slp(),
    )?;
    stages.push(StageRun::of("satisfactory transformation", &r));
    let slack = strategy.slack(&r.residuals, problem.faces());
    let status = if slack >= -1e-9 {
        HybridStatus::Satisfactory
    } else {
        HybridStatus::Infeasible
    };
    at.result(r.pose, status, stages)
}

/// Along G0: machinability (the largest smallest clearance), then for least squares the
/// envelopment from that feasible pose. Minimax: the largest smallest clearance δ* is often set
/// by a face that G0 cannot move (the top of a part resting on its finished bottom), which leaves
/// a whole set of optimal poses; among them, the one with the least squared stock beyond the
/// allowances raised by δ* (an envelopment that keeps δ*).
#[allow(clippy::too_many_arguments)]
fn envelop(
    problem: &Problem,
    unfinished: &[Measurement],
    g0_alg: &Subalgebra<f64>,
    representative: &SE3<f64>,
    method: Method,
    objective: EnvelopmentObjective,
    options: &HybridOptions,
    stages: &mut Vec<StageRun>,
) -> Result<(SE3<f64>, HybridStatus)> {
    let allowance = allowances(problem.model());
    let opts = options.slp();
    let u = problem
        .with_measurements(unfinished)
        .map_err(Error::Unfinished)?;
    let near = representative.inverse_act_point(&u.centroid());
    let along = CosetSpace::reductive(g0_alg.clone(), &near).g0().basis();
    let mach = Machinability {
        allowance_of_face: allowance.clone(),
    };
    let best = slp(&u, &along, &mach, representative, &opts)?;
    stages.push(StageRun::of("machinability", &best));
    let margin = min_margin(&allowance, &best.residuals, u.faces());
    if margin < -1e-9 {
        return Ok((best.pose, HybridStatus::InsufficientAllowance));
    }
    let raise = match method {
        Method::LeastSquares => 0.0,
        Method::Minimax => margin.max(0.0),
    };
    let env = Envelopment::new(
        allowance.iter().map(|a| a.map(|a| a + raise)).collect(),
        match method {
            Method::LeastSquares => objective,
            Method::Minimax => EnvelopmentObjective::Stock,
        },
    );
    let r = slp(&u, &along, &env, &best.pose, &opts)?;
    stages.push(StageRun::of("envelopment", &r));
    let pose = restore(&u, &along, &env, &r.pose)?;
    Ok((pose, HybridStatus::Satisfactory))
}
