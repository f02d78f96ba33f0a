//! The `cas` command line: `cas model`, `cas localize` with JSON output, and each bad input of the
//! contract (exit status 2, a one-line message naming the file, the line and the problem).

mod common;
use common::{cas, temp, BRACKET_FACES};

use lie::test_utils::Rng;
use lie::SE3;
use nalgebra::Vector3;
use serde_json::Value;
use std::path::PathBuf;
use surfaces::Model;

/// Exact points of the given faces moved by `truth`, as a points CSV.
fn points_csv(
    model: &Model,
    truth: &SE3<f64>,
    faces: &[&str],
    per_face: usize,
    seed: u64,
) -> String {
    let mut rng = Rng::new(seed);
    let mut s = String::from("# generated\nx,y,z,face\n");
    for f in faces {
        let face = model.face(f).unwrap();
        let d = face.domain();
        for _ in 0..per_face {
            let y = truth.act_point(&face.point(
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            ));
            s.push_str(&format!("{:.17},{:.17},{:.17},{f}\n", y.x, y.y, y.z));
        }
    }
    s
}

fn model_file(name: &str) -> (Model, PathBuf) {
    let m = Model::catalog(name).unwrap();
    let p = temp(&format!("{name}.json"), &m.to_json_string());
    (m, p)
}

