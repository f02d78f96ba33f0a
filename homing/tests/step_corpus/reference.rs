//! The corpus and OCCT's reference values, and the check of one part against them: face
//! types, areas, and the distances of the reference points to each face and to the nearest face.

#![allow(dead_code)]

use homing::HomeSurface;
use nalgebra::Vector3;
use surfaces::step::{import, parse, ImportOptions};

pub fn corpus(name: &str) -> (surfaces::step::Imported, serde_json::Value) {
    corpus_with(name, &ImportOptions::default())
}

pub fn step_text(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    std::fs::read_to_string(dir.join(format!("{name}.step"))).unwrap()
}

pub fn corpus_with(
    name: &str,
    options: &ImportOptions,
) -> (surfaces::step::Imported, serde_json::Value) {
    corpus_text(name, &step_text(name), options)
}

/// `text` imported, with the reference values of the corpus part `name`.
pub fn corpus_text(
    name: &str,
    text: &str,
    options: &ImportOptions,
) -> (surfaces::step::Imported, serde_json::Value) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    let x = parse(text).unwrap();
    let imported = import(&x, name, options).unwrap();
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(format!("{name}.ref.json"))).unwrap(),
    )
    .unwrap();
    (imported, r)
}

/// The point of a reference row, `{"point": [x, y, z], …}`.
pub fn point_of(row: &serde_json::Value) -> Vector3<f64> {
    let p: Vec<f64> = row["point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Vector3::new(p[0], p[1], p[2])
}

pub fn check(name: &str) {
    check_with(name, &ImportOptions::default());
}

/// The reference's faces that were imported: all, or with `skip_unsupported` those of a
/// supported type (the order of the shell is kept by both).
pub fn check_with(name: &str, options: &ImportOptions) {
    check_text(name, &step_text(name), options, false);
}

/// The checks of [`check_with`] on `text`, a variant of the part `name` with the same geometry;
/// `swept`: its analytic surfaces written as sweeps (other STEP types, the same faces).
pub fn check_text(name: &str, text: &str, options: &ImportOptions, swept: bool) {
    let (imp, r) = corpus_text(name, text, options);
    let faces = imp.model.faces();
    let kept: Vec<usize> = r["faces"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, f)| f["type"] != "SURFACE_OF_LINEAR_EXTRUSION" || !options.skip_unsupported)
        .map(|(i, _)| i)
        .collect();
    let want: Vec<&str> = kept
        .iter()
        .map(|&i| r["faces"][i]["type"].as_str().unwrap())
        .collect();
    if !swept {
        assert_eq!(
            imp.surface_types, want,
            "{name}: the faces and their types, in order"
        );
    }
    let mut worst_area = 0.0f64;
    for (i, &k) in kept.iter().enumerate() {
        let occt = r["faces"][k]["area"].as_f64().unwrap();
        let rel = (imp.areas[i] - occt).abs() / occt;
        worst_area = worst_area.max(rel);
        assert!(
            rel <= 1e-6,
            "{name}: face {} ({}) area {} vs OCCT's {occt}",
            faces[i].id(),
            want[i],
            imp.areas[i]
        );
    }
    eprintln!("{name}: areas within {worst_area:.1e} relative of OCCT's");
    let solvers: Vec<HomeSurface> = faces.iter().map(HomeSurface::new).collect();
    // The same faces through the model JSON (`boundary` carries the loops): the same distances.
    let text = imp.model.to_json_string();
    let back = surfaces::Model::from_json_str(&text).unwrap();
    // (Written again, the text is the same; a rewritten file's frames made of cross products
    // may differ in the last digit, renormalized when read: the distances are compared.)
    if !swept {
        assert_eq!(back.to_json_string(), text, "{name}: the JSON round trip");
    }
    let from_json: Vec<HomeSurface> = back.faces().iter().map(HomeSurface::new).collect();
    let mut worst_json = 0.0f64;
    let mut worst_at = String::new();
    let (mut worst_face, mut worst_shape, mut nearer) = (0.0f64, 0.0f64, 0usize);
    let mut farther: Vec<f64> = Vec::new();
    for row in r["points"].as_array().unwrap() {
        let q = point_of(row);
        let mut best = f64::INFINITY;
        for (i, s) in solvers.iter().enumerate() {
            let ours = s.foot_point(&q, None).unwrap().signed_distance.abs();
            let json = from_json[i]
                .foot_point(&q, None)
                .unwrap()
                .signed_distance
                .abs();
            worst_json = worst_json.max((json - ours).abs());
            let occt = row["faces"][kept[i]].as_f64().unwrap();
            best = best.min(ours);
            if ours > occt + 1e-9 {
                farther.push(ours - occt);
            }
            assert!(
                ours <= occt + 1e-9,
                "{name}: face {} ({}) at {q}: ours {ours} farther than OCCT's {occt}",
                faces[i].id(),
                want[i]
            );
            if ours < occt - 1e-6 {
                nearer += 1;
            }
            if (ours - occt).abs() > worst_face {
                worst_face = (ours - occt).abs();
                worst_at = format!(
                    "face {} ({}) at {:?}, ours {ours:.9} OCCT {occt:.9}",
                    faces[i].id(),
                    want[i],
                    q.as_slice()
                );
            }
        }
        // OCCT's distance to the solid is 0 inside it; to its boundary it is the nearest face's.
        let all = row["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let occt = kept
            .iter()
            .map(|&k| row["faces"][k].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let solid = row["shape"].as_f64().unwrap();
        assert!(
            solid == 0.0 || (solid - all).abs() < 1e-9,
            "{name}: the reference itself at {q}: solid {solid}, faces {all}"
        );
        assert!(
            best <= occt + 1e-9,
            "{name}: nearest face at {q}: ours {best}, OCCT {occt}"
        );
        worst_shape = worst_shape.max((best - occt).abs());
    }
    eprintln!("{name}: {} faces; worst |ours − OCCT| per face {worst_face:.1e} mm, nearest face {worst_shape:.1e} mm; {nearer} face distances nearer than OCCT's by > 1e-6; {} farther by > 1e-9 (worst {:.1e})", faces.len(), farther.len(), farther.iter().copied().fold(0.0, f64::max));
    eprintln!("{name}: the largest difference: {worst_at}");
    assert!(farther.is_empty());
    assert!(
        worst_json <= 1e-12,
        "{name}: read back from the model JSON, distances differ by {worst_json:e}"
    );
    // The acceptance asks for 1e-6; every part agrees to 6e-12, and 1e-9 catches what 1e-6
    // let through (B-spline edge ends found on 400 samples only: 5.9e-7 mm on freeform-holed).
    assert!(worst_face <= 1e-9, "{name}: {worst_face}");
    assert!(worst_shape <= 1e-9, "{name}: {worst_shape}");
}

/// The surface types of this crate of a model's faces, in order.
pub fn types(m: &surfaces::Model) -> Vec<&'static str> {
    m.faces().iter().map(|f| f.surface().type_name()).collect()
}

/// The surface types of the faces of a corpus part, in file order.
pub fn kinds(name: &str) -> Vec<&'static str> {
    types(&corpus(name).0.model)
}
