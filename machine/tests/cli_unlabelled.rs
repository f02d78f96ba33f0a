//! `cas localize` with points that do not name their face: a CSV without a `face` column and
//! one with some faces empty, localized from a start a degree off, against the same points with
//! their faces; the assignment reported per face and per point; the commands that need labels
//! say so (localization takes them with every algorithm).

mod common;
use common::{cas, cas_json, points_csv, pose_of as pose, temp};
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;
use serde_json::json;
use surfaces::Model;

#[test]
fn unlabelled_points_through_the_command_line() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.2, 0.1, -0.1, Vector3::new(50.0, 20.0, 10.0));
    let m = localize::simulate::sample(&model, &truth, 250, &mut Rng::new(4), 0.0, 0.002);
    let labelled = temp("labelled.csv", &points_csv(&m));
    let mut bare = String::from("x,y,z\n");
    let mut mixed = String::from("x,y,z,face\n");
    for (i, p) in m.iter().enumerate() {
        bare += &format!("{:?},{:?},{:?}\n", p.point.x, p.point.y, p.point.z);
        let face = if i % 3 == 0 { p.face.as_str() } else { "" };
        mixed += &format!("{:?},{:?},{:?},{face}\n", p.point.x, p.point.y, p.point.z);
    }
    let init = truth * SE3::from_yaw_pitch_roll(0.01, -0.01, 0.01, Vector3::new(0.5, -0.5, 0.5));
    let init_file = temp(
        "init.json",
        &json!({"transform": machine::io::pose_json(&init)}).to_string(),
    );
    let i = init_file.to_str().unwrap();
    let want = pose(&cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        labelled.to_str().unwrap(),
        "--init",
        i,
        "--json",
    ]));
    for (name, text) in [("bare.csv", bare), ("mixed.csv", mixed)] {
        let f = temp(name, &text);
        let j = cas_json(&[
            "localize",
            "--model",
            "bracket",
            "--points",
            f.to_str().unwrap(),
            "--init",
            i,
            "--json",
        ]);
        let d = want.error_to(&pose(&j));
        assert!(d.translation < 1e-6 && d.rotation < 1e-8, "{name}: {d:?}");
        let faces: Vec<&str> = j["assignment"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_str().unwrap())
            .collect();
        assert_eq!(faces.len(), 250);
        let right = faces.iter().zip(&m).filter(|(a, p)| **a == p.face).count();
        assert!(right >= 245, "{name}: {right}/250 on their sampled face");
        let total: u64 = j["assignment_counts"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(total, 250);
        assert_eq!(j["residuals"].as_array().unwrap().len(), 250);
    }
}

#[test]
fn commands_that_need_labels_say_so() {
    let f = temp(
        "bare.csv",
        "x,y,z\n1,2,3\n4,5,6\n7,8,9\n1,1,1\n2,2,2\n3,3,4\n",
    );
    let p = f.to_str().unwrap();
    for args in [
        vec!["inspect", "--model", "bracket", "--points", p],
        vec!["hybrid", "--model", "bracket", "--points", p],
    ] {
        let out = cas(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("x,y,z,face"), "{args:?}: {err}");
    }
}

#[test]
fn a_scan_without_a_start_through_the_command_line() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(-2.2, 0.9, 2.8, Vector3::new(-150.0, 90.0, 40.0));
    let m = localize::simulate::sample(&model, &truth, 200, &mut Rng::new(12), 0.0, 0.002);
    let mut xyz = String::new();
    for p in &m {
        xyz += &format!("{:?} {:?} {:?}\n", p.point.x, p.point.y, p.point.z);
    }
    let f = temp("scan.xyz", &xyz);
    let j = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        f.to_str().unwrap(),
        "--global",
        "--json",
    ]);
    let e = truth.error_to(&pose(&j));
    assert!(e.translation < 3e-3 && e.rotation < 1e-4, "{e:?}");
    assert_eq!(j["global"]["ambiguous"], false);
    assert_ne!(j["status"], "ambiguous");
    assert!(!j["global"]["candidates"].as_array().unwrap().is_empty());
}

/// 10⁵ unlabelled points on the bracket through `cas localize` from a start a degree off, as a
/// whole process: a measurement, printed. `cargo test --release -p machine --test
/// cli_unlabelled -- --ignored --nocapture`
#[test]
#[ignore = "a measurement (10^5 unlabelled points): run with --ignored --nocapture"]
fn hundred_thousand_unlabelled_points() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.2, 0.1, -0.1, Vector3::new(50.0, 20.0, 10.0));
    // POINTS=1000000 for a million.
    let n: usize = std::env::var("POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let m = localize::simulate::sample(&model, &truth, n, &mut Rng::new(3), 0.0, 0.002);
    let pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
    let f = temp("big.ply", "");
    std::fs::write(&f, machine::io::write_ply(&pts)).unwrap();
    let init = truth * SE3::from_yaw_pitch_roll(0.01, -0.01, 0.01, Vector3::new(0.5, -0.5, 0.5));
    let init = temp(
        "init.json",
        &json!({"transform": machine::io::pose_json(&init)}).to_string(),
    );
    let t = std::time::Instant::now();
    let j = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        f.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--json",
    ]);
    let e = truth.error_to(&pose(&j));
    eprintln!(
        "{n} unlabelled points (binary PLY): cas localize {:.2} s whole process, error {:.1e} mm / {:.1e} rad, {} assignment rounds",
        t.elapsed().as_secs_f64(),
        e.translation,
        e.rotation,
        j["assignment_rounds"]
    );
}
