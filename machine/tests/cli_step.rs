//! STEP models through `cas` (the OCCT corpus of `surfaces/tests/step`): `cas model info` lists
//! every face with its type and an area equal to OCCT's; `--model PART.step` localizes labelled
//! noise-free points from starts 30° and 50 mm off to 1e-9; `cas deviations` returns the offsets
//! applied along the normals; the sidecar's roles and tolerances are read and its mistakes
//! refused; broken files are exit-2 errors naming the instance; mutated files never panic.

mod common;
use common::{cas, cas_json, corpus, model, on_faces, points_csv, pose_file, pose_of, temp};
use lie::random::Rng;
use lie::{Twist, SE3};
use localize::Measurement;
use nalgebra::Vector3;
use serde_json::Value;
use surfaces::Model;

/// A copy of a corpus file in its own directory (so that a sidecar can be put beside it).
fn copy(name: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(corpus(name)).unwrap();
    temp(&format!("{name}.step"), &text)
}

/// A random pose: up to 300 mm and 3 rad from the identity.
fn random_pose(rng: &mut Rng) -> SE3<f64> {
    SE3::exp(&Twist::new(
        rng.unit_vector() * rng.range(0.0, 300.0),
        rng.unit_vector() * rng.range(0.0, 3.0),
    ))
}

/// A start's offset from the truth: 50 mm and 30°.
fn start_offset(rng: &mut Rng) -> SE3<f64> {
    SE3::exp(&Twist::new(
        rng.unit_vector() * 50.0,
        rng.unit_vector() * 30f64.to_radians(),
    ))
}

/// `cas localize --confidence 0.99 --json` of the points in `csv` on the model `model`.
fn localized_with_zones(model: &str, csv: &std::path::Path) -> Value {
    cas_json(&[
        "localize",
        "--model",
        model,
        "--points",
        csv.to_str().unwrap(),
        "--confidence",
        "0.99",
        "--json",
    ])
}

/// `cas localize --json` of the labelled points `ms` on the STEP part `path`, started at `start`.
fn localized_from(path: &str, ms: &[Measurement], start: &SE3<f64>) -> Value {
    let csv = temp("p.csv", &points_csv(ms));
    let init = pose_file(start);
    cas_json(&[
        "localize",
        "--model",
        path,
        "--points",
        csv.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--json",
    ])
}

/// `cas localize --model PATH` of `ms` from `truth · off`: the JSON, after checking that it
/// ends on the truth within 1e-9 (rad, mm).
fn localized_at_truth(
    path: &str,
    ms: &[Measurement],
    truth: &SE3<f64>,
    off: &SE3<f64>,
    what: &str,
) -> Value {
    let j = localized_from(path, ms, &(*truth * *off));
    let e = truth.error_to(&pose_of(&j));
    assert!(
        e.rotation < 1e-9 && e.translation < 1e-9,
        "{what}: {e:?} ({})",
        j["status"]
    );
    j
}

#[test]
fn model_info_lists_every_face_with_occt_areas() {
    for name in [
        "block-bore",
        "block-blends",
        "block-bore-inch",
        "block-bore-ap242",
        "shaft",
        "flange",
        "freeform",
        "inclined-hole",
        "knob",
        "offsets",
        "freeform-holed",
    ] {
        let j = cas_json(&["model", "info", &corpus(name), "--json"]);
        let r: Value = serde_json::from_str(
            &std::fs::read_to_string(corpus(name).replace(".step", ".ref.json")).unwrap(),
        )
        .unwrap();
        let faces = j["faces"].as_array().unwrap();
        assert_eq!(faces.len(), r["faces"].as_array().unwrap().len(), "{name}");
        for (f, want) in faces.iter().zip(r["faces"].as_array().unwrap()) {
            assert_eq!(f["type"], want["type"], "{name}");
            let (a, b) = (f["area"].as_f64().unwrap(), want["area"].as_f64().unwrap());
            assert!(
                (a - b).abs() <= 1e-6 * b,
                "{name} {}: {a} vs OCCT {b}",
                f["id"]
            );
            // Ids: the faces have no names in these files, so f<instance>.
            assert_eq!(f["id"], format!("f{}", f["instance"]), "{name}");
        }
        // The text listing names each face once.
        let out = cas(&["model", "info", &corpus(name)]);
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8_lossy(&out.stdout);
        for f in faces {
            assert!(text.contains(f["id"].as_str().unwrap()), "{text}");
        }
    }
}

