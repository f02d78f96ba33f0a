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

/// A scan of the bracket without faces: `n` points with noise σ and a tenth more 1-20 mm off
/// the part, as a binary PLY (machine frame), and a start near the truth.
fn scan_with_outliers(n: usize, sigma: f64) -> (SE3<f64>, std::path::PathBuf, std::path::PathBuf) {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.3, 0.1, -0.2, Vector3::new(60.0, 10.0, -5.0));
    let mut rng = Rng::new(21);
    let m = localize::simulate::sample(&model, &truth, n, &mut rng, 0.0, sigma);
    let mut pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
    for i in 0..n / 10 {
        let base = pts[(i * 7919) % n];
        pts.push(base + rng.unit_vector() * rng.range(1.0, 20.0));
    }
    let ply = temp("scan.ply", "");
    std::fs::write(&ply, machine::io::write_ply(&pts)).unwrap();
    let start = truth * SE3::from_yaw_pitch_roll(0.01, -0.01, 0.01, Vector3::new(0.3, 0.2, -0.2));
    let init = temp(
        "start.json",
        &serde_json::json!({"transform": machine::io::pose_json(&start)}).to_string(),
    );
    (truth, ply, init)
}

/// The cells of a row of the page's faces table.
fn face_row(html: &str, face: &str) -> Vec<String> {
    let open = format!("<tr><td>{face}</td>");
    let start = html.find(&open).expect("the face's row") + "<tr>".len();
    let end = start + html[start..].find("</tr>").unwrap();
    html[start..end]
        .split("</td>")
        .filter_map(|c| c.rsplit('>').next())
        .filter(|c| !c.is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn a_scan_gets_a_report_with_its_outliers_apart_and_robust_percentiles() {
    // Issue 29, item 4: `--report` on a robust fit of a scan, and `cas report` of a scan (it
    // refused points without faces).
    let sigma = 0.002;
    let (_, ply, init) = scan_with_outliers(20_000, sigma);
    let page = ply.with_file_name("scan.html");
    let j = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        ply.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--robust",
        "tukey",
        "--report",
        page.to_str().unwrap(),
        "--json",
    ]);
    let outliers = j["outliers"].as_array().unwrap().len();
    assert!((1900..=2200).contains(&outliers), "{outliers}");
    let html = std::fs::read_to_string(&page).unwrap();
    let data = data_island(&html);
    assert_eq!(data["outliers_total"], outliers);
    assert_eq!(data["points_total"], 22_000 - outliers);
    assert!(html.contains(&format!("{outliers} left out by the robust fit")));
    // The percentiles of a face with many points: Gaussian noise, so the 5 % and 95 % points
    // are ∓1.645 σ (within the sampling error of ~2,000 points) and the median 0.
    let head = "<th>5 % (mm)</th><th>median (mm)</th><th>95 % (mm)</th>";
    assert!(html.contains(head));
    let cells = face_row(&html, "base-bottom");
    let (p5, p50, p95): (f64, f64, f64) = (
        cells[6].parse().unwrap(),
        cells[7].parse().unwrap(),
        cells[8].parse().unwrap(),
    );
    assert!((p5 / (-1.645 * sigma) - 1.0).abs() < 0.15, "{cells:?}");
    assert!((p95 / (1.645 * sigma) - 1.0).abs() < 0.15, "{cells:?}");
    assert!(p50.abs() < 0.3 * sigma, "{cells:?}");
    // `cas report` of the same scan and result: the same split.
    let result = temp("result.json", &j.to_string());
    let again = ply.with_file_name("again.html");
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        ply.to_str().unwrap(),
        "--transform",
        result.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d2 = data_island(&std::fs::read_to_string(&again).unwrap());
    assert_eq!(d2["outliers_total"], outliers);
    assert_eq!(d2["points_total"], data["points_total"]);
    // A pose alone: every point at its nearest face, none left out.
    let pose_only = temp(
        "pose.json",
        &serde_json::json!({"transform": j["transform"]}).to_string(),
    );
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        ply.to_str().unwrap(),
        "--transform",
        pose_only.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let d3 = data_island(&std::fs::read_to_string(&again).unwrap());
    assert_eq!(
        (d3["points_total"].as_u64(), d3["outliers_total"].as_u64()),
        (Some(22_000), Some(0))
    );
    // An outlier index beyond the points: bad input naming the file.
    let bad = temp(
        "bad.json",
        &serde_json::json!({"transform": j["transform"], "outliers": [22_000]}).to_string(),
    );
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        ply.to_str().unwrap(),
        "--transform",
        bad.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.json") && err.contains("outliers"),
        "{err}"
    );
}
