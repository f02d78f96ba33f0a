//! `cas report`, `cas localize --report` and `cas hybrid --report` without a browser: the page
//! is written, its data island parses and agrees with the localization's own residuals, the
//! summary names the run, and bad inputs exit 2 with the reason. (The page in a real browser:
//! `report_browser.rs`.)

mod common;
use common::{cas, cas_exit_json, cas_json, points_csv, temp};

use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;
use serde_json::Value;
use surfaces::Model;

/// The JSON of the page's data island.
fn data_island(html: &str) -> Value {
    let open = "<script type=\"application/json\" id=\"report-data\">";
    let start = html.find(open).expect("a data island") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the data island is JSON")
}

fn bracket_points(n: usize, seed: u64) -> (SE3<f64>, std::path::PathBuf) {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.2, -0.1, 0.05, Vector3::new(40.0, -20.0, 5.0));
    let m = localize::simulate::sample(&model, &truth, n, &mut Rng::new(seed), 0.0, 0.003);
    (truth, temp("points.csv", &points_csv(&m)))
}

#[test]
fn localize_writes_the_report_of_its_result() {
    let (_, pts) = bracket_points(300, 5);
    let page = pts.with_file_name("localize.html");
    let (code, j) = cas_exit_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        pts.to_str().unwrap(),
        "--confidence",
        "0.95",
        "--report",
        page.to_str().unwrap(),
        "--json",
    ]);
    // The page is written whatever the verdict; the status is 3 when a face is out of
    // tolerance.
    let out_of_tolerance = j["faces"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f["within_tolerance"] == false);
    assert_eq!(code, if out_of_tolerance { 3 } else { 0 });
    let html = std::fs::read_to_string(&page).expect("the page was written");
    let data = data_island(&html);
    assert_eq!(data["points_total"], 300);
    // The page's deviations are recomputed on the exact faces at the result's pose; the
    // localization's residuals at its last iterate must agree.
    let residuals: Vec<f64> = j["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let lo = residuals.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = residuals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!((data["deviation_min"].as_f64().unwrap() - lo).abs() < 1e-9);
    assert!((data["deviation_max"].as_f64().unwrap() - hi).abs() < 1e-9);
    // Summary, bounds at the requested confidence, one table row per measured finished face.
    assert!(html.contains(&format!("<td>{}</td>", j["status"].as_str().unwrap())));
    assert!(html.contains("bound at 95.0% confidence"));
    let faces = j["faces"].as_array().unwrap();
    assert!(!faces.is_empty());
    assert_eq!(
        html.matches("<tr><td>").count()
            - html.matches("<tr><td>covariance").count()
            - html.matches("<tr><td>F-test").count()
            - 4, // the pose matrix rows
        faces.len()
    );
}

#[test]
fn hybrid_writes_the_report_of_its_result() {
    let model = Model::catalog("one-finished-plane").unwrap();
    let s = envelope::simulate::Sampling::new(30, 70, 0.3, 0.0, 0.002);
    let init = temp(
        "init.json",
        &serde_json::json!({"transform": machine::io::pose_json(&envelope::thesis::initial_pose().unwrap())})
            .to_string(),
    );
    let pts = temp(
        "hybrid.csv",
        &points_csv(&envelope::simulate::measurements(
            &model,
            &envelope::thesis::exact_pose(),
            &s,
            3,
        )),
    );
    let page = pts.with_file_name("hybrid.html");
    let j = cas_json(&[
        "hybrid",
        "--model",
        "one-finished-plane",
        "--points",
        pts.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--report",
        page.to_str().unwrap(),
        "--json",
    ]);
    let html = std::fs::read_to_string(&page).expect("the page was written");
    assert_eq!(data_island(&html)["points_total"], 100);
    assert!(html.contains(&format!("<td>{}</td>", j["status"].as_str().unwrap())));
    assert!(html.contains("not computed for hybrid localization"));
}

#[test]
fn bad_inputs_exit_2_with_the_reason() {
    let (truth, pts) = bracket_points(60, 9);
    let pose = temp(
        "pose.json",
        &serde_json::json!({"transform": machine::io::pose_json(&truth)}).to_string(),
    );
    let no_transform = temp("bad.json", r#"{"pose": []}"#);
    let good_out = pts.with_file_name("ok.html");
    let p = pts.to_str().unwrap();
    for (args, reason) in [
        (
            vec!["--transform", pose.to_str().unwrap(), "--confidence", "1.5"],
            "--confidence 1.5",
        ),
        (
            vec!["--transform", no_transform.to_str().unwrap()],
            "no 'transform' field",
        ),
        (vec!["--transform", "/nonexistent/pose.json"], "cannot read"),
        (
            vec![
                "--transform",
                pose.to_str().unwrap(),
                "--out",
                "/nonexistent/dir/r.html",
            ],
            "cannot write",
        ),
    ] {
        let mut all = vec!["report", "--model", "bracket", "--points", p];
        all.extend(&args);
        if !args.contains(&"--out") {
            all.extend(["--out", good_out.to_str().unwrap()]);
        }
        let out = cas(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(reason), "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line: {err}"
        );
    }
    // And the good case writes the page.
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        p,
        "--transform",
        pose.to_str().unwrap(),
        "--out",
        good_out.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        data_island(&std::fs::read_to_string(&good_out).unwrap())["points_total"],
        60
    );
}