#[test]
fn model_list_and_print() {
    let out = cas(&["model", "--list"]);
    assert!(out.status.success());
    let names = String::from_utf8(out.stdout).unwrap();
    assert!(names.lines().any(|l| l == "turbine-blade") && names.lines().count() == 6);
    let out = cas(&["model", "bracket"]);
    assert!(out.status.success());
    let m = Model::from_json_str(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
    assert_eq!(m.name(), "bracket");
    let out = cas(&["model", "nope"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn localize_json_output_has_the_contract_fields() {
    let (model, mpath) = model_file("bracket");
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.1, 0.15, Vector3::new(300.0, 150.0, 40.0));
    let csv = points_csv(
        &model,
        &truth,
        &[
            "base-bottom",
            "upright-back",
            "left-base",
            "base-top",
            "bore",
            "base-end",
        ],
        8,
        1,
    );
    let ppath = temp("bracket.csv", &csv);
    // Start 20° away, through --init.
    let start = truth
        * SE3::from_axis_angle(
            &Vector3::new(1.0, 1.0, 0.0),
            0.35,
            Vector3::new(3.0, 0.0, -2.0),
        )
        .unwrap();
    let init = temp(
        "init.json",
        &serde_json::json!({"transform": machine::io::pose_json(&start), "note": "any object"})
            .to_string(),
    );
    for algorithm in ["hong-tan", "variational", "tangent", "icp"] {
        let out = cas(&[
            "localize",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            ppath.to_str().unwrap(),
            "--init",
            init.to_str().unwrap(),
            "--algorithm",
            algorithm,
            "--max-iterations",
            "2000",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).expect("exactly one JSON object");
        for k in [
            "transform",
            "algorithm",
            "status",
            "iterations",
            "objective",
            "rms",
            "free_twists",
            "residuals",
        ] {
            assert!(v.get(k).is_some(), "missing {k}");
        }
        assert_eq!(v["algorithm"], algorithm);
        assert_eq!(v["status"], "converged");
        assert_eq!(v["residuals"].as_array().unwrap().len(), 48);
        let g = machine::io::parse_pose(&v.to_string(), "out").unwrap();
        let e = truth.error_to(&g);
        assert!(
            e.rotation < 1e-8 && e.translation < 1e-6,
            "{algorithm}: {e:?}"
        );
    }
    // The readable summary.
    let out = cas(&[
        "localize",
        "--model",
        mpath.to_str().unwrap(),
        "--points",
        ppath.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("status      converged"));
}

#[test]
fn global_localization_from_the_command_line() {
    let (model, mpath) = model_file("turbine-blade");
    let truth = SE3::from_yaw_pitch_roll(2.5, 0.9, -2.0, Vector3::new(-100.0, 80.0, 300.0));
    let faces: Vec<String> = model.faces().iter().map(|f| f.id().to_string()).collect();
    let refs: Vec<&str> = faces.iter().map(String::as_str).collect();
    let ppath = temp("blade.csv", &points_csv(&model, &truth, &refs, 5, 2));
    let out = cas(&[
        "localize",
        "--model",
        mpath.to_str().unwrap(),
        "--points",
        ppath.to_str().unwrap(),
        "--global",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = truth.error_to(&machine::io::parse_pose(&v.to_string(), "out").unwrap());
    assert!(e.rotation < 1e-8 && e.translation < 1e-6, "{e:?}");
}

#[test]
fn degenerate_points_report_free_twists() {
    let (model, mpath) = model_file("bracket");
    let truth = SE3::from_yaw_pitch_roll(0.2, 0.0, 0.1, Vector3::new(10.0, 20.0, 30.0));
    for (faces, dim) in [
        (&["base-bottom"][..], 3),
        (&["bore"][..], 2),
        (&["base-bottom", "base-top"][..], 3),
    ] {
        let ppath = temp("degenerate.csv", &points_csv(&model, &truth, faces, 10, 3));
        let out = cas(&[
            "localize",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            ppath.to_str().unwrap(),
            "--json",
        ]);
        assert!(out.status.success());
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["status"], "degenerate", "{faces:?}");
        assert_eq!(v["free_twists"].as_array().unwrap().len(), dim, "{faces:?}");
        assert_eq!(v["free_twists"][0].as_array().unwrap().len(), 6);
    }
}

#[test]
fn bad_inputs_exit_2_with_a_one_line_message() {
    let (_, mpath) = model_file("bracket");
    let m = mpath.to_str().unwrap();
    let good = "x,y,z,face\n0,0,0,base-top\n1,0,0,base-top\n0,1,0,base-top\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "missing.csv",
            String::new(),
            vec!["missing.csv", "cannot read"],
        ),
        (
            "malformed.csv",
            "x,y,z,face\n0,0,0,base-top\n1,2,base-top\n".into(),
            vec!["malformed.csv:3", "the header names 4"],
        ),
        (
            "letters.csv",
            "x,y,z,face\n0,0,0,base-top\n1,two,0,base-top\n".into(),
            vec!["letters.csv:3", "'two' is not a number"],
        ),
        (
            "nan.csv",
            "x,y,z,face\n0,0,0,base-top\n# c\nNaN,0,0,base-top\n1,1,1,base-top\n".into(),
            vec!["nan.csv:4", "finite"],
        ),
        (
            "inf.csv",
            "x,y,z,face\n0,0,0,base-top\ninf,0,0,base-top\n1,1,1,base-top\n".into(),
            vec!["inf.csv:3", "finite"],
        ),
        (
            "unknown.csv",
            "x,y,z,face\n0,0,0,base-top\n1,0,0,no-such-face\n0,1,0,base-top\n".into(),
            vec!["unknown.csv", "no-such-face"],
        ),
        (
            "few.csv",
            "x,y,z,face\n0,0,0,base-top\n1,0,0,upright-back\n0,1,0,left-base\n1,1,0,bore\n".into(),
            vec!["few.csv", "at least 6"],
        ),
        (
            "noheader.csv",
            "0,0,0,base-top\n".into(),
            vec!["noheader.csv:1", "header"],
        ),
    ];
    for (name, content, needles) in cases {
        let path = if content.is_empty() {
            std::env::temp_dir()
                .join("cas-definitely-missing.csv")
                .with_file_name(name)
        } else {
            temp(name, &content)
        };
        let out = cas(&[
            "localize",
            "--model",
            m,
            "--points",
            path.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: '{err}' should mention {n}");
        }
        assert!(out.stdout.is_empty(), "{name}: nothing on stdout");
    }
    // A bad model file and a bad init file.
    let bad_model = temp("bad-model.json", "{\"faces\": [{\"id\": \"a\", \"surface\": {\"type\": \"plane\", \"origin\": [0,0], \"normal\": [0,0,1]}}]}");
    let ok_points = temp("ok.csv", good);
    let out = cas(&[
        "localize",
        "--model",
        bad_model.to_str().unwrap(),
        "--points",
        ok_points.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("bad-model.json: face 'a', field 'surface.origin'"));
    let bad_init = temp(
        "bad-init.json",
        "{\"transform\": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}",
    );
    let out = cas(&[
        "localize",
        "--model",
        m,
        "--points",
        ok_points.to_str().unwrap(),
        "--init",
        bad_init.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("bad-init.json"));
    let out = cas(&[
        "localize",
        "--model",
        m,
        "--points",
        ok_points.to_str().unwrap(),
        "--max-iterations",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn planar_localization_from_the_command_line() {
    let (model, mpath) = model_file("workpiece-a");
    // Bottom on a table at z = 25, rotated by 1 rad and moved in the table plane.
    let truth = {
        let pts: Vec<localize::Measurement> =
            ["front", "left", "ellipse", "parabola", "hyperbola", "front"]
                .iter()
                .map(|f| localize::Measurement::new(model.face(f).unwrap().point(0.5, 8.0), *f))
                .collect();
        let p0 = localize::Problem::new(model.clone(), &pts).unwrap();
        localize::planar::PlanarFrame::new(&p0, "bottom", 25.0)
            .unwrap()
            .pose(&lie::SE2::new(1.0, nalgebra::Vector2::new(120.0, -60.0)))
    };
    let mut s = String::from("x,y,z,face\n");
    for f in ["front", "ellipse", "parabola", "hyperbola", "left"] {
        let face = model.face(f).unwrap();
        let d = face.domain();
        for k in 1..7 {
            let y = truth.act_point(&face.point(d.u.min + d.u.length() * k as f64 / 7.0, 8.0));
            s.push_str(&format!("{:.17},{:.17},{:.17},{f}\n", y.x, y.y, y.z));
        }
    }
    let ppath = temp("plate.csv", &s);
    for algorithm in ["hong-tan", "variational", "tangent"] {
        let out = cas(&[
            "localize",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            ppath.to_str().unwrap(),
            "--contact-face",
            "bottom",
            "--table-height",
            "25",
            "--algorithm",
            algorithm,
            "--max-iterations",
            "3000",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["algorithm"], format!("{algorithm}-2.5d"));
        let e = truth.error_to(&machine::io::parse_pose(&v.to_string(), "out").unwrap());
        assert!(
            e.rotation < 1e-8 && e.translation < 1e-6,
            "{algorithm}: {e:?}"
        );
    }
    let out = cas(&[
        "localize",
        "--model",
        mpath.to_str().unwrap(),
        "--points",
        ppath.to_str().unwrap(),
        "--contact-face",
        "bottom",
        "--algorithm",
        "icp",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = cas(&[
        "localize",
        "--model",
        mpath.to_str().unwrap(),
        "--points",
        ppath.to_str().unwrap(),
        "--contact-face",
        "ellipse",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn ordinary_files_are_forgiven_and_wrong_ones_refused() {
    // The same points written as a spreadsheet would: a byte-order mark, CRLF line ends, quoted
    // fields, spaces, comment lines (also indented), blank lines. Each variant localizes to the
    // same pose as the plain file.
    let (model, mpath) = model_file("bracket");
    let truth = SE3::from_yaw_pitch_roll(0.2, -0.1, 0.3, Vector3::new(40.0, -20.0, 10.0));
    let faces = BRACKET_FACES;
    let plain = points_csv(&model, &truth, &faces, 5, 12);
    let pose_of = |text: &str, name: &str| -> SE3<f64> {
        let p = temp(name, text);
        let out = cas(&[
            "localize",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            p.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        machine::io::parse_pose(&v.to_string(), "out").unwrap()
    };
    let reference = pose_of(&plain, "plain.csv");
    assert!(truth.error_to(&reference).translation < 1e-9);
    let lines: Vec<&str> = plain.lines().collect();
    let quoted: String = lines
        .iter()
        .map(|l| {
            if l.starts_with('#') {
                l.to_string()
            } else {
                l.split(',')
                    .map(|c| format!("\"{c}\""))
                    .collect::<Vec<_>>()
                    .join(",")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    for (name, text) in [
        ("bom.csv", format!("\u{feff}{plain}")),
        ("crlf.csv", plain.replace('\n', "\r\n")),
        ("quoted.csv", quoted),
        (
            "comments.csv",
            format!(
                "# header follows\n\n   # indented comment\n{}",
                plain.replacen("\n", "\n# after the header\n\n", 2)
            ),
        ),
        ("spaces.csv", plain.replace(',', " ,  ")),
    ] {
        let g = pose_of(&text, name);
        let e = reference.error_to(&g);
        assert!(e.rotation < 1e-12 && e.translation < 1e-9, "{name}: {e:?}");
    }

    // A misspelled model field: an error naming the path, the face and the allowed fields.
    let text = model
        .to_json_string()
        .replacen("\"tolerance\"", "\"tolerence\"", 1);
    let bad_model = temp("misspelled.json", &text);
    let points = temp("p.csv", &plain);
    let out = cas(&[
        "localize",
        "--model",
        bad_model.to_str().unwrap(),
        "--points",
        points.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for needle in [
        "misspelled.json",
        "faces[0].tolerence",
        "unknown field `tolerence`",
        "`tolerance`",
        "line ",
    ] {
        assert!(err.contains(needle), "{needle:?} missing: {err}");
    }

    // A coordinate beyond any machine's range (the mutation that once aborted --confidence).
    let huge = plain.replacen("x,y,z,face\n", "x,y,z,face\n01e308,2,3,base-top\n", 1);
    let p = temp("huge.csv", &huge);
    for extra in [&[][..], &["--confidence", "0.99"][..]] {
        let mut args = vec![
            "localize",
            "--model",
            mpath.to_str().unwrap(),
            "--points",
            p.to_str().unwrap(),
        ];
        args.extend(extra);
        let out = cas(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains("huge.csv:") && err.contains("beyond any machine's range"),
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
}
