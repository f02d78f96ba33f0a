//! `cas localize --robust`: 200 points on the bracket with 40 gross outliers through the command
//! line (the outliers named, the pose near the truth where least squares is 0.05 mm off), the
//! bounds formed on the kept points, and bad robust options as exit 2.

mod common;
use common::{cas, cas_json, cas_json_exit, points_csv, pose_of as pose, temp};
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::Model;

#[test]
fn robust_localization_through_the_command_line() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.2, 0.1, -0.1, Vector3::new(50.0, 20.0, 10.0));
    let mut rng = Rng::new(8);
    let mut m = localize::simulate::sample(&model, &truth, 240, &mut rng, 0.0, 0.002);
    for p in m.iter_mut().skip(200) {
        p.point += rng.unit_vector() * rng.range(0.5, 3.0);
    }
    let pts = temp("robust.csv", &points_csv(&m));
    let p = pts.to_str().unwrap();
    // The plain fit converges, pulled by the outliers: a warning says so and the exit status
    // is 4 (no answer to trust), where it was 0 with no hint.
    let ls = cas_json_exit(
        &["localize", "--model", "bracket", "--points", p, "--json"],
        4,
    );
    assert_eq!(ls["status"], "converged");
    let warning = ls["warnings"][0].as_str().unwrap();
    assert!(
        warning.contains("outliers") && warning.contains("--robust"),
        "{warning}"
    );
    let rb = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        p,
        "--robust",
        "tukey",
        "--confidence",
        "0.99",
        "--json",
    ]);
    let (e_ls, e_rb) = (truth.error_to(&pose(&ls)), truth.error_to(&pose(&rb)));
    assert!(e_ls.translation > 0.02, "{e_ls:?}");
    assert!(e_rb.translation < 0.003, "{e_rb:?}");
    let r = &rb["robust"];
    assert_eq!(r["kernel"], "tukey");
    let outliers: Vec<u64> = r["outliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    assert!(
        outliers.iter().filter(|&&i| i >= 200).count() >= 38,
        "{outliers:?}"
    );
    assert!(
        outliers.iter().filter(|&&i| i < 200).count() <= 3,
        "{outliers:?}"
    );
    assert_eq!(r["weights"].as_array().unwrap().len(), 240);
    assert_eq!(rb["residuals"].as_array().unwrap().len(), 240);
    assert!(r["bounds_from"].as_str().unwrap().contains("kept points"));
    assert_eq!(rb["outliers"], r["outliers"], "the top-level outliers");
    // The rms counts every point (the outliers 0.5-3 mm off); the inliers' rms is the noise
    // (σ = 0.002 mm).
    assert!(rb["rms"].as_f64().unwrap() > 0.1, "{}", rb["rms"]);
    let inliers = rb["inlier_rms"].as_f64().unwrap();
    assert!(inliers > 0.001 && inliers < 0.004, "{inliers}");
    assert!(ls["inlier_rms"].is_null(), "no weighting, no inlier rms");
    // A given scale and a distance gate, from a start near the truth (a fixed scale from a far
    // start would reject every point, and says so).
    let near_pose = truth * SE3::from_yaw_pitch_roll(1e-4, 0.0, 0.0, Vector3::new(0.01, 0.0, 0.0));
    let near = temp(
        "near.json",
        &serde_json::json!({"transform": machine::io::pose_json(&near_pose)}).to_string(),
    );
    let sc = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        p,
        "--robust",
        "tukey:0.004",
        "--max-distance",
        "0.5",
        "--init",
        near.to_str().unwrap(),
        "--json",
    ]);
    assert!((sc["robust"]["scale"].as_f64().unwrap() - 0.004).abs() < 1e-15);
    assert!(truth.error_to(&pose(&sc)).translation < 0.003);
    let t = rb["reliability"]["covariance"]["translation_bound"]
        .as_f64()
        .unwrap();
    assert!(t > 0.0 && t < 0.01, "bounds of the inliers: {t}");
    // Trim alone.
    let tr = cas_json(&[
        "localize", "--model", "bracket", "--points", p, "--trim", "0.8", "--json",
    ]);
    assert!(tr["robust"]["kernel"].is_null());
    assert_eq!(tr["robust"]["kept"], 192);
}

#[test]
fn bad_robust_options_exit_2() {
    let model = Model::catalog("bracket").unwrap();
    let m = localize::simulate::sample(&model, &SE3::identity(), 60, &mut Rng::new(2), 0.0, 0.002);
    let pts = temp("p.csv", &points_csv(&m));
    let p = pts.to_str().unwrap();
    for (extra, reason) in [
        (vec!["--robust", "bisquare"], "unknown robust kernel"),
        (vec!["--trim", "1.5"], "trim"),
        (vec!["--robust", "huber:-1"], "scale"),
        (vec!["--robust", "huber:x"], "not a number"),
        (vec!["--robust-constant", "2"], "needs --robust"),
        (
            vec!["--lock", "z,q"],
            "--lock q: a motion is one of x, y, z, rx, ry, rz",
        ),
        (vec!["--time-limit", "-1"], "--time-limit -1"),
        (vec!["--time-limit", "nan"], "--time-limit NaN"),
    ] {
        let mut args = vec!["localize", "--model", "bracket", "--points", p];
        args.extend(&extra);
        let out = cas(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(reason), "{extra:?}: {err}");
    }
}

