//! `cas demo`: the whole computer-aided setup on a simulated machine, with its report and plots.

use crate::pipeline::{
    run_setup, Requirement, SetupError, SetupOptions, SetupResult, Stage, StageObserver,
};
use crate::simulated::SimulatedMachine;
use crate::svg::{line_plot, scatter_plot, Series};
use crate::toolpath::gcode::transform_gcode;
use crate::toolpath::samples::sample_program;
use crate::toolpath::ToolpathOptions;
use lie::random::Rng;
use lie::{Twist, SE3, SO3};
use nalgebra::Vector3;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;
use surfaces::Model;

/// The largest probe noise σ of the demonstration (mm).
pub const MAX_NOISE: f64 = 1.0;
/// The largest stylus radius of the demonstration (mm).
pub const MAX_STYLUS_RADIUS: f64 = 50.0;

/// Options of the demonstration.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DemoOptions {
    /// The catalog workpiece (default `turbine-blade`).
    pub workpiece: String,
    /// The seed of the hidden pose, the operator's guess and the probe noise (default 2026).
    pub seed: u64,
    /// Probe noise σ along the probe direction (default 0.002).
    pub noise: f64,
    /// Stylus radius (default 1.0).
    pub stylus_radius: f64,
    /// The required accuracy (default 0.005 and 0.005°).
    pub requirement: Requirement,
    /// Stylus-radius compensation (default on).
    pub compensate: bool,
}

impl Default for DemoOptions {
    fn default() -> Self {
        Self {
            workpiece: "turbine-blade".into(),
            seed: 2026,
            noise: 0.002,
            stylus_radius: 1.0,
            requirement: Requirement::new(0.005, 0.005f64.to_radians()),
            compensate: true,
        }
    }
}

/// A demonstration run.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct DemoRun {
    /// The model.
    pub model: Model,
    /// The hidden true pose.
    pub truth: SE3<f64>,
    /// The operator's rough guess.
    pub guess: SE3<f64>,
    /// The setup result.
    pub setup: SetupResult,
    /// The sample toolpath in the machine frame, if the workpiece has one.
    pub toolpath: Option<String>,
    /// Seconds for the whole run.
    pub seconds: f64,
}

impl DemoRun {
    /// The translation error ‖p̂ − p‖ and the rotation error in degrees.
    pub fn errors(&self) -> (f64, f64) {
        let e = self.truth.error_to(&self.setup.pose);
        (e.translation, e.rotation.to_degrees())
    }
}

/// The hidden pose of a seed: any turn about the table normal, a tilt of up to 2° from wedges or
/// chips under the part, anywhere on a 600 × 400 table and up to 30 high; and the operator's
/// guess: 3° and 5 off.
pub fn hidden_pose_and_guess(seed: u64) -> (SE3<f64>, SE3<f64>) {
    let mut rng = Rng::new(seed);
    let yaw = SO3::exp(&(Vector3::z() * rng.range(-std::f64::consts::PI, std::f64::consts::PI)));
    let tilt = SO3::exp(&(rng.unit_vector() * rng.range(0.0, 2f64.to_radians())));
    let truth = SE3::from_parts(
        tilt * yaw,
        Vector3::new(
            rng.range(-300.0, 300.0),
            rng.range(-200.0, 200.0),
            rng.range(0.0, 30.0),
        ),
    );
    let guess = truth
        * SE3::exp(&Twist::new(
            rng.unit_vector() * 5.0,
            rng.unit_vector() * 3f64.to_radians(),
        ));
    (truth, guess)
}