#[test]
fn localize_and_deviations_on_step_parts() {
    let mut rng = Rng::new(13);
    // (The shaft is a solid of revolution: its pose about the axis is free, a coset.)
    for name in [
        "block-bore",
        "block-blends",
        "block-bore-inch",
        "flange",
        "freeform",
        "inclined-hole",
        "knob",
        "offsets",
        "freeform-holed",
    ] {
        let path = corpus(name);
        let m = model(&path);
        for trial in 0..3 {
            let truth = random_pose(&mut rng);
            let pts = on_faces(&m, 8, &mut rng);
            let ms: Vec<Measurement> = pts
                .iter()
                .map(|(p, _, f)| Measurement::new(truth.act_point(p), f.clone()))
                .collect();
            // A start 30° and 50 mm from the truth.
            let off = start_offset(&mut rng);
            let j = localized_at_truth(&path, &ms, &truth, &off, &format!("{name} trial {trial}"));
            assert_eq!(j["status"], "converged");
            // Deviations: offsets along the outward normals, at the truth.
            let offsets: Vec<f64> = (0..pts.len()).map(|_| rng.range(-0.05, 0.05)).collect();
            let moved: Vec<Measurement> = pts
                .iter()
                .zip(&offsets)
                .map(|((p, n, f), d)| Measurement::new(truth.act_point(&(p + n * *d)), f.clone()))
                .collect();
            let csv = temp("d.csv", &points_csv(&moved));
            let t = pose_file(&truth);
            let dj = cas_json(&[
                "deviations",
                "--model",
                &path,
                "--points",
                csv.to_str().unwrap(),
                "--transform",
                t.to_str().unwrap(),
                "--json",
            ]);
            for (row, d) in dj["points"].as_array().unwrap().iter().zip(&offsets) {
                let got = row["distance"].as_f64().unwrap();
                assert_eq!(row["deviation"], row["distance"]);
                assert!(
                    (got - d).abs() < 1e-9,
                    "{name}: deviation {got}, applied {d}"
                );
            }
            let per_face: usize = dj["faces"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f["points"].as_u64().unwrap() as usize)
                .sum();
            assert_eq!(per_face, pts.len());
        }
    }
}

/// The shaft is a solid of revolution: its pose is found up to a rotation about its axis (the
/// model's z-axis): `cas localize` ends on the coset truth · Rot_z(θ) within 1e-9 and reports
/// that one twist of G0 is free.
#[test]
fn the_shaft_is_localized_up_to_a_rotation_about_its_axis() {
    let mut rng = Rng::new(29);
    let path = corpus("shaft");
    let m = model(&path);
    for trial in 0..3 {
        let truth = random_pose(&mut rng);
        let ms: Vec<Measurement> = on_faces(&m, 8, &mut rng)
            .iter()
            .map(|(p, _, f)| Measurement::new(truth.act_point(p), f.clone()))
            .collect();
        let off = start_offset(&mut rng);
        let j = localized_from(&path, &ms, &(truth * off));
        // The free direction: one twist, the rotation about the model's z (v = 0, ω ∥ z).
        assert_eq!(j["status"], "degenerate", "trial {trial}");
        let free = j["free_twists"].as_array().unwrap();
        assert_eq!(free.len(), 1, "trial {trial}: {free:?}");
        let xi: Vec<f64> = free[0]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let n = xi.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(
            xi[..5].iter().all(|x| x.abs() < 1e-9 * n),
            "trial {trial}: {xi:?}"
        );
        // h = truth⁻¹ · result: a rotation about z through the origin.
        let h = truth.inverse() * pose_of(&j);
        let z = h.act_vector(&Vector3::z());
        assert!(
            (z - Vector3::z()).norm() < 1e-9 && h.translation().norm() < 1e-9,
            "trial {trial}: truth⁻¹ · result = {h:?}"
        );
    }
}