/// Item 7 of the scan issue: an empty cloud and a cloud the gate rejects entirely are exit-2
/// errors that say what to do; a scan whose inliers lie on one plane ends `degenerate` and names
/// the three motions the plane leaves free (the outliers on the other faces are rejected).
#[test]
fn empty_all_outlier_and_too_few_inlier_scans() {
    let empty = temp(
        "empty.ply",
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    );
    let out = cas(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        empty.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("0 measurement points"), "{err}");

    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(21);
    let m = localize::simulate::sample(&model, &SE3::identity(), 120, &mut rng, 0.0, 0.0);
    // Every point 5 mm off: a 0.01 mm gate keeps none of them.
    let moved: Vec<_> = m
        .iter()
        .map(|p| {
            let mut p = p.clone();
            p.point += Vector3::new(0.0, 0.0, 5.0);
            p
        })
        .collect();
    let f = temp("all-out.csv", &points_csv(&moved));
    let out = cas(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        f.to_str().unwrap(),
        "--max-distance",
        "0.01",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("0 of 120 points kept"), "{err}");
    assert!(err.contains("widen the distance gate"), "{err}");

    // The inliers on the bottom plane z = 0 (labelled), 40 points of a table 20 mm below it.
    let mut scan: Vec<_> = m
        .iter()
        .filter(|p| p.face == "base-bottom")
        .take(30)
        .cloned()
        .collect();
    assert!(scan.len() >= 10, "{} points on base-bottom", scan.len());
    let n_in = scan.len();
    for p in m.iter().filter(|p| p.face != "base-bottom").take(40) {
        let mut p = p.clone();
        p.point.z = -20.0;
        scan.push(p);
    }
    let f = temp("one-plane.csv", &points_csv(&scan));
    let identity = temp(
        "identity.json",
        &serde_json::json!({"transform": machine::io::pose_json(&SE3::identity())}).to_string(),
    );
    let j = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        f.to_str().unwrap(),
        "--max-distance",
        "0.5",
        "--init",
        identity.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(j["status"], "degenerate", "{j}");
    let free = j["free_twists"].as_array().unwrap();
    assert_eq!(free.len(), 3, "{j}");
    // The free motions of a plane z = 0: translations in x, y and the rotation about z.
    for t in free {
        let t: Vec<f64> = t
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            t[2].abs() < 1e-9 && t[3].abs() < 1e-9 && t[4].abs() < 1e-9,
            "{t:?}"
        );
    }
    let outliers = j["outliers"].as_array().unwrap();
    assert_eq!(outliers.len(), scan.len() - n_in, "{j}");
}

/// An unlabelled scan (binary PLY) with 20% gross outliers, robust through `cas localize`: the
/// kernel's weights and the nearest-face assignment are re-decided together; the pose is within
/// 1e-3 mm / 1e-3° of the truth where least squares on the same scan is far off; every outlier
/// of the fixture plate is named, and every point has a face in `assignment`.
#[test]
fn robust_fit_of_an_unlabelled_scan() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.3, -0.2, 0.1, Vector3::new(40.0, -10.0, 5.0));
    let mut rng = Rng::new(31);
    let mut pts: Vec<Vector3<f64>> =
        localize::simulate::sample(&model, &truth, 800, &mut rng, 0.0, 0.002)
            .into_iter()
            .map(|m| m.point)
            .collect();
    // 200 outliers: 100 on a fixture plate 4 mm below the part, 100 spikes 0.5-5 mm off.
    for i in 0..200 {
        let q = if i % 2 == 0 {
            Vector3::new(rng.range(-10.0, 70.0), rng.range(-10.0, 50.0), -4.0)
        } else {
            let k = (rng.uniform() * 800.0) as usize;
            truth.inverse_act_point(&pts[k.min(799)]) + rng.unit_vector() * rng.range(0.5, 5.0)
        };
        pts.push(truth.act_point(&q));
    }
    let f = temp("robust-scan.ply", "");
    std::fs::write(&f, machine::io::write_ply(&pts)).unwrap();
    let start = truth * SE3::from_yaw_pitch_roll(0.02, -0.01, 0.015, Vector3::new(0.5, -0.3, 0.4));
    let init = temp(
        "robust-start.json",
        &serde_json::json!({"transform": machine::io::pose_json(&start)}).to_string(),
    );
    let run = |extra: &[&str], code: i32| {
        let mut args = vec![
            "localize",
            "--model",
            "bracket",
            "--points",
            f.to_str().unwrap(),
            "--init",
            init.to_str().unwrap(),
            "--json",
        ];
        args.extend(extra);
        cas_json_exit(&args, code)
    };
    let ls = run(&[], 4);
    assert!(ls["warnings"][0].as_str().unwrap().contains("outliers"));
    let rb = run(&["--robust", "tukey"], 0);
    assert_eq!(rb["warnings"], serde_json::json!([]));
    let (e_ls, e_rb) = (truth.error_to(&pose(&ls)), truth.error_to(&pose(&rb)));
    assert!(
        e_rb.translation < 1e-3 && e_rb.rotation.to_degrees() < 1e-3,
        "robust {e_rb:?}"
    );
    assert!(
        e_ls.translation > 0.05 || e_ls.rotation.to_degrees() > 0.05,
        "least squares {e_ls:?}"
    );
    let outliers: Vec<usize> = rb["outliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    // The plate points (800, 802, ...) are all outliers; at most 1% of the true points are.
    assert!(
        (800..1000).step_by(2).all(|i| outliers.contains(&i)),
        "{outliers:?}"
    );
    assert!(
        outliers.iter().filter(|&&i| i < 800).count() <= 8,
        "{outliers:?}"
    );
    assert_eq!(rb["assignment"].as_array().unwrap().len(), 1000);
    assert_eq!(rb["residuals"].as_array().unwrap().len(), 1000);
    assert_eq!(rb["robust"]["kernel"], "tukey");
}