/// Runs the demonstration (no files written).
pub fn run_demo(
    options: &DemoOptions,
    observer: Option<&mut dyn StageObserver>,
) -> Result<DemoRun, SetupError> {
    let start = Instant::now();
    let model = Model::catalog(&options.workpiece).map_err(|_| {
        SetupError::BadOption("workpiece", "not a catalog model (see cas model --list)")
    })?;
    if !(0.0..=MAX_NOISE).contains(&options.noise) {
        return Err(SetupError::BadOption(
            "noise",
            "must lie between 0 and 1 mm (the probe's σ along its direction)",
        ));
    }
    if !(0.0..=MAX_STYLUS_RADIUS).contains(&options.stylus_radius) {
        return Err(SetupError::BadOption(
            "stylus radius",
            "must lie between 0 and 50 mm",
        ));
    }
    let (truth, guess) = hidden_pose_and_guess(options.seed);
    let mut machine = SimulatedMachine::new(
        &model,
        truth,
        options.stylus_radius,
        0.0,
        options.noise,
        options.seed ^ 0x9e37_79b9,
    )?;
    let setup_options = SetupOptions {
        requirement: Some(options.requirement),
        compensate: options.compensate,
        ..Default::default()
    };
    let setup = run_setup(&mut machine, &model, &guess, &setup_options, observer)?;
    let toolpath = sample_program(&options.workpiece)
        .map(|p| transform_gcode(p, &setup.pose, &ToolpathOptions::default()))
        .transpose()
        .map_err(|_| SetupError::BadOption("toolpath", "the sample program did not transform"))?;
    Ok(DemoRun {
        model,
        truth,
        guess,
        setup,
        toolpath,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// A stage in `report.json`.
#[derive(Debug, Serialize)]
pub struct StageReport<'a> {
    name: &'static str,
    probed: usize,
    missed: usize,
    rejected: usize,
    points: usize,
    iterations: usize,
    compensation_rounds: usize,
    seconds: f64,
    objective_history: &'a [f64],
}

impl<'a> From<&'a Stage> for StageReport<'a> {
    fn from(s: &'a Stage) -> Self {
        Self {
            name: s.name,
            probed: s.probed,
            missed: s.missed,
            rejected: s.rejected,
            points: s.points,
            iterations: s.iterations,
            compensation_rounds: s.compensation_rounds,
            seconds: s.seconds,
            objective_history: &s.objective_history,
        }
    }
}

/// The bounds in `report.json`.
#[derive(Debug, Serialize)]
pub struct ReliabilityReport<'a> {
    confidence: f64,
    dof: usize,
    f_test: &'a tolerance::Bounds,
    covariance: &'a tolerance::Bounds,
}

/// The requirement in `report.json`.
#[derive(Debug, Serialize)]
pub struct RequirementReport {
    translation: f64,
    rotation_deg: f64,
    met: Option<bool>,
}

/// `report.json` (and `cas demo --json`).
#[derive(Debug, Serialize)]
pub struct DemoReport<'a> {
    workpiece: &'a str,
    seed: u64,
    noise_sigma: f64,
    stylus_radius: f64,
    true_transform: SE3<f64>,
    guess_transform: SE3<f64>,
    transform: SE3<f64>,
    rotation_error_deg: f64,
    translation_error: f64,
    points: usize,
    reliability: ReliabilityReport<'a>,
    requirement: RequirementReport,
    stages: Vec<StageReport<'a>>,
    seconds: f64,
}

/// The report (`report.json`).
pub fn report_json<'a>(run: &'a DemoRun, options: &'a DemoOptions) -> DemoReport<'a> {
    let (et, er) = run.errors();
    let rel = &run.setup.reliability;
    DemoReport {
        workpiece: &options.workpiece,
        seed: options.seed,
        noise_sigma: options.noise,
        stylus_radius: options.stylus_radius,
        true_transform: run.truth,
        guess_transform: run.guess,
        transform: run.setup.pose,
        rotation_error_deg: er,
        translation_error: et,
        points: run.setup.centers.len(),
        reliability: ReliabilityReport {
            confidence: rel.confidence,
            dof: rel.dof,
            f_test: &rel.f_test,
            covariance: &rel.covariance.bounds,
        },
        requirement: RequirementReport {
            translation: options.requirement.translation,
            rotation_deg: options.requirement.rotation.to_degrees(),
            met: run.setup.requirement_met,
        },
        stages: run.setup.stages.iter().map(StageReport::from).collect(),
        seconds: run.seconds,
    }
}

