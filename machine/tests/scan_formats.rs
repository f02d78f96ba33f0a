//! Scans in: PLY (ASCII, binary little and big endian; float and double coordinates, normals,
//! colours and a face element read past) written here byte by byte, XYZ with probe directions;
//! through `cas fit` and `cas localize` (unlabelled points on their nearest faces), and the bad
//! files as exit 2 with a one-line message.

mod common;
use common::{cas, cas_json, points_csv, temp};
use lie::random::Rng;
use lie::SE3;
use machine::io::parse_ply;
use nalgebra::Vector3;
use serde_json::{json, Value};
use surfaces::Model;

/// A PLY of `pts` with normals (0, 0, 1), a colour, and one triangle after the vertices.
fn ply(pts: &[Vector3<f64>], encoding: &str, double: bool) -> Vec<u8> {
    let t = if double { "double" } else { "float" };
    let mut out = format!(
        "ply\nformat {encoding} 1.0\ncomment written by the test\nelement vertex {}\nproperty {t} x\nproperty {t} y\nproperty {t} z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
        pts.len()
    )
    .into_bytes();
    let num = |out: &mut Vec<u8>, x: f64, as_double: bool| match (encoding, as_double) {
        ("binary_little_endian", true) => out.extend_from_slice(&x.to_le_bytes()),
        ("binary_little_endian", false) => out.extend_from_slice(&(x as f32).to_le_bytes()),
        ("binary_big_endian", true) => out.extend_from_slice(&x.to_be_bytes()),
        ("binary_big_endian", false) => out.extend_from_slice(&(x as f32).to_be_bytes()),
        _ => out.extend_from_slice(format!("{x:?} ").as_bytes()),
    };
    for p in pts {
        for x in p.iter() {
            num(&mut out, *x, double);
        }
        for x in [0.0, 0.0, 1.0] {
            num(&mut out, x, false);
        }
        if encoding == "ascii" {
            out.extend_from_slice(b"200\n");
        } else {
            out.push(200);
        }
    }
    if encoding == "ascii" {
        out.extend_from_slice(b"3 0 1 2\n");
    } else {
        out.push(3);
        for i in [0i32, 1, 2] {
            if encoding == "binary_big_endian" {
                out.extend_from_slice(&i.to_be_bytes());
            } else {
                out.extend_from_slice(&i.to_le_bytes());
            }
        }
    }
    out
}

fn cylinder_points() -> Vec<Vector3<f64>> {
    (0..40)
        .map(|k| {
            let t = k as f64 * 0.7;
            Vector3::new(
                500.0 + 8.0 * t.cos(),
                -300.0 + 8.0 * t.sin(),
                (k % 5) as f64 * 4.0,
            )
        })
        .collect()
}

