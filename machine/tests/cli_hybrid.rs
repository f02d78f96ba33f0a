//! `cas hybrid` and `cas inspect`: results (including infeasible ones) are printed with their
//! status and the violated faces; the exit status follows the policy of every subcommand (0
//! satisfactory, 3 out of tolerance, insufficient allowance or infeasible, 4 a stage that did not
//! converge).

mod common;
use common::{cas, cas_exit_json, cas_json_exit, points_csv, temp};

use envelope::simulate::{measurements, Sampling};
use envelope::thesis::{blade_example_4_3_3, exact_pose, initial_pose};
use lie::SE3;
use machine::io::pose_json;
use nalgebra::Vector3;
use serde_json::{json, Value};
use surfaces::Model;

#[test]
fn hybrid_reports_satisfactory_and_infeasible_results_with_their_exit_status() {
    let init = temp(
        "init.json",
        &json!({"transform": pose_json(&initial_pose().unwrap())}).to_string(),
    );
    let model = Model::catalog("one-finished-plane").unwrap();
    for (extra, status) in [(0.3, None), (-0.5, Some("insufficient_allowance"))] {
        let s = Sampling::new(30, 70, extra, 0.0, 0.002);
        let pts = temp(
            &format!("p{extra}.csv"),
            &points_csv(&measurements(&model, &exact_pose(), &s, 3)),
        );
        let (code, v) = cas_exit_json(&[
            "hybrid",
            "--model",
            "one-finished-plane",
            "--points",
            pts.to_str().unwrap(),
            "--init",
            init.to_str().unwrap(),
            "--json",
        ]);
        // 0.5 mm of stock missing below a 0.3 allowance: out of tolerance (3); else 0.
        assert_eq!(code, if status.is_some() { 3 } else { 0 }, "{v}");
        for k in [
            "representative",
            "transform",
            "status",
            "free_twists",
            "faces",
        ] {
            assert!(v.get(k).is_some(), "{k}");
        }
        assert_eq!(v["free_twists"].as_array().unwrap().len(), 3);
        let faces = v["faces"].as_array().unwrap();
        assert_eq!(faces.len(), 4);
        for f in faces {
            for k in ["id", "role", "points", "min", "max", "zone", "met"] {
                assert!(f.get(k).is_some(), "{k}");
            }
            assert!(f.get("tolerance").is_some() || f.get("allowance").is_some());
        }
        match status {
            Some(s) => {
                assert_eq!(v["status"], s);
                assert!(v["violated"].as_array().unwrap().iter().any(|x| x == "u1"));
            }
            None => {
                assert_eq!(v["status"], "satisfactory", "{v}");
                assert!(v["min_clearance"].as_f64().unwrap() >= -1e-9);
            }
        }
    }
    // The blade of Example 4.3.3 with t = 0.02: no satisfactory transformation.
    let blade = blade_example_4_3_3(0.02).unwrap();
    let mpath = temp("blade.json", &blade.to_json_string());
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.1, 0.2, Vector3::new(150.0, -80.0, 40.0));
    let s = Sampling::new(150, 100, 0.2, 0.02, 0.01);
    let pts = temp(
        "blade.csv",
        &points_csv(&measurements(&blade, &truth, &s, 433)),
    );
    let binit = temp(
        "binit.json",
        &json!({"transform": pose_json(&truth)}).to_string(),
    );
    let v = cas_json_exit(
        &[
            "hybrid",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            pts.to_str().unwrap(),
            "--init",
            binit.to_str().unwrap(),
            "--json",
        ],
        3,
    );
    assert_eq!(v["status"], "infeasible");
    assert!(!v["violated"].as_array().unwrap().is_empty());
}