/// Writes `report.json`, `deviations.svg`, `convergence.svg`, the inspection report
/// `report.html` ([`crate::report`]) and the transformed toolpath (`part_machine.nc`) into
/// `dir`; returns the files written.
pub fn write_outputs(
    run: &DemoRun,
    options: &DemoOptions,
    dir: &Path,
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut files = Vec::new();
    let report = dir.join("report.json");
    let text = serde_json::to_string_pretty(&report_json(run, options))
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    std::fs::write(&report, format!("{text}\n"))?;
    files.push(report);
    // Deviations after the final localization, per face, in micrometres.
    let faces = run.model.faces();
    let mut per_face: Vec<Series> = Vec::new();
    for (i, ((_, f), d)) in run
        .setup
        .centers
        .iter()
        .zip(&run.setup.residuals)
        .enumerate()
    {
        let id = faces[*f].id();
        match per_face.iter_mut().find(|s| s.label == id) {
            Some(s) => s.points.push((i as f64, d * 1e3)),
            None => per_face.push(Series {
                label: id.to_string(),
                points: vec![(i as f64, d * 1e3)],
            }),
        }
    }
    let dev = dir.join("deviations.svg");
    std::fs::write(
        &dev,
        scatter_plot(
            &format!(
                "{}: deviation of each probed point after localization",
                options.workpiece
            ),
            "probe point (in probing order)",
            "signed deviation from the CAD surface (µm)",
            &per_face,
            false,
        ),
    )?;
    files.push(dev);
    let mut offset = 0.0;
    let conv: Vec<Series> = run
        .setup
        .stages
        .iter()
        .map(|s| {
            let pts: Vec<(f64, f64)> = s
                .objective_history
                .iter()
                .enumerate()
                .map(|(k, e)| (offset + k as f64, e.max(1e-30)))
                .collect();
            offset += s.objective_history.len() as f64;
            Series::new(s.name.to_string(), pts)
        })
        .collect();
    let cv = dir.join("convergence.svg");
    std::fs::write(
        &cv,
        line_plot(
            &format!(
                "{}: objective per iteration, all compensation rounds",
                options.workpiece
            ),
            "iteration (stages in order)",
            "objective Σ d² (mm²)",
            &conv,
            true,
        ),
    )?;
    files.push(cv);
    let page = dir.join("report.html");
    std::fs::write(&page, report_page(run, options)?)?;
    files.push(page);
    let qif = dir.join("results.qif");
    std::fs::write(&qif, results_qif(run, options)?)?;
    files.push(qif);
    if let Some(tp) = &run.toolpath {
        let p = dir.join("part_machine.nc");
        std::fs::write(&p, tp)?;
        files.push(p);
    }
    Ok(files)
}

/// The QIF 3.0 results of the run ([`crate::qif`]): the compensated surface points of the final
/// localization per face with their deviations, the pose, the reliability bounds.
pub fn results_qif(run: &DemoRun, options: &DemoOptions) -> std::io::Result<String> {
    let ms = &run.setup.measurements;
    let rel = &run.setup.reliability;
    let ins = crate::qif::Inspection::new("cas demo")
        .with_model(&run.model, &format!("catalog:{}", options.workpiece))
        .with_points(
            ms.iter().map(|m| m.point).collect(),
            ms.iter().map(|m| run.model.face_index(&m.face)).collect(),
        )
        .with_deviations(run.setup.residuals.clone())
        .with_pose(run.setup.pose)
        .with_attribute("confidence", rel.confidence)
        .with_attribute("translation_bound", rel.f_test.translation_bound)
        .with_attribute("rotation_bound_deg", rel.f_test.rotation_bound.to_degrees());
    crate::qif::write(&ins).map_err(|e| std::io::Error::other(e.to_string()))
}

