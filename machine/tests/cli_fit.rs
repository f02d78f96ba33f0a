//! `cas fit`: all 25 NIST ATS least-squares reference pairs through the command line (the data
//! sets written as `.ds` files in NIST's own layout, every digit kept), position, direction and
//! size within 1e-9 mm and 1e-9 rad of the reference results read as
//! `symmetric/data/nist-ats/README.md` documents them; a CSV without a face column; the pinned
//! keys of each element; and the bad inputs of issue 15, each an exit status 2 with a message
//! naming the reason.

mod common;
use common::*;
use nalgebra::Vector3;
use serde_json::Value;

fn v(f: &[f64], i: usize) -> Vector3<f64> {
    Vector3::new(f[i], f[i + 1], f[i + 2])
}

fn vec3(j: &Value, key: &str) -> Vector3<f64> {
    let a = j[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array: {j}"));
    Vector3::new(
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    )
}

fn num(j: &Value, key: &str) -> f64 {
    j[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number: {j}"))
}

/// The angle between two axes (either sense).
fn axis_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let (a, b) = (a.normalize(), b.normalize());
    a.cross(&b).norm().atan2(a.dot(&b).abs())
}

/// A data set in the layout of NIST's `.ds` files: the count, then x y z per line.
fn ds(points: &[Vector3<f64>]) -> String {
    let mut s = format!("{}\n", points.len());
    for p in points {
        s.push_str(&format!("{:?} {:?} {:?}\n", p.x, p.y, p.z));
    }
    s
}

#[test]
fn every_nist_reference_pair_through_cas_fit() {
    let pairs = symmetric::nist::reference_pairs().expect("the embedded NIST data parse");
    assert_eq!(pairs.len(), 25);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for p in &pairs {
        let element = match p.geometry {
            "Plane" => "plane",
            "Line3d" => "line",
            "Sphere" => "sphere",
            "Cylinder" => "cylinder",
            "Cone" => "cone",
            "Circle3d" => "circle",
            other => panic!("{other}"),
        };
        let file = temp(&format!("{}.ds", p.name), &ds(&p.points));
        let j = cas_json(&[
            "fit",
            "--element",
            element,
            "--points",
            file.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(j["element"], element);
        assert_eq!(j["method"], "ls");
        assert_eq!(j["points"], p.points.len());
        let f = &p.fit;
        // (position, direction in rad, size) differences, per the README's reading.
        let (dp, da, ds) = match element {
            "plane" => (
                (vec3(&j, "point") - v(f, 0)).norm(),
                axis_angle(&vec3(&j, "normal"), &v(f, 3)),
                0.0,
            ),
            "line" => (
                (vec3(&j, "point") - v(f, 0)).norm(),
                axis_angle(&vec3(&j, "direction"), &v(f, 3)),
                0.0,
            ),
            "sphere" => (
                (vec3(&j, "center") - v(f, 0)).norm(),
                0.0,
                (num(&j, "diameter") - f[3]).abs(),
            ),
            "cylinder" => (
                (vec3(&j, "point") - v(f, 0)).norm(),
                axis_angle(&vec3(&j, "direction"), &v(f, 3)),
                (num(&j, "diameter") - f[6]).abs(),
            ),
            "cone" => {
                let a = vec3(&j, "direction");
                assert!(
                    a.dot(&v(f, 3)) > 0.0,
                    "{}: the cone's axis reversed",
                    p.name
                );
                let half = num(&j, "half_angle_deg").to_radians();
                // NIST: the orthogonal distance s from the point to the cone, and the full
                // apex angle in degrees; cas: the radius at the point, s / cos(half angle).
                let s = num(&j, "radius") * half.cos();
                (
                    (vec3(&j, "point") - v(f, 0)).norm(),
                    axis_angle(&a, &v(f, 3)).max((2.0 * half - f[7].to_radians()).abs()),
                    (s - f[6]).abs(),
                )
            }
            "circle" => (
                (vec3(&j, "center") - v(f, 0)).norm(),
                axis_angle(&vec3(&j, "normal"), &v(f, 3)),
                (num(&j, "diameter") - f[6]).abs(),
            ),
            _ => unreachable!(),
        };
        worst = (worst.0.max(dp), worst.1.max(da), worst.2.max(ds));
        assert!(
            dp < 1e-9 && da < 1e-9 && ds < 1e-9,
            "{}: position {dp:e}, direction {da:e}, size {ds:e}",
            p.name
        );
    }
    eprintln!(
        "cas fit, 25 NIST sets: worst position {:.1e} mm, direction {:.1e} rad, size {:.1e} mm",
        worst.0, worst.1, worst.2
    );
}

/// Every key with its JSON type, as in `cli_pinned_keys.rs`.
fn keys(j: &Value) -> Vec<String> {
    let Value::Object(o) = j else {
        panic!("an object")
    };
    o.iter()
        .map(|(k, v)| {
            let t = match v {
                Value::Array(_) => "array",
                Value::Number(_) => "number",
                Value::String(_) => "string",
                Value::Object(_) => "object",
                Value::Null => "null",
                Value::Bool(_) => "bool",
            };
            format!("{k}:{t}")
        })
        .collect()
}

#[test]
fn pinned_keys_of_each_element_and_a_csv_without_faces() {
    // A cylinder of radius 5 about the z-axis through (100, 200, 0), 8 points around at 3
    // heights, as a CSV with no face column.
    let mut csv = String::from("x,y,z\n");
    for k in 0..24 {
        let w = (k % 8) as f64 * core::f64::consts::FRAC_PI_4 + 0.1 * (k / 8) as f64;
        csv.push_str(&format!(
            "{},{},{}\n",
            100.0 + 5.0 * w.cos(),
            200.0 + 5.0 * w.sin(),
            (k / 8) as f64 * 10.0
        ));
    }
    let file = temp("cyl.csv", &csv);
    let path = file.to_str().unwrap();
    let j = cas_json(&["fit", "--element", "cylinder", "--points", path, "--json"]);
    assert!((num(&j, "diameter") - 10.0).abs() < 1e-12, "{j}");
    assert!(
        (vec3(&j, "point") - Vector3::new(100.0, 200.0, 10.0)).norm() < 1e-12,
        "{j}"
    );
    assert!(
        axis_angle(&vec3(&j, "direction"), &Vector3::z()) < 1e-12,
        "{j}"
    );
    let common = [
        "element:string",
        "method:string",
        "points:number",
        "rms:number",
        "form_error:number",
        "uncertainty:object",
        "iterations:number",
    ];
    let cases: [(&str, &[&str]); 4] = [
        (
            "cylinder",
            &["point:array", "direction:array", "diameter:number"],
        ),
        (
            "circle",
            &["center:array", "normal:array", "diameter:number"],
        ),
        ("sphere", &["center:array", "diameter:number"]),
        ("plane", &["point:array", "normal:array"]),
    ];
    let shell: String = {
        let mut s = String::from("x,y,z\n");
        for k in 0..30 {
            let u = Vector3::new(
                (k as f64 * 2.4).cos() * (1.0 - (k as f64 / 15.0 - 1.0).powi(2)).sqrt(),
                (k as f64 * 2.4).sin() * (1.0 - (k as f64 / 15.0 - 1.0).powi(2)).sqrt(),
                k as f64 / 15.0 - 1.0,
            );
            let p = Vector3::new(1.0, 2.0, 3.0) + u * 7.0;
            s.push_str(&format!("{},{},{}\n", p.x, p.y, p.z));
        }
        s
    };
    let sphere = temp("sphere.csv", &shell);
    // The bottom ring of the cylinder: 8 points in z = 0.
    let ring = temp(
        "ring.csv",
        &csv.lines().take(9).collect::<Vec<_>>().join("\n"),
    );
    for (element, specific) in cases {
        let input = match element {
            "sphere" => &sphere,
            "circle" | "plane" => &ring,
            _ => &file,
        };
        let j = cas_json(&[
            "fit",
            "--element",
            element,
            "--points",
            input.to_str().unwrap(),
            "--json",
        ]);
        let got = keys(&j);
        for k in common.iter().chain(specific) {
            assert!(
                got.contains(&k.to_string()),
                "{element}: {k} missing from {got:?}"
            );
        }
        let u = &j["uncertainty"];
        for k in specific {
            let key = k.split(':').next().unwrap();
            assert!(
                !u[key].is_null(),
                "{element}: uncertainty.{key} missing: {u}"
            );
        }
    }
    let j = cas_json(&[
        "fit",
        "--element",
        "sphere",
        "--points",
        sphere.to_str().unwrap(),
        "--json",
    ]);
    assert!((num(&j, "diameter") - 14.0).abs() < 1e-12, "{j}");
    assert!(
        (vec3(&j, "center") - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12,
        "{j}"
    );
    // A zone fit has no uncertainty.
    let j = cas_json(&[
        "fit",
        "--element",
        "sphere",
        "--points",
        sphere.to_str().unwrap(),
        "--method",
        "minimax",
        "--json",
    ]);
    assert_eq!(j["uncertainty"], Value::Null);
    assert_eq!(j["method"], "minimax");
}

/// Runs `cas fit` expecting exit status 2 with `reason` in its one-line message.
fn refused(element: &str, method: &str, content: &str, reason: &str) {
    let file = temp("bad.csv", content);
    let out = cas(&[
        "fit",
        "--element",
        element,
        "--method",
        method,
        "--points",
        file.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{element} {method}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(reason),
        "{element} {method}: '{reason}' not in {err}"
    );
    assert!(out.stdout.is_empty(), "nothing on stdout");
}

#[test]
fn bad_inputs_exit_2_with_the_reason() {
    refused(
        "plane",
        "ls",
        "x,y,z\n0,0,0\n1,0,0\n",
        "2 points cannot determine a plane: it needs at least 3",
    );
    refused(
        "sphere",
        "ls",
        "x,y,z\n0,0,0\n1,0,0\n0,1,0\n",
        "it needs at least 4",
    );
    refused(
        "plane",
        "ls",
        "x,y,z\n0,0,0\n1,1,1\n2,2,2\n3,3,3\n",
        "collinear",
    );
    refused(
        "sphere",
        "ls",
        "x,y,z\n0,0,5\n1,0,5\n0,1,5\n1,1,5\n2,3,5\n",
        "coplanar",
    );
    refused(
        "cylinder",
        "ls",
        "x,y,z\n0,0,0\n1,2,3\n2,4,6\n3,6,9\n4,8,12\n5,10,15\n",
        "collinear",
    );
    refused(
        "cone",
        "inscribed",
        "x,y,z\n0,0,0\n1,0,0\n0,1,0\n1,1,1\n2,3,1\n3,1,2\n4,4,0\n",
        "not a cone",
    );
    refused(
        "plane",
        "ls",
        "x,y,z,weight\n0,0,0,1\n",
        "weigh every point alike",
    );
    refused("plane", "ls", "x,y,z\n0,0,0\n1,0,zero\n", "bad.csv:3");
}

/// The distance from `q` to the line through `p` along `a`.
fn to_line(q: &Vector3<f64>, p: &Vector3<f64>, a: &Vector3<f64>) -> f64 {
    let a = a.normalize();
    let w = q - p;
    (w - a * w.dot(&a)).norm()
}

/// The committed sample of null-space reference sets (`cargo xtask generate elements`, in
/// docs/elements/) through `cas fit`: every file read as the user would read it, every result
/// within 1e-9 of the constructed solution, relative to the set's scale (positions compared as
/// distances from the constructed point to the fitted line, plane or axis, so they do not depend
/// on where along an axis each convention puts its point).
#[test]
fn committed_reference_sets_through_cas_fit() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/elements");
    let index: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("index.json")).expect("docs/elements/index.json"),
    )
    .expect("index.json is JSON");
    let sets = index["sets"].as_array().expect("a list of sets");
    let mut seen = std::collections::BTreeSet::new();
    for set in sets {
        let file = dir.join(set["file"].as_str().unwrap());
        let (element, method) = (
            set["element"].as_str().unwrap(),
            set["method"].as_str().unwrap(),
        );
        seen.insert((element.to_string(), method.to_string()));
        let j = cas_json(&[
            "fit",
            "--element",
            element,
            "--method",
            method,
            "--points",
            file.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(j["points"], set["points"]);
        let want = &set["solution"];
        let scale = num(set, "scale");
        let (dp, da, ds) = match element {
            "line" | "line2d" => (
                to_line(
                    &vec3(want, "point"),
                    &vec3(&j, "point"),
                    &vec3(&j, "direction"),
                ),
                axis_angle(&vec3(&j, "direction"), &vec3(want, "direction")),
                0.0,
            ),
            "plane" => (
                (vec3(want, "point") - vec3(&j, "point"))
                    .dot(&vec3(&j, "normal"))
                    .abs(),
                axis_angle(&vec3(&j, "normal"), &vec3(want, "normal")),
                0.0,
            ),
            "circle" | "circle2d" => (
                (vec3(&j, "center") - vec3(want, "center")).norm(),
                axis_angle(&vec3(&j, "normal"), &vec3(want, "normal")),
                (num(&j, "diameter") - 2.0 * num(want, "radius")).abs(),
            ),
            "sphere" => (
                (vec3(&j, "center") - vec3(want, "center")).norm(),
                0.0,
                (num(&j, "diameter") - 2.0 * num(want, "radius")).abs(),
            ),
            "cylinder" => (
                to_line(
                    &vec3(want, "point"),
                    &vec3(&j, "point"),
                    &vec3(&j, "direction"),
                ),
                axis_angle(&vec3(&j, "direction"), &vec3(want, "direction")),
                (num(&j, "diameter") - 2.0 * num(want, "radius")).abs(),
            ),
            "cone" => {
                let (p, a) = (vec3(&j, "point"), vec3(&j, "direction").normalize());
                let q = vec3(want, "point");
                let half = num(&j, "half_angle_deg").to_radians();
                let want_half = num(want, "half_angle");
                // The fitted cone's radius at the constructed point's station on the axis,
                // against the constructed radius there (s / cos φ).
                let r_at_q = num(&j, "radius") + (q - p).dot(&a) * half.tan();
                let want_r = num(want, "distance") / want_half.cos();
                (
                    to_line(&q, &p, &a),
                    axis_angle(&a, &vec3(want, "direction")).max((half - want_half).abs()),
                    (r_at_q - want_r).abs(),
                )
            }
            "torus" => (
                (vec3(&j, "center") - vec3(want, "center")).norm(),
                axis_angle(&vec3(&j, "normal"), &vec3(want, "normal")),
                (num(&j, "major_radius") - num(want, "major_radius"))
                    .abs()
                    .max((num(&j, "minor_radius") - num(want, "minor_radius")).abs()),
            ),
            other => panic!("unknown element {other} in index.json"),
        };
        let dz = set["zone_half_width"]
            .as_f64()
            .map(|h| (num(&j, "form_error") - 2.0 * h).abs())
            .unwrap_or(0.0);
        assert!(
            dp / scale < 1e-9 && da < 1e-9 && ds / scale < 1e-9 && dz / scale < 1e-9,
            "{}: position {dp:e}, direction {da:e} rad, size {ds:e}, zone {dz:e} (scale {scale})",
            set["file"]
        );
    }
    // Every element with every method that applies to it: 9 elements x (ls, minimax) and the
    // inscribed and circumscribed circle (2-D, 3-D), sphere and cylinder.
    assert_eq!(seen.len(), 9 * 2 + 4 * 2, "{seen:?}");
}

/// Issue 24 (fuzz cases): a 3-D line fitted to points in one plane reports `degenerate` with
/// the parameters its distances cannot bound to first order, never uncertainties of 1e9
/// (the same points rotated out of the axes give the same answer); a cylinder from coplanar
/// points (a single ring, with or without an outlier) is refused with exit 2.
#[test]
fn degenerate_element_data_are_refused_or_reported_degenerate() {
    let (a, b) = (0.7f64, 0.4f64);
    let rot = |p: [f64; 3]| {
        let (x, y, z) = (p[0], p[1], p[2]);
        let (y, z) = (y * a.cos() - z * a.sin(), y * a.sin() + z * a.cos());
        let (x, z) = (x * b.cos() + z * b.sin(), -x * b.sin() + z * b.cos());
        [x + 10.0, y - 3.0, z + 7.0]
    };
    let flat: Vec<[f64; 3]> = (0..20)
        .map(|i| {
            [
                0.5 * i as f64,
                0.01 * ((i * 7919) % 13) as f64 / 13.0 - 0.005,
                0.0,
            ]
        })
        .collect();
    for (name, pts) in [
        ("line_flat.csv", flat.clone()),
        ("line_rot.csv", flat.iter().map(|p| rot(*p)).collect()),
    ] {
        let csv: String = std::iter::once("x,y,z\n".to_string())
            .chain(
                pts.iter()
                    .map(|p| format!("{:?},{:?},{:?}\n", p[0], p[1], p[2])),
            )
            .collect();
        let f = temp(name, &csv);
        let v = cas_json(&[
            "fit",
            "--element",
            "line",
            "--points",
            f.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(v["status"], "degenerate", "{name}: {v}");
        assert!(v["uncertainty"].is_null(), "{name}: {v}");
        let free: Vec<&str> = v["free"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_str().unwrap())
            .collect();
        assert!(free.contains(&"direction"), "{name}: {free:?}");
    }
    // Off the plane the same line is determined: uncertainties, converged.
    let solid: String = std::iter::once("x,y,z\n".to_string())
        .chain((0..20).map(|i| {
            let t = 0.5 * i as f64;
            let (u, w) = (((i * 31) % 7) as f64 - 3.0, ((i * 17) % 5) as f64 - 2.0);
            format!("{t},{},{}\n", 0.002 * u, 0.002 * w)
        }))
        .collect();
    let f = temp("line_solid.csv", &solid);
    let v = cas_json(&[
        "fit",
        "--element",
        "line",
        "--points",
        f.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["status"], "converged", "{v}");
    assert!(v["uncertainty"].is_object(), "{v}");
    assert_eq!(v["free"].as_array().unwrap().len(), 0);
    let ring: Vec<String> = (0..24)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 24.0;
            format!("{},{},0\n", 5.0 * t.cos(), 5.0 * t.sin())
        })
        .collect();
    for (name, extra) in [("ring.csv", ""), ("ring_outlier.csv", "1,2,0\n")] {
        let f = temp(name, &format!("x,y,z\n{}{extra}", ring.concat()));
        let out = cas(&[
            "fit",
            "--element",
            "cylinder",
            "--points",
            f.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("coplanar") && err.contains(name), "{err}");
    }
}