#[test]
fn the_sidecar_gives_roles_and_tolerances() {
    let step = copy("block-bore");
    let p = step.to_str().unwrap();
    let out = cas(&["model", "import", p, "--sidecar"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let side = format!("{p}.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    let ids: Vec<String> = doc["faces"].as_object().unwrap().keys().cloned().collect();
    assert_eq!(ids.len(), 9);
    // A tolerance on one face, read by --model: the inspection zones report it.
    let face = &ids[0];
    std::fs::write(
        &side,
        serde_json::json!({"faces": {face: {"role": "finished", "tolerance": 0.02}}}).to_string(),
    )
    .unwrap();
    let m = model(p);
    let mut rng = Rng::new(3);
    let ms: Vec<Measurement> = on_faces(&m, 6, &mut rng)
        .into_iter()
        .map(|(x, _, f)| Measurement::new(x, f))
        .collect();
    let csv = temp("s.csv", &points_csv(&ms));
    let j = localized_with_zones(p, &csv);
    let zones = j["faces"].as_array().unwrap();
    let z = zones
        .iter()
        .find(|z| z["id"] == face.as_str())
        .expect("a zone of the toleranced face");
    assert_eq!(z["tolerance"], 0.02, "{z}");
    // Mistakes in the sidecar: an unknown face, a misspelled field.
    for (text, reason) in [
        (
            r#"{"faces": {"nope": {"tolerance": 0.02}}}"#,
            "has no face 'nope'",
        ),
        (
            &*format!(r#"{{"faces": {{"{face}": {{"tolerence": 0.02}}}}}}"#),
            "unknown field `tolerence`",
        ),
        (
            &*format!(r#"{{"faces": {{"{face}": {{"role": "done"}}}}}}"#),
            "not a role",
        ),
    ] {
        std::fs::write(&side, text).unwrap();
        let out = cas(&["localize", "--model", p, "--points", csv.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(reason) && err.contains(".step.json"), "{err}");
    }
    // `cas model import` (without --sidecar) converts to the model JSON, taking the sidecar's
    // tolerance along: the same fit from PART.json as from PART.step.
    std::fs::write(
        &side,
        serde_json::json!({"faces": {face: {"role": "finished", "tolerance": 0.02}}}).to_string(),
    )
    .unwrap();
    let json_path = step.with_extension("json");
    let out = cas(&["model", "import", p]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    let faces = doc["faces"].as_array().unwrap();
    assert_eq!(faces.len(), 9);
    assert!(faces.iter().all(|f| f["boundary"]["loops"].is_array()));
    let toleranced: Vec<&Value> = faces.iter().filter(|f| f["tolerance"] == 0.02).collect();
    assert_eq!(toleranced.len(), 1);
    assert_eq!(toleranced[0]["id"], face.as_str());
    let from_json = localized_with_zones(json_path.to_str().unwrap(), &csv);
    let from_step = localized_with_zones(p, &csv);
    assert_eq!(from_json["transform"], from_step["transform"]);
    assert_eq!(from_json["faces"], from_step["faces"]);
}

#[test]
fn broken_step_files_exit_2_naming_the_instance() {
    let text = std::fs::read_to_string(corpus("block-bore")).unwrap();
    // The first DIRECTION made zero, a vertex moved off its edges, the solid and shell removed,
    // a reference to an instance that does not exist, a syntax error.
    let line_of = |id: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("{id} =")))
            .unwrap()
            .to_string()
    };
    let refs = |l: &str| -> Vec<String> {
        l.split('#')
            .skip(2)
            .map(|r| {
                format!(
                    "#{}",
                    r.split(|c: char| !c.is_ascii_digit()).next().unwrap()
                )
            })
            .collect()
    };
    // The axis of the first cylinder's placement.
    let cyl = text
        .lines()
        .find(|l| l.contains("CYLINDRICAL_SURFACE("))
        .unwrap();
    let axis_id = refs(&line_of(&refs(cyl)[0]))[1].clone();
    let zero = text.replacen(
        &line_of(&axis_id),
        &format!("{axis_id} = DIRECTION('',(0.,0.,0.));"),
        1,
    );
    // The first edge of the first loop taken from the second loop instead.
    let loops: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("EDGE_LOOP("))
        .take(2)
        .collect();
    let (e1, e2) = (refs(loops[0])[0].clone(), refs(loops[1])[0].clone());
    let moved = text.replacen(
        loops[0],
        &loops[0].replacen(&format!("({e1},"), &format!("({e2},"), 1),
        1,
    );
    assert_ne!(moved, text);
    let no_solid: String = text
        .lines()
        .filter(|l| !l.contains("MANIFOLD_SOLID_BREP") && !l.contains("CLOSED_SHELL"))
        .collect::<Vec<_>>()
        .join("\n");
    let dangling = text.replacen("ADVANCED_FACE('',(", "ADVANCED_FACE('',(#999999,", 1);
    let syntax = text.replacen("DATA;", "DATA;\n#1 = = ;", 1);
    // A B-spline surface whose knots do not fit its control grid (multiplicities 4, 3).
    let free = std::fs::read_to_string(corpus("freeform")).unwrap();
    let knots = free.replacen(
        ".F.,.F.,.F.,(4,4),(4,4),(0.,1.),(0.,1.),",
        ".F.,.F.,.F.,(4,3),(4,4),(0.,1.),(0.,1.),",
        1,
    );
    assert_ne!(knots, free);
    // A transformation no relationship uses places nothing; two representations placed into
    // each other are a cycle.
    let transformation = "DATA;\n#900001 = ITEM_DEFINED_TRANSFORMATION('','',#900002,#900003);\n#900002 = AXIS2_PLACEMENT_3D('',#900004,$,$);\n#900003 = AXIS2_PLACEMENT_3D('',#900005,$,$);\n#900004 = CARTESIAN_POINT('',(0.,0.,0.));\n#900005 = CARTESIAN_POINT('',(10.,0.,0.));";
    let unused = text.replacen("DATA;", transformation, 1);
    let f = temp("unused.step", &unused);
    assert_eq!(
        cas(&["model", "info", f.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let cycle = unused.replacen(
        "DATA;",
        "DATA;\n#900010 = SHAPE_REPRESENTATION('',(#900003),#519);\n#900011 = (REPRESENTATION_RELATIONSHIP('','',#10,#900010) REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#900001) SHAPE_REPRESENTATION_RELATIONSHIP());\n#900012 = ITEM_DEFINED_TRANSFORMATION('','',#900003,#900002);\n#900013 = (REPRESENTATION_RELATIONSHIP('','',#900010,#10) REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#900012) SHAPE_REPRESENTATION_RELATIONSHIP());",
        1,
    );
    for (bad, reason) in [
        (cycle, "a cycle of placements"),
        (knots, "inconsistent B-spline surface"),
        (zero, "zero-length"),
        (moved, "does not close"),
        (no_solid, "no solid or shell"),
        (dangling, "#999999 is referenced but not defined"),
        (
            syntax,
            "bad.step:10: column 6: instance #1: expected an entity name",
        ),
    ] {
        let f = temp("bad.step", &bad);
        let out = cas(&["model", "info", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{reason}: {err}");
        assert!(err.contains(reason), "{reason}: {err}");
        assert!(err.contains("bad.step"), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
}

/// The scan issue on a STEP part: noise-free unlabelled points (no face column) on the block
/// with a bore and a counterbore, from starts 1e-9 to 30° (and 2 mm) off, end at the pose of the
/// labelled fit, the truth.
#[test]
fn unlabelled_points_on_a_step_part() {
    let path = corpus("block-bore");
    let m = model(&path);
    let mut rng = Rng::new(29);
    for (k, angle) in [1e-9f64, 1e-3, 0.1, 10.0, 30.0].into_iter().enumerate() {
        let truth = SE3::exp(&Twist::new(
            rng.unit_vector() * rng.range(0.0, 200.0),
            rng.unit_vector() * rng.range(0.0, 3.0),
        ));
        let pts = on_faces(&m, 12, &mut rng);
        let ms: Vec<Measurement> = pts
            .iter()
            .map(|(p, _, _)| Measurement::new(truth.act_point(p), String::new()))
            .collect();
        let off = SE3::exp(&Twist::new(
            rng.unit_vector() * 2.0 * (angle / 30.0),
            rng.unit_vector() * angle.to_radians(),
        ));
        let j = localized_at_truth(&path, &ms, &truth, &off, &format!("start {k} ({angle}°)"));
        assert_eq!(j["assignment"].as_array().unwrap().len(), ms.len());
    }
}

/// A surface this reader does not support (the freeform part's sides turned into
/// CURVE_BOUNDED_SURFACE): `cas model info` says so (exit 2, naming the face and the option), and with
/// `--skip-unsupported` lists the B-spline top and bottom and the four skipped faces.
#[test]
fn unsupported_faces_are_named_or_skipped() {
    let text = std::fs::read_to_string(corpus("freeform"))
        .unwrap()
        .replace("SURFACE_OF_LINEAR_EXTRUSION", "CURVE_BOUNDED_SURFACE");
    let f = temp("offset.step", &text);
    let path = f.to_str().unwrap();
    let out = cas(&["model", "info", path]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("CURVE_BOUNDED_SURFACE is not supported yet"),
        "{err}"
    );
    assert!(
        err.contains("--skip-unsupported") && err.contains("in face #"),
        "{err}"
    );
    // Every --model command takes --skip-unsupported: the deviations of a point from the faces
    // that are read, the skipped ones listed on stderr.
    let pts = temp("p.csv", "x,y,z\n10,10,10\n");
    let dev = [
        "deviations",
        "--model",
        path,
        "--points",
        pts.to_str().unwrap(),
    ];
    assert_eq!(cas(&dev).status.code(), Some(2));
    let out = cas(&[&dev[..], &["--skip-unsupported", "--json"]].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert_eq!(err.matches("skipped:").count(), 4, "{err}");
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["points"].as_array().unwrap().len(), 1, "{j}");
    let j = cas_json(&["model", "info", path, "--skip-unsupported", "--json"]);
    assert_eq!(j["faces"].as_array().unwrap().len(), 2);
    assert_eq!(j["skipped"].as_array().unwrap().len(), 4);
    for f in j["faces"].as_array().unwrap() {
        assert_eq!(f["type"], "B_SPLINE_SURFACE_WITH_KNOTS");
    }
    // The way on that the message names: the model of the supported faces, as model JSON.
    let out_json = temp("supported.json", "");
    let out = cas(&[
        "model",
        "import",
        path,
        "--skip-unsupported",
        "--out",
        out_json.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let m = Model::from_json_str(&std::fs::read_to_string(&out_json).unwrap()).unwrap();
    assert_eq!(m.faces().len(), 2);
    assert!(m.faces().iter().all(|f| f.boundary().is_some()));
}

/// Assemblies (`surfaces/tests/step/make_assembly.py`): one box placed twice. Unlabelled points
/// on the second placement localize with `--solid 2` to the pose they give on that box exported
/// alone (`one-box.step`), the truth; points on both placements localize the whole assembly.
/// `cas model info` lists the two solids with their placements.
#[test]
fn assembly_components_picked_by_solid() {
    let two = corpus("two-boxes");
    let alone = corpus("one-box");
    let info = cas_json(&["model", "info", &two, "--json"]);
    let solids = info["solids"].as_array().unwrap();
    assert_eq!(solids.len(), 2);
    assert_eq!(solids[1]["path"], "2");
    assert_eq!(solids[1]["faces"], 6);
    // Placement 2: 90° about z, then (0, 50, 5).
    let t = &solids[1]["transform"];
    assert!((t[0][1].as_f64().unwrap() + 1.0).abs() < 1e-12, "{t}");
    assert!((t[1][3].as_f64().unwrap() - 50.0).abs() < 1e-12, "{t}");
    let m = model(&two);
    let mut rng = Rng::new(41);
    let truth = SE3::exp(&Twist::new(
        Vector3::new(0.4, -0.3, 0.8),
        Vector3::new(0.01, 0.02, -0.015),
    ));
    let pts = on_faces(&m, 10, &mut rng);
    let unlabelled = |keep: &dyn Fn(&str) -> bool| -> Vec<Measurement> {
        pts.iter()
            .filter(|(_, _, f)| keep(f))
            .map(|(p, _, _)| Measurement::new(truth.act_point(p), String::new()))
            .collect()
    };
    let second = unlabelled(&|f| f.starts_with("2/"));
    let both = unlabelled(&|_| true);
    let run = |model: &str, ms: &[Measurement], solid: Option<&str>| -> SE3<f64> {
        let csv = temp("p.csv", &points_csv(ms));
        let mut args = vec![
            "localize",
            "--model",
            model,
            "--points",
            csv.to_str().unwrap(),
            "--json",
        ];
        if let Some(s) = solid {
            args.extend(["--solid", s]);
        }
        let j = cas_json(&args);
        assert_eq!(j["status"], "converged", "{model} {solid:?}");
        pose_of(&j)
    };
    for (pose, what) in [
        (run(&two, &second, Some("2")), "--solid 2"),
        (run(&alone, &second, None), "the box alone"),
        (run(&two, &both, None), "both boxes"),
    ] {
        let e = truth.error_to(&pose);
        assert!(e.rotation < 1e-9 && e.translation < 1e-9, "{what}: {e:?}");
    }
    // A selector that picks nothing names the solids.
    let csv = temp("p.csv", &points_csv(&second));
    let out = cas(&[
        "localize",
        "--model",
        &two,
        "--points",
        csv.to_str().unwrap(),
        "--solid",
        "3",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no solid matches --solid '3'") && err.contains("2 '2'"),
        "{err}"
    );
}

/// A loop whose edges end 0.01 mm apart at the vertex they share (ten times the default
/// tolerance): imported, the gap listed per face as a warning by `cas model info` (its table
/// and its JSON) and on stderr by a command that reads the model.
#[test]
fn gaps_beyond_the_tolerance_are_warned_per_face() {
    let text = std::fs::read_to_string(corpus("block-bore")).unwrap();
    let vertex = "#374 = CARTESIAN_POINT('',(36.,20.,0.));";
    assert!(text.contains(vertex));
    let moved = text.replacen(vertex, "#374 = CARTESIAN_POINT('',(36.01,20.,0.));", 1);
    let path = temp("gap.step", &moved);
    let path = path.to_str().unwrap();
    let j = cas_json(&["model", "info", path, "--json"]);
    let warnings = j["warnings"].as_array().unwrap();
    assert!(!warnings.is_empty(), "{j}");
    for w in warnings {
        let w = w.as_str().unwrap();
        assert!(w.starts_with("face f") && w.contains("1.000e-2 mm"), "{w}");
    }
    let table = cas(&["model", "info", path]);
    assert_eq!(table.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&table.stdout).contains("warning: face f"));
    let csv = temp("gap-points.csv", "x,y,z\n10,10,15\n");
    let out = cas(&[
        "deviations",
        "--model",
        path,
        "--points",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cas: warning:") && err.contains("1.000e-2 mm"),
        "{err}"
    );
}

/// A scan of numbers only (x,y,z per line, no header: as scanners export it) is read by
/// `cas deviations` and `cas localize` as the same points in an XYZ file.
#[test]
fn a_headerless_csv_is_a_scan_of_unlabelled_points() {
    let rows = "10,10,15\n20,20,15\n50,30,5\n";
    let csv = temp("scan-nohdr.csv", rows);
    let xyz = temp("scan-nohdr.xyz", &rows.replace(',', " "));
    let model = corpus("block-bore");
    let model = model.as_str();
    let a = cas_json(&[
        "deviations",
        "--model",
        model,
        "--points",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let b = cas_json(&[
        "deviations",
        "--model",
        model,
        "--points",
        xyz.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(a["points"], b["points"]);
    assert_eq!(a["points"].as_array().unwrap().len(), 3);
    // Too few for a pose, and said so (not a header complaint).
    let out = cas(&[
        "localize",
        "--model",
        model,
        "--points",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot determine a pose"), "{err}");
}
