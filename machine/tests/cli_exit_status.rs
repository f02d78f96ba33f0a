//! The exit-status policy of `cas` (0 converged and within tolerance, 2 bad input, 3 out of
//! tolerance, 4 not converged or converged to a pose its residuals contradict) and the progress
//! lines of long runs (issue 29, items 2 and 5). Each case exited 0 before, with no word.

mod common;
use common::{cas, cas_exit_json, points_csv, pose_file, pose_of};
use lie::random::Rng;
use lie::SE3;
use localize::simulate::sample;
use nalgebra::Vector3;
use surfaces::Model;

fn truth() -> SE3<f64> {
    SE3::from_yaw_pitch_roll(0.5, -0.2, 0.3, Vector3::new(120.0, -40.0, 35.0))
}

/// A scan of the bracket: `n` points with noise 0.002 and a tenth more 1-20 mm off the part
/// (spikes), as an unlabelled binary PLY in the machine frame.
fn scan(n: usize) -> std::path::PathBuf {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(11);
    let m = sample(&model, &truth(), n, &mut rng, 0.0, 0.002);
    let mut pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
    for i in 0..n / 10 {
        let base = pts[(i * 7919) % n];
        pts.push(base + rng.unit_vector() * rng.range(1.0, 20.0));
    }
    let path = common::temp("scan.ply", "");
    std::fs::write(&path, machine::io::write_ply(&pts)).unwrap();
    path
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

#[test]
fn a_plain_fit_of_a_1e5_point_scan_with_outliers_says_so_prints_progress_and_exits_4() {
    let ply = scan(100_000);
    let start = pose_file(
        &(truth() * SE3::from_yaw_pitch_roll(0.02, 0.01, -0.01, Vector3::new(0.5, -0.5, 0.3))),
    );
    let (p, s) = (ply.to_str().unwrap(), start.to_str().unwrap());
    let base = ["localize", "--model", "bracket", "--points", p, "--init", s];
    // Least squares: it converges, pulled by the spikes; the text says so and the status is 4.
    let mut args = base.to_vec();
    args.extend(["--progress", "always"]);
    let out = cas(&args);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert_eq!(out.status.code(), Some(4), "{stdout}{stderr}");
    assert!(stdout.contains("status      converged"), "{stdout}");
    assert!(
        stdout.contains("WARNING") && stdout.contains("outliers") && stdout.contains("--robust"),
        "{stdout}"
    );
    // One progress line per iteration, from the first (--progress always).
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("cas localize: iteration "))
        .collect();
    assert!(lines.len() >= 2, "{stderr}");
    assert!(lines[0].starts_with("cas localize: iteration 1  objective "));
    assert!(lines[0].ends_with(" s"), "{}", lines[0]);
    // The robust fit: the true pose, exit 0, no warning; --json to a pipe (this test) keeps
    // stderr free of progress by default.
    let mut args = base.to_vec();
    args.extend(["--robust", "tukey", "--json"]);
    let (code, v) = cas_exit_json(&args);
    assert_eq!(code, 0, "{}", v["warnings"]);
    assert_eq!(v["warnings"], serde_json::json!([]));
    let e = truth().error_to(&pose_of(&v));
    assert!(
        e.translation < 1e-3 && e.rotation.to_degrees() < 1e-3,
        "{e:?}"
    );
    let out = cas(&args);
    assert!(
        !text(&out.stderr).contains("iteration"),
        "{}",
        text(&out.stderr)
    );
    // --accept-outliers keeps the plain fit without the verdict (a face's real form error).
    let mut args = base.to_vec();
    args.extend(["--accept-outliers", "--json"]);
    let (code, v) = cas_exit_json(&args);
    assert_eq!((code, &v["warnings"]), (0, &serde_json::json!([])));
    assert_eq!(v["status"], "converged");
    // --quiet silences even --progress always.
    let mut args = base.to_vec();
    args.extend(["--robust", "tukey", "--progress", "always", "--quiet"]);
    let out = cas(&args);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
}

#[test]
fn points_in_inches_against_a_millimetre_model_exit_4_and_say_so() {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(5);
    let mut m = sample(&model, &truth(), 300, &mut rng, 0.0, 0.002);
    for p in &mut m {
        p.point /= 25.4;
    }
    let pts = common::temp("inch.csv", &points_csv(&m));
    let (code, v) = cas_exit_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        pts.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 4, "{v}");
    let w = v["warnings"][0].as_str().unwrap();
    assert!(w.contains("inches") && w.contains("25.4"), "{w}");
    // The same points in millimetres: converged, no warning, exit 0.
    for p in &mut m {
        p.point *= 25.4;
    }
    let pts = common::temp("mm.csv", &points_csv(&m));
    let (code, v) = cas_exit_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        pts.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!((code, &v["warnings"]), (0, &serde_json::json!([])), "{v}");
}

#[test]
fn a_run_stopped_by_its_iteration_limit_exits_4_after_printing() {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(6);
    let m = sample(&model, &truth(), 200, &mut rng, 0.0, 0.002);
    let pts = common::temp("p.csv", &points_csv(&m));
    let (code, v) = cas_exit_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        pts.to_str().unwrap(),
        "--max-iterations",
        "1",
        "--json",
    ]);
    assert_eq!(v["status"], "max_iterations");
    assert_eq!(code, 4);
}

#[test]
fn the_policy_is_in_cas_help() {
    let out = cas(&["--help"]);
    let help = text(&out.stdout);
    for needle in [
        "0 converged and within tolerance",
        "2 bad input",
        "3 out of tolerance",
        "4 not converged",
    ] {
        assert!(help.contains(needle), "{needle}: {help}");
    }
}

#[test]
fn deviations_beyond_a_faces_tolerance_exit_3() {
    // The bracket's faces are toleranced 0.02 (the bore 0.01): noise σ = 0.01 spreads 300
    // points beyond, σ = 0.001 keeps them within.
    let model = Model::catalog("bracket").unwrap();
    let pose = pose_file(&truth());
    for (sigma, code) in [(0.01, 3), (0.001, 0)] {
        let mut rng = Rng::new(8);
        let m = sample(&model, &truth(), 300, &mut rng, 0.0, sigma);
        let pts = common::temp("dev.csv", &points_csv(&m));
        let (got, v) = cas_exit_json(&[
            "deviations",
            "--model",
            "bracket",
            "--points",
            pts.to_str().unwrap(),
            "--transform",
            pose.to_str().unwrap(),
            "--json",
        ]);
        let faces = v["faces"].as_array().unwrap();
        // Each face's verdict from its own min and max against the catalog's tolerance.
        let beyond = faces.iter().any(|f| {
            let t = if f["id"] == "bore" { 0.01 } else { 0.02 };
            2.0 * f["min"]
                .as_f64()
                .unwrap()
                .abs()
                .max(f["max"].as_f64().unwrap().abs())
                > t
        });
        assert_eq!(beyond, code == 3, "σ = {sigma}");
        assert_eq!(got, code, "σ = {sigma}: {}", v["faces"]);
        assert!(faces.iter().all(|f| f["within_tolerance"].is_boolean()));
    }
}