#[test]
fn inspect_gives_zones_by_either_method() {
    let model = Model::catalog("two-finished-planes").unwrap();
    // σ = 0.01 on faces toleranced 0.03: 40 points spread beyond it (exit 3).
    let s = Sampling::new(40, 10, 0.0, 0.0, 0.01);
    let pts = temp(
        "two.csv",
        &points_csv(&measurements(&model, &exact_pose(), &s, 5)),
    );
    let (code, ls) = cas_exit_json(&[
        "inspect",
        "--model",
        "two-finished-planes",
        "--points",
        pts.to_str().unwrap(),
        "--json",
    ]);
    let (mm_code, mm) = cas_exit_json(&[
        "inspect",
        "--model",
        "two-finished-planes",
        "--points",
        pts.to_str().unwrap(),
        "--method",
        "minimax",
        "--json",
    ]);
    let sum = |v: &Value| -> f64 {
        v["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["profile_zone"].as_f64().unwrap())
            .sum()
    };
    assert_eq!(
        ls["faces"].as_array().unwrap().len(),
        2,
        "the finished faces only"
    );
    assert!(sum(&mm) <= sum(&ls) + 1e-12, "{} vs {}", sum(&mm), sum(&ls));
    for (code, v) in [(code, &ls), (mm_code, &mm)] {
        let beyond = v["faces"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["profile_zone"].as_f64().unwrap() > 0.03);
        assert!(beyond, "{v}");
        assert_eq!(code, 3, "a zone beyond the catalog's 0.03: {v}");
    }
}

#[test]
fn the_hybrid_default_gives_the_balanced_pose_whatever_the_probe_layout() {
    // A block with a finished top and four sides carrying a uniform 2.0 of stock (allowance
    // 1.5), 15 random points per side: `cas hybrid`'s default ends at the pose that leaves the
    // same stock everywhere, for every layout; the printed Σ d² (--envelopment surface) does not.
    let (model, truth, sampling) = envelope::simulate::uniform_stock().unwrap();
    let model_path = temp("block.json", &model.to_json_string());
    let mut worst_printed: f64 = 0.0;
    for seed in 0..8 {
        let pts = measurements(&model, &truth, &sampling, seed);
        let p = temp("block.csv", &points_csv(&pts));
        let run = |extra: &[&str]| {
            let mut args = vec![
                "hybrid",
                "--model",
                model_path.to_str().unwrap(),
                "--points",
                p.to_str().unwrap(),
                "--json",
            ];
            args.extend(extra);
            let out = cas(&args);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            (
                v["status"].clone(),
                machine::io::parse_pose(&v.to_string(), "out").unwrap(),
            )
        };
        let (status, pose) = run(&[]);
        assert_eq!(status, "satisfactory");
        let e = truth.error_to(&pose);
        assert!(
            e.rotation.to_degrees() < 0.05 && e.translation < 0.01,
            "seed {seed}: {:.4}° {:.4} mm",
            e.rotation.to_degrees(),
            e.translation
        );
        let (_, printed) = run(&["--envelopment", "surface"]);
        worst_printed = worst_printed.max(truth.error_to(&printed).rotation.to_degrees());
    }
    eprintln!("--envelopment surface: up to {worst_printed:.3}° from the balanced pose");
    assert!(
        worst_printed > 0.05,
        "the printed objective should show the layout dependence"
    );
}

/// Issue 24: a stage that did not converge is visible in `cas hybrid --json` and
/// `cas inspect --json`. On a thesis example every stage converges (the library's test checks
/// the pose against the exact one); with one iteration per stage the same stages end
/// `max_iterations` and `converged` is false.
#[test]
fn stages_that_did_not_converge_are_visible_in_hybrid_and_inspect() {
    let init = temp(
        "sinit.json",
        &json!({"transform": pose_json(&initial_pose().unwrap())}).to_string(),
    );
    let model = Model::catalog("two-finished-planes").unwrap();
    let s = Sampling::new(30, 70, 0.3, 0.0, 0.002);
    let pts = temp(
        "stages.csv",
        &points_csv(&measurements(&model, &exact_pose(), &s, 3)),
    );
    for method in ["ls", "minimax"] {
        let run = |extra: &[&str]| {
            let mut args = vec![
                "hybrid",
                "--model",
                "two-finished-planes",
                "--points",
                pts.to_str().unwrap(),
                "--init",
                init.to_str().unwrap(),
                "--method",
                method,
                "--json",
            ];
            args.extend(extra);
            cas_exit_json(&args)
        };
        let (code, full) = run(&[]);
        assert_eq!(code, 0, "{full}");
        let stages = full["stages"].as_array().unwrap();
        let names: Vec<&str> = stages
            .iter()
            .map(|s| s["stage"].as_str().unwrap())
            .collect();
        let expected: &[&str] = if method == "ls" {
            &["fit", "machinability", "envelopment"]
        } else {
            &["fit", "minimum zone", "machinability", "envelopment"]
        };
        assert_eq!(names, expected, "{method}");
        for st in stages {
            assert_eq!(st["status"], "converged", "{method}: {st}");
            assert_ne!(st["reason"], "no_descent");
        }
        assert_eq!(full["converged"], true);
        let (code, cut) = run(&["--max-iterations", "1"]);
        assert_eq!(cut["converged"], false, "{method}: {cut}");
        assert_eq!(code, 4, "a stage that did not converge");
        assert!(
            cut["stages"]
                .as_array()
                .unwrap()
                .iter()
                .any(|s| s["status"] == "max_iterations"),
            "{method}: {}",
            cut["stages"]
        );
    }
    for method in ["ls", "minimax"] {
        let run = |extra: &[&str]| {
            let mut args = vec![
                "inspect",
                "--model",
                "two-finished-planes",
                "--points",
                pts.to_str().unwrap(),
                "--method",
                method,
                "--json",
            ];
            args.extend(extra);
            cas_exit_json(&args)
        };
        let (_, full) = run(&[]);
        let n = if method == "ls" { 1 } else { 2 };
        assert_eq!(full["stages"].as_array().unwrap().len(), n, "{full}");
        let (code, cut) = run(&["--max-iterations", "1"]);
        assert_eq!(cut["converged"], false, "{method}: {cut}");
        assert_eq!(code, 4, "inspect {method}: a stage that did not converge");
        eprintln!("inspect {method}: {} / {}", full["stages"], cut["stages"]);
    }
}
