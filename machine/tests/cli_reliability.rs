//! `cas localize --confidence C`: the `reliability` and `faces` fields of the contract, and exit
//! status 3 when a bound misses `--require-translation` / `--require-rotation-deg` or a face's
//! profile zone exceeds its tolerance (the bracket's faces: 0.02, its bore 0.01).

mod common;
use common::{cas, points_csv, temp};

use lie::random::Rng;
use lie::SE3;
use localize::simulate::sample;
use machine::io::pose_json;
use nalgebra::Vector3;
use serde_json::{json, Value};
use std::path::PathBuf;
use surfaces::Model;

fn setup(sigma: f64) -> (PathBuf, PathBuf) {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.1, 0.2, Vector3::new(200.0, 100.0, 30.0));
    let mut rng = Rng::new(9);
    let m = sample(&model, &truth, 70, &mut rng, 0.0, sigma);
    let csv = points_csv(&m);
    let init = json!({"transform": pose_json(&(truth * SE3::from_translation(Vector3::new(1.0, -1.0, 0.5))))});
    (
        temp("points.csv", &csv),
        temp("init.json", &init.to_string()),
    )
}

/// A run on 70 points with noise σ = 0.001 (every face within its tolerance).
fn run(extra: &[&str]) -> (Option<i32>, Value, String) {
    run_with(0.001, extra)
}

fn run_with(sigma: f64, extra: &[&str]) -> (Option<i32>, Value, String) {
    let (points, init) = setup(sigma);
    let mut args = vec![
        "localize",
        "--model",
        "bracket",
        "--points",
        points.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--json",
    ];
    args.extend(extra);
    let out = cas(&args);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let v = serde_json::from_str(&stdout).unwrap_or(Value::Null);
    (
        out.status.code(),
        v,
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn confidence_adds_the_reliability_and_face_fields() {
    let (code, v, err) = run(&["--confidence", "0.99"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(v["faces"]
        .as_array()
        .unwrap()
        .iter()
        .all(|f| f["within_tolerance"] == true));
    let r = &v["reliability"];
    assert_eq!(r["confidence"], 0.99);
    assert_eq!(r["dof"], 64);
    for method in ["f_test", "covariance"] {
        let b = &r[method];
        for f in ["translation_bound", "rotation_bound_deg"] {
            let x = b[f].as_f64().unwrap();
            assert!(x > 0.0 && x < 1.0, "{method}.{f} = {x}");
        }
        for f in ["worst_translation_direction", "worst_rotation_axis"] {
            let d: Vec<f64> = b[f]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert_eq!(d.len(), 3);
            assert!(((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 1.0).abs() < 1e-9);
        }
    }
    let m = r["covariance"]["matrix"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    assert!(m.iter().all(|row| row.as_array().unwrap().len() == 6));
    let faces = v["faces"].as_array().unwrap();
    assert!(!faces.is_empty());
    let mut total = 0;
    for f in faces {
        for k in ["min", "max", "form_zone", "profile_zone"] {
            assert!(f[k].as_f64().is_some(), "{k}");
        }
        let (min, max) = (f["min"].as_f64().unwrap(), f["max"].as_f64().unwrap());
        assert!((f["form_zone"].as_f64().unwrap() - (max - min)).abs() < 1e-12);
        assert!(
            (f["profile_zone"].as_f64().unwrap() - 2.0 * min.abs().max(max.abs())).abs() < 1e-12
        );
        total += f["points"].as_u64().unwrap();
        assert!(f["id"].as_str().is_some());
    }
    assert_eq!(
        total, 70,
        "every point is on a finished face of the bracket"
    );
    // Without --confidence the fields are absent.
    let (_, v, _) = run(&[]);
    assert!(v.get("reliability").is_none() && v.get("faces").is_none());
    // σ = 0.01 against tolerances of 0.02: faces beyond their zone, exit 3 (it was 0 while the
    // text said OUT OF TOLERANCE).
    let (code, v, err) = run_with(0.01, &["--confidence", "0.99"]);
    let beyond: Vec<&str> = v["faces"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| {
            let (min, max) = (f["min"].as_f64().unwrap(), f["max"].as_f64().unwrap());
            let tolerance = if f["id"] == "bore" { 0.01 } else { 0.02 };
            2.0 * min.abs().max(max.abs()) > tolerance
        })
        .map(|f| f["id"].as_str().unwrap())
        .collect();
    assert!(!beyond.is_empty(), "{v}");
    assert_eq!(code, Some(3), "{beyond:?} {err}");
}

#[test]
fn a_missed_requirement_exits_3_after_printing_the_result() {
    let (code, v, _) = run(&["--require-translation", "1e-6"]);
    assert_eq!(code, Some(3));
    assert_eq!(v["reliability"]["requirements_met"], false);
    assert!(v["transform"].is_array(), "the result is printed first");
    let (code, _, _) = run(&["--require-rotation-deg", "1e-7"]);
    assert_eq!(code, Some(3));
    let (code, v, _) = run(&["--require-translation", "5", "--require-rotation-deg", "5"]);
    assert_eq!(code, Some(0));
    assert_eq!(v["reliability"]["requirements_met"], true);
    assert_eq!(
        v["reliability"]["confidence"], 0.99,
        "requirements imply 0.99"
    );
    for bad in [
        ["--confidence", "1.5"],
        ["--confidence", "0"],
        ["--require-translation", "-1"],
    ] {
        let (code, _, err) = run(&bad);
        assert_eq!(code, Some(2), "{bad:?}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn symmetric_results_get_bounds_on_the_determined_directions() {
    // Points on one finished plane (G0 = SE(2)) far from the patch's parameter box along G0
    // after localization from the default start: the bounds must not see the patch's edges.
    let model = Model::catalog("one-finished-plane").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.7, 0.02, -0.01, Vector3::new(300.0, -200.0, 15.0));
    let only_bottom = Model::new("b", "mm", vec![model.face("s1").unwrap().clone()]).unwrap();
    let mut rng = Rng::new(4);
    let m = sample(&only_bottom, &truth, 30, &mut rng, 0.0, 0.01);
    let csv = points_csv(&m);
    let points = temp("plane.csv", &csv);
    let out = cas(&[
        "localize",
        "--model",
        "one-finished-plane",
        "--points",
        points.to_str().unwrap(),
        "--algorithm",
        "sfsl",
        "--confidence",
        "0.99",
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    // σ = 0.01 against s1's tolerance 0.03: the exit status says whether the zone holds.
    let f = &v["faces"][0];
    let zone = 2.0
        * f["min"]
            .as_f64()
            .unwrap()
            .abs()
            .max(f["max"].as_f64().unwrap().abs());
    assert_eq!(
        out.status.code(),
        Some(if zone > 0.03 { 3 } else { 0 }),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = &v["reliability"];
    assert_eq!(r["determined_only"], true);
    assert_eq!(r["dof"], 27);
    // σ̂ from 30 points with σ = 0.01: the residuals are the plane's, not an edge's.
    let sigma = r["covariance"]["sigma"].as_f64().unwrap();
    assert!(sigma > 0.005 && sigma < 0.02, "σ̂ = {sigma}");
    assert!(r["covariance"]["translation_bound"].as_f64().unwrap() < 0.1);
}