/// The inspection report page of the run: the compensated surface points of the final
/// localization against the exact faces at the final pose, with the run's reliability bounds
/// and every stage's objective history.
pub fn report_page(run: &DemoRun, options: &DemoOptions) -> std::io::Result<String> {
    let problem = localize::Problem::new(run.model.clone(), &run.setup.measurements)
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    let mut page = crate::report::Report::new(
        &format!("Computer-aided setup: {}", options.workpiece),
        &problem,
        &run.setup.pose,
    )
    .map_err(|e| std::io::Error::other(e.to_string()))?;
    let iterations = run.setup.stages.iter().map(|s| s.iterations).sum();
    let status = match run.setup.requirement_met {
        Some(true) => "setup complete: the bounds meet the requirement",
        Some(false) => "setup complete: the bounds miss the requirement",
        None => "setup complete",
    };
    page = page
        .with_run(
            "setup pipeline (Hong-Tan with stylus compensation)",
            iterations,
            status,
        )
        .with_reliability(run.setup.reliability.clone());
    for s in &run.setup.stages {
        page = page.with_convergence(s.name, &s.objective_history);
    }
    let (et, er) = run.errors();
    page = page
        .with_option("command", "cas demo")
        .with_option("workpiece", &options.workpiece)
        .with_option("seed", &options.seed.to_string())
        .with_option("probe noise σ", &options.noise.to_string())
        .with_option("stylus radius", &options.stylus_radius.to_string())
        .with_option(
            "requirement (translation, rotation °)",
            &format!(
                "{}, {}",
                options.requirement.translation,
                options.requirement.rotation.to_degrees()
            ),
        )
        .with_option(
            "simulation: true error (translation, rotation °)",
            &format!("{et:.3e}, {er:.3e}"),
        );
    Ok(page.to_html())
}

/// A readable report.
pub fn report_text(run: &DemoRun, options: &DemoOptions) -> String {
    let (et, er) = run.errors();
    let rel = &run.setup.reliability;
    let mut s = String::new();
    let pose_line = |g: &SE3<f64>| {
        let (y, p, r) = g.rotation().yaw_pitch_roll();
        let t = g.translation();
        format!(
            "yaw {:9.4}°  pitch {:8.4}°  roll {:8.4}°  p = ({:9.4}, {:9.4}, {:8.4})",
            y.to_degrees(),
            p.to_degrees(),
            r.to_degrees(),
            t.x,
            t.y,
            t.z
        )
    };
    s += &format!(
        "computer-aided setup of '{}' on a simulated machine (seed {}, probe noise σ = {} mm, stylus radius {} mm)\n",
        options.workpiece, options.seed, options.noise, options.stylus_radius
    );
    s += &format!("  hidden true pose  {}\n", pose_line(&run.truth));
    s += &format!("  operator's guess  {}\n", pose_line(&run.guess));
    s += &format!("  found pose        {}\n", pose_line(&run.setup.pose));
    s += &format!("  error             {et:.6} mm, {er:.6}°\n");
    s += &format!(
        "  bounds ({:.0}%)     F-test {:.6} mm, {:.6}°; covariance {:.6} mm, {:.6}° (required {} mm, {}°: {})\n",
        100.0 * rel.confidence,
        rel.f_test.translation_bound,
        rel.f_test.rotation_bound.to_degrees(),
        rel.covariance.bounds.translation_bound,
        rel.covariance.bounds.rotation_bound.to_degrees(),
        options.requirement.translation,
        options.requirement.rotation.to_degrees(),
        match run.setup.requirement_met {
            Some(true) => "met",
            Some(false) => "NOT met",
            None => "-",
        }
    );
    for st in &run.setup.stages {
        s += &format!(
            "  stage {:<12} {:3} probed, {} missed, {} rejected, {} points in all, {} iterations over {} compensation rounds, {:.1} ms\n",
            st.name,
            st.probed,
            st.missed,
            st.rejected,
            st.points,
            st.iterations,
            st.compensation_rounds,
            st.seconds * 1e3
        );
    }
    s += &format!("  total {:.1} ms\n", run.seconds * 1e3);
    s
}
