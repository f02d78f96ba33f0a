//! `cas localize` with the symmetric algorithms: `free_twists` is a basis of G0 for every
//! Fig. 4.1 feature and §4.2 combination, `--symmetry none` reports the same motions as
//! degenerate, a divergent run (FSL on the paper's Section 4 data) exits 0 with
//! `"status": "diverged"`, and bad symmetric options exit 2.

mod common;
use common::{cas, cas_json, cas_json_exit, points_csv, temp};

use lie::random::Rng;
use lie::{Subalgebra, Twist, SE3};
use localize::{Measurement, Problem};
use machine::io::pose_json;
use nalgebra::{Vector3, Vector6};
use serde_json::{json, Value};
use symmetric::features::{catalog, perturb, sample};

fn twist(v: &Value) -> Twist<f64> {
    let a: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Twist::from_vector(&Vector6::from_column_slice(&a))
}

#[test]
fn free_twists_are_a_basis_of_g0_for_every_feature() {
    let mut rng = Rng::new(17);
    for f in catalog().unwrap() {
        let model = temp(&format!("{}.json", f.name), &f.model.to_json_string());
        let truth = SE3::from_yaw_pitch_roll(-0.4, 0.2, 0.6, Vector3::new(-80.0, 40.0, 120.0));
        let pts = sample(&f.model, 20, &mut rng);
        let mut csv = String::from("x,y,z,face\n");
        let mut m = Vec::new();
        for (p, face) in &pts {
            let y = truth.act_point(p);
            csv.push_str(&format!("{:.17},{:.17},{:.17},{face}\n", y.x, y.y, y.z));
            m.push(Measurement::new(y, face.as_str()));
        }
        let points = temp(&format!("{}.csv", f.name), &csv);
        let init = temp(
            &format!("{}-init.json", f.name),
            &json!({"transform": pose_json(&perturb(&truth, 0.02, 0.5, &mut rng))}).to_string(),
        );
        let (mp, pp, ip) = (
            model.to_str().unwrap(),
            points.to_str().unwrap(),
            init.to_str().unwrap(),
        );
        // The expected G0, independently of the command line: from the library's problem.
        let problem = Problem::new(f.model.clone(), &m).unwrap();
        let g0 = problem.symmetry();
        for alg in ["sfsl", "fsl"] {
            let v = cas_json(&[
                "localize",
                "--model",
                mp,
                "--points",
                pp,
                "--init",
                ip,
                "--algorithm",
                alg,
                "--json",
            ]);
            assert_eq!(v["status"], "converged", "{} {alg}: {v}", f.name);
            let free: Vec<Twist<f64>> = v["free_twists"]
                .as_array()
                .unwrap()
                .iter()
                .map(twist)
                .collect();
            assert_eq!(free.len(), f.g0_dim, "{} {alg}", f.name);
            assert_eq!(v["g0_dim"], f.g0_dim, "{}", f.name);
            if !free.is_empty() {
                let s = Subalgebra::span(&free, problem.length_scale()).unwrap();
                assert!(
                    s.same_subspace(g0),
                    "{}: free_twists do not span G0",
                    f.name
                );
            }
            assert!(v["rms"].as_f64().unwrap() < 1e-8, "{} {alg}: {v}", f.name);
        }
        if f.g0_dim > 0 {
            let v = cas_json(&[
                "localize",
                "--model",
                mp,
                "--points",
                pp,
                "--init",
                ip,
                "--algorithm",
                "sfsl",
                "--symmetry",
                "none",
                "--json",
            ]);
            assert_eq!(v["status"], "degenerate", "{}", f.name);
            assert_eq!(
                v["free_twists"].as_array().unwrap().len(),
                f.g0_dim,
                "{}",
                f.name
            );
        }
    }
}

#[test]
fn divergence_is_printed_with_exit_4_and_bad_symmetric_options_are_errors() {
    let csv = points_csv(&symmetric::paper::section4_measurements());
    let points = temp("section4.csv", &csv);
    let identity = temp(
        "identity.json",
        &json!({"transform": pose_json(&SE3::identity())}).to_string(),
    );
    let (pp, ip) = (points.to_str().unwrap(), identity.to_str().unwrap());
    let base = [
        "localize",
        "--model",
        "paraboloid",
        "--points",
        pp,
        "--init",
        ip,
        "--tolerance",
        "1e-6",
    ];
    let mut args = base.to_vec();
    args.extend(["--algorithm", "fsl", "--json"]);
    // The result is printed, and the exit status says it is no answer.
    let v = cas_json_exit(&args, 4);
    assert_eq!(v["status"], "diverged");
    let mut args = base.to_vec();
    args.extend(["--algorithm", "sfsl", "--json"]);
    let v = cas_json(&args);
    assert_eq!(v["status"], "converged");
    assert_eq!(v["free_twists"].as_array().unwrap().len(), 1);
    for (extra, needle) in [
        (
            vec!["--algorithm", "sfsl", "--ball-radius", "-1"],
            "ball radius",
        ),
        (
            vec!["--algorithm", "sfsl", "--ball-radius", "nan"],
            "ball radius",
        ),
        (
            vec!["--algorithm", "hong-tan", "--ball-radius", "2"],
            "--ball-radius",
        ),
        (vec!["--algorithm", "tsl", "--global"], "--global"),
        (
            vec!["--algorithm", "sfsl", "--symmetry", "some"],
            "symmetry",
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(extra.iter());
        let out = cas(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{extra:?}: {err}");
    }
}