#[test]
fn every_ply_encoding_reads_back_the_points() {
    let pts = cylinder_points();
    for encoding in ["ascii", "binary_little_endian", "binary_big_endian"] {
        for double in [false, true] {
            let got = parse_ply(&ply(&pts, encoding, double), "t.ply").unwrap();
            assert_eq!(got.len(), pts.len());
            for (a, b) in got.iter().zip(&pts) {
                let tol = if double { 0.0 } else { 1e-4 };
                assert!(
                    (a - b).norm() <= tol,
                    "{encoding} double={double}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn cas_fit_on_a_ply_scan() {
    let f = temp("bore.ply", "");
    std::fs::write(&f, ply(&cylinder_points(), "binary_little_endian", true)).unwrap();
    let j = cas_json(&[
        "fit",
        "--element",
        "cylinder",
        "--points",
        f.to_str().unwrap(),
        "--json",
    ]);
    assert!((j["diameter"].as_f64().unwrap() - 16.0).abs() < 1e-9, "{j}");
    assert_eq!(j["points"], 40);
}

#[test]
fn cas_localize_on_ply_and_xyz_scans() {
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.2, 0.1, -0.1, Vector3::new(50.0, 20.0, 10.0));
    let m = localize::simulate::sample(&model, &truth, 200, &mut Rng::new(6), 0.0, 0.002);
    let init = truth * SE3::from_yaw_pitch_roll(0.01, -0.01, 0.01, Vector3::new(0.5, -0.5, 0.5));
    let init = temp(
        "init.json",
        &json!({"transform": machine::io::pose_json(&init)}).to_string(),
    );
    let i = init.to_str().unwrap();
    let labelled = temp("l.csv", &points_csv(&m));
    let want = cas_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        labelled.to_str().unwrap(),
        "--init",
        i,
        "--json",
    ]);
    let pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
    let plyf = temp("scan.ply", "");
    std::fs::write(&plyf, ply(&pts, "binary_little_endian", true)).unwrap();
    let mut xyz = String::new();
    for p in &pts {
        xyz += &format!("{:?} {:?} {:?} 0 0 1\n", p.x, p.y, p.z);
    }
    let xyzf = temp("scan.asc", &xyz);
    let pose = |j: &Value| {
        let t = &j["transform"];
        SE3::try_from_homogeneous(
            &nalgebra::Matrix4::from_fn(|r, c| t[r][c].as_f64().unwrap()),
            1e-6,
        )
        .unwrap()
    };
    for f in [plyf, xyzf] {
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
        let d = pose(&want).error_to(&pose(&j));
        assert!(
            d.translation < 1e-6 && d.rotation < 1e-8,
            "{}: {d:?}",
            f.display()
        );
        assert_eq!(j["assignment"].as_array().unwrap().len(), 200);
    }
}

#[test]
fn bad_scans_exit_2_with_the_reason() {
    let pts = cylinder_points();
    let good = ply(&pts, "binary_little_endian", true);
    // A binary vertex whose x is NaN.
    let mut bad = pts[..3].to_vec();
    bad[1].x = f64::NAN;
    let nan = ply(&bad, "binary_little_endian", true);
    let cases: Vec<(Vec<u8>, &str, &str)> = vec![
        (good[..good.len() - 100].to_vec(), "scan.ply", "truncated"),
        (b"not a ply\n1 2 3\n".to_vec(), "scan.ply", ":1: not a PLY file"),
        (
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n".to_vec(),
            "scan.ply",
            "no 'z' property",
        ),
        (nan, "scan.ply", "not a finite number"),
        (b"1 2 3 4 5\n".to_vec(), "scan.xyz", "5 numbers"),
        // A header that declares fewer vertices than the file holds.
        (
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n".to_vec(),
            "scan.ply",
            "the header's counts do not match the data",
        ),
        (
            [&good[..], &[0u8; 24][..]].concat(),
            "scan.ply",
            "the header's counts do not match the data",
        ),
        // One that declares far more than it holds (no allocation of its count).
        (
            b"ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\nabcdefghijkl".to_vec(),
            "scan.ply",
            ":3: element 'vertex' declares 99999999999999 items, more than",
        ),
        (
            b"ply\nformat binary_little_endian 1.0\nelement vertex 999999\nproperty float x\nproperty float y\nproperty float z\nend_header\nabcdefghijkl".to_vec(),
            "scan.ply",
            "but the file holds 12",
        ),
        // An element of items without properties (each item is 0 bytes: reading 10^15 of them
        // would never end).
        (
            b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement empty 1000000000\nend_header\nabcdefghijkl".to_vec(),
            "scan.ply",
            ":7: element 'empty' declares 1000000000 items but no properties",
        ),
        (
            b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement empty 1000000000000000\nend_header\nabcdefghijkl".to_vec(),
            "scan.ply",
            ":7: element 'empty' declares 1000000000000000 items, more than",
        ),
        // Extra numbers on an ASCII line, named by the file's own line.
        (
            b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 6 7\n".to_vec(),
            "scan.ply",
            ":9: vertex 1: '7' follows its 3 properties",
        ),
        (
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nproperty float z\nend_header\n1 2 3\n".to_vec(),
            "scan.ply",
            ":5: element 'vertex' has the property 'x' twice",
        ),
        (
            b"ply\nformat ascii 2.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n".to_vec(),
            "scan.ply",
            ":2: PLY format version 2.0 is not supported",
        ),
        (
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 two 3\n".to_vec(),
            "scan.ply",
            ":8: vertex 0: property 'y' is 'two', not a number",
        ),
        (b"1 2 3\n4 5 nan\n".to_vec(), "scan.xyz", "must be finite"),
        (b"1 2 nan\n4 5 6\n".to_vec(), "scan.xyz", "must be finite"),
        (b"1,2,3\n4,inf,6\n".to_vec(), "scan.xyz", "must be finite"),
    ];
    for (bytes, name, reason) in cases {
        let f = temp(name, "");
        std::fs::write(&f, &bytes).unwrap();
        for cmd in [
            vec![
                "localize",
                "--model",
                "bracket",
                "--points",
                f.to_str().unwrap(),
            ],
            vec!["fit", "--element", "plane", "--points", f.to_str().unwrap()],
        ] {
            let out = cas(&cmd);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd:?} {reason}: {err}");
            assert!(err.contains(reason), "{cmd:?}: {err}");
            assert_eq!(err.trim_end().lines().count(), 1, "{err}");
            // Messages are for people: no Rust debug structures.
            assert!(!err.contains("Some(") && !err.contains("{ "), "{err}");
        }
    }
}

/// Reading 10⁶ points from a binary PLY, and from an ASCII one: a measurement, printed.
/// `cargo test --release -p machine --test scan_formats -- --ignored --nocapture`
#[test]
#[ignore = "a measurement (10^6 points): run with --ignored --nocapture"]
fn reading_a_million_point_ply() {
    let mut rng = Rng::new(1);
    let pts: Vec<Vector3<f64>> = (0..1_000_000)
        .map(|_| {
            Vector3::new(
                rng.range(-100.0, 100.0),
                rng.range(-100.0, 100.0),
                rng.range(0.0, 50.0),
            )
        })
        .collect();
    for encoding in ["binary_little_endian", "ascii"] {
        let bytes = ply(&pts, encoding, false);
        let t = std::time::Instant::now();
        let got = parse_ply(&bytes, "big.ply").unwrap();
        eprintln!(
            "10^6 points, {encoding} ({:.1} MB): parse_ply {:.3} s",
            bytes.len() as f64 / 1e6,
            t.elapsed().as_secs_f64()
        );
        assert_eq!(got.len(), 1_000_000);
    }
}
