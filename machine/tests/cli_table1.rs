//! The paper's Table 1 through `cas localize`, against the library and against the table: the
//! command line and `symmetric_localize` take the same path (same status, iterations and pose to
//! the last digit printed), FSL diverges, TSL reaches the printed false configuration and STSL the
//! printed one short of the truth, bounded FSL and SFSL the truth.

mod common;
use common::*;
use lie::SE3;
use machine::io::{parse_pose, pose_json};
use serde_json::{json, Value};
use symmetric::paper::{section4_measurements, section4_problem, section4_truth, TABLE_1};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

/// max |Δ| over the third column of R and over p (the configuration modulo G0).
fn modulo_g0(g: &SE3<f64>, row: &str) -> (f64, f64) {
    let printed = TABLE_1
        .iter()
        .find(|r| r.algorithm == row)
        .and_then(|r| r.matrix())
        .unwrap();
    let h = g.to_homogeneous();
    let (mut axis, mut p): (f64, f64) = (0.0, 0.0);
    for i in 0..3 {
        axis = axis.max((h[(i, 2)] - printed[(i, 2)]).abs());
        p = p.max((h[(i, 3)] - printed[(i, 3)]).abs());
    }
    (axis, p)
}

#[test]
fn every_row_of_table_1_through_cas_equals_the_library_and_the_paper() {
    let points = temp("section4.csv", &points_csv(&section4_measurements()));
    let identity = temp(
        "identity.json",
        &json!({"transform": pose_json(&SE3::identity())}).to_string(),
    );
    let problem = section4_problem().unwrap();
    let truth = section4_truth();
    for (row, alg, ball) in [
        ("TSL", Algorithm::Tsl, None),
        ("FSL", Algorithm::Fsl, None),
        ("STSL", Algorithm::Stsl, None),
        ("FSL with bound constraints", Algorithm::Fsl, Some(10.0)),
        ("SFSL", Algorithm::Sfsl, None),
    ] {
        let mut args = vec![
            "localize".to_string(),
            "--model".into(),
            "paraboloid".into(),
            "--points".into(),
            points.to_str().unwrap().into(),
            "--init".into(),
            identity.to_str().unwrap().into(),
            "--tolerance".into(),
            "1e-6".into(),
            "--algorithm".into(),
            alg.as_str().into(),
            "--json".into(),
        ];
        if let Some(a) = ball {
            args.extend(["--ball-radius".into(), a.to_string()]);
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = cas(&refs);
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        // The library with the paper's δ.
        let mut o = SymmetricOptions::default().with_ball_radius(ball);
        o.local.relative_decrease = 1e-6;
        let lib = symmetric_localize(&problem, alg, &SE3::identity(), &o, None).unwrap();
        // Exit 0 for the rows that converge, 4 for those that do not (FSL diverges).
        let settled =
            lib.run.status.is_converged() || lib.run.status == localize::Status::Degenerate;
        assert_eq!(
            out.status.code(),
            Some(if settled { 0 } else { 4 }),
            "{row}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(v["status"], lib.run.status.as_str(), "{row}");
        assert_eq!(v["iterations"], lib.run.iterations, "{row}");
        let last = parse_pose(&json!({"transform": v["last_iterate"]}).to_string(), "out").unwrap();
        let e = last.error_to(&lib.run.pose);
        assert!(
            e.rotation < 1e-12 && e.translation < 1e-9,
            "{row}: cas and library differ by {e:?}"
        );
        let rep = parse_pose(&v.to_string(), "out").unwrap();
        let e = rep.error_to(&lib.representative);
        assert!(
            e.rotation < 1e-12 && e.translation < 1e-9,
            "{row}: representatives differ by {e:?}"
        );
        // Against the paper.
        match row {
            "FSL" => assert_eq!(v["status"], "diverged"),
            "TSL" | "STSL" => {
                assert_eq!(v["status"], "converged", "{row}");
                let (axis, p) = modulo_g0(&last, row);
                assert!(axis < 5e-4 && p < 5e-3, "{row}: axis {axis:.1e}, p {p:.1e}");
                if row == "TSL" {
                    // False convergence: the axis flipped.
                    assert!(
                        lib.distance_to(&truth).rotation > 3.0,
                        "TSL converges falsely"
                    );
                }
            }
            _ => {
                assert_eq!(v["status"], "converged", "{row}");
                let d = lib.distance_to(&truth);
                assert!(d.rotation < 1e-6 && d.translation < 1e-6, "{row}: {d:?}");
                let (axis, p) = modulo_g0(&rep, row);
                assert!(axis < 1e-4 && p < 1e-4, "{row}: axis {axis:.1e}, p {p:.1e}");
            }
        }
    }
}
