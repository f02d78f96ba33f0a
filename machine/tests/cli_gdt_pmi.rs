//! `cas gdt` on a STEP file without `--spec`: the drawing's own GD&T (its AP242 semantic PMI)
//! evaluated, on NIST's CTC 01 and CTC 03 measured by points sampled on their exact faces.
//! Closed forms of the constructions: on the nominal part every control evaluated measures 0
//! (within 1e-6) and passes, and a hole's MMC bonus is its tolerance to MMC (nominal at
//! 11.1252 ± 0.127: 0.127); with the points of CTC 01's face Perpendicularity.1 controls set at
//! two levels δ apart along its normal (a plane perpendicular to datum A), that control
//! measures δ (the two planes of the nominal orientation that hold them) and the others stay 0,
//! beyond its 1.5 it fails (exit 3); with CTC 03's hole of Position.5 moved by d across its
//! axis, that position measures 2d. The tolerances not evaluated are listed with their reason;
//! `cas model import --spec-out` writes the specification, which `--spec` evaluates to the same
//! results.

mod common;
use common::*;
use std::fmt::Write as _;

const CTC_01: &str = "nist_ctc_01_asme1_ap242-e1.stp";
const PERPENDICULAR: &str = "1103|3312045138";

/// `cas gdt --model MODEL --points POINTS --json` without a spec, its exit status `code`.
fn gdt(model: &str, points: &std::path::Path, code: i32) -> serde_json::Value {
    cas_json_exit(
        &[
            "gdt",
            "--model",
            model,
            "--points",
            points.to_str().unwrap(),
            "--json",
        ],
        code,
    )
}

/// 30 points on every face of CTC 01, those of the perpendicular face at two levels `delta`
/// apart along its normal (every other point raised).
fn points(delta: f64, name: &str) -> std::path::PathBuf {
    let m = model(&nist_pmi(CTC_01));
    let mut rng = lie::random::Rng::new(7);
    let mut s = String::from("x,y,z,face\n");
    let mut k = 0;
    for (p, n, f) in on_faces(&m, 30, &mut rng) {
        let q = if f == PERPENDICULAR {
            k += 1;
            p + n * if k % 2 == 0 { delta } else { 0.0 }
        } else {
            p
        };
        let _ = writeln!(s, "{:.12},{:.12},{:.12},{f}", q.x, q.y, q.z);
    }
    temp(name, &s)
}

fn control<'a>(j: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    j["controls"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap_or_else(|| panic!("no control {id}: {j}"))
}

#[test]
fn the_drawings_gdt_is_evaluated_without_a_spec() {
    let model = nist_pmi(CTC_01);
    let nominal = points(0.0, "ctc01-nominal.csv");
    let j = gdt(&model, &nominal, 0);
    let controls = j["controls"].as_array().unwrap();
    // Perpendicularity.1 and Flatness.1; the two positions (no ⌀ zone in this edition-1
    // file), a profile across a cylinder and a plane, and a profile to A alone (free
    // translations) are listed as not evaluated.
    assert_eq!(controls.len(), 2, "{j}");
    for c in controls {
        assert!(c["value"].as_f64().unwrap().abs() < 1e-6, "{c}");
        assert_eq!(c["pass"], true, "{c}");
    }
    // What is not evaluated says why; with every face measured, nothing is left out for
    // want of points.
    for n in j["not_evaluated"].as_array().unwrap() {
        let reason = n["reason"].as_str().unwrap();
        assert!(!reason.is_empty() && !reason.contains("no points"), "{n}");
    }
    // The tolerances (the dimensions' entries are `d` and their instance).
    let dimension = |id: &str| {
        id.strip_prefix('d')
            .is_some_and(|n| n.split('/').next().unwrap().parse::<u64>().is_ok())
    };
    let skipped_tolerances = j["not_evaluated"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| !dimension(n["id"].as_str().unwrap()))
        .count();
    assert_eq!(
        controls.len() + skipped_tolerances,
        6,
        "CTC 01's six tolerances: {j}"
    );
    // Its diameters with limits are size checks, each at its nominal on the exact faces
    // (⌀35 −0.2/+0, ⌀35 +0.2/−0, ⌀20, ⌀20, ⌀35 ±0.2 twice, ⌀25 ±0.15), and pass.
    let sizes = j["sizes"].as_array().unwrap();
    assert_eq!(sizes.len(), 7, "{j}");
    for z in sizes {
        for k in ["mating", "minimum_material", "least_squares"] {
            assert!(
                (z[k].as_f64().unwrap() - z["nominal"].as_f64().unwrap()).abs() < 1e-6,
                "{z}"
            );
        }
        assert_eq!(z["pass"], true, "{z}");
    }

    let delta = 0.02;
    let raised = points(delta, "ctc01-raised.csv");
    let j = gdt(&model, &raised, 0);
    let perp = control(&j, "Perpendicularity.1");
    assert!(
        (perp["value"].as_f64().unwrap() - delta).abs() < 1e-6,
        "{perp}"
    );
    for c in j["controls"].as_array().unwrap() {
        if c["id"] != "Perpendicularity.1" {
            assert!(c["value"].as_f64().unwrap().abs() < 1e-6, "{c}");
        }
    }
    let far = points(2.0, "ctc01-far.csv");
    let j = gdt(&model, &far, 3);
    let perp = control(&j, "Perpendicularity.1");
    assert!((perp["value"].as_f64().unwrap() - 2.0).abs() < 1e-6);
    assert_eq!(perp["pass"], false);
}

#[test]
fn controls_of_faces_not_measured_are_listed() {
    let m = model(&nist_pmi(CTC_01));
    let mut rng = lie::random::Rng::new(3);
    // Only datum A's face and the perpendicular face.
    let mut s = String::from("x,y,z,face\n");
    for (p, _, f) in on_faces(&m, 30, &mut rng) {
        if f == PERPENDICULAR || f == "1103|3898850384" {
            let _ = writeln!(s, "{:.12},{:.12},{:.12},{f}", p.x, p.y, p.z);
        }
    }
    let path = temp("ctc01-two-faces.csv", &s);
    let j = gdt(&nist_pmi(CTC_01), &path, 0);
    let ids: Vec<&str> = j["controls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["Perpendicularity.1", "Flatness.1"], "{j}");
    let skipped = j["not_evaluated"].as_array().unwrap();
    assert!(
        skipped
            .iter()
            .any(|n| n["id"] == "Position surfacic profile.3"
                && n["reason"].as_str().unwrap().contains("no points on face")),
        "{j}"
    );
    // The text form lists them too.
    let out = cas(&[
        "gdt",
        "--model",
        &nist_pmi(CTC_01),
        "--points",
        path.to_str().unwrap(),
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("not evaluated Position surfacic profile.3: no points on face"),
        "{text}"
    );
    // The verdict says it covers only what was evaluated.
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("were not evaluated") && err.contains("covers the rest only"),
        "{err}"
    );
}

const CTC_03: &str = "nist_ctc_03_asme1_ap242-e2.stp";

/// 24 points on every face of CTC 03, those of the faces `moved` translated by `by`.
fn points_03(moved: &[&str], by: nalgebra::Vector3<f64>, name: &str) -> std::path::PathBuf {
    let m = model(&nist_pmi(CTC_03));
    let mut rng = lie::random::Rng::new(11);
    let mut s = String::from("x,y,z,face\n");
    for (p, _, f) in on_faces(&m, 24, &mut rng) {
        let q = if moved.contains(&f.as_str()) {
            p + by
        } else {
            p
        };
        let _ = writeln!(s, "{:.12},{:.12},{:.12},{f}", q.x, q.y, q.z);
    }
    temp(name, &s)
}

#[test]
fn a_hole_moved_off_its_true_position_measures_twice_the_move() {
    let model_path = nist_pmi(CTC_03);
    let nominal = points_03(&[], nalgebra::Vector3::zeros(), "ctc03-nominal.csv");
    let j = gdt(&model_path, &nominal, 0);
    let controls = j["controls"].as_array().unwrap();
    assert!(controls.len() >= 10, "{j}");
    for c in controls {
        assert!(c["value"].as_f64().unwrap().abs() < 1e-6, "{c}");
        assert_eq!(c["pass"], true, "{c}");
    }
    // Position.3: four holes ⌀11.1252 ± 0.127 (0.438 ± 0.005 in) at MMC, one control per hole.
    let holes: Vec<&serde_json::Value> = controls
        .iter()
        .filter(|c| c["id"].as_str().unwrap().starts_with("Position.3/"))
        .collect();
    assert_eq!(holes.len(), 2, "{j}");
    for c in &holes {
        assert!((c["bonus"].as_f64().unwrap() - 0.127).abs() < 1e-6, "{c}");
    }
    // The hole of Position.5 (f1369, f1370, its two halves) moved 0.3 across its axis.
    let m = model(&model_path);
    let face = m.face("f1369").unwrap();
    let axis = face.placement().act_vector(&nalgebra::Vector3::z());
    let across = axis.cross(&nalgebra::Vector3::x());
    let across = if across.norm() > 0.5 {
        across
    } else {
        axis.cross(&nalgebra::Vector3::y())
    };
    let d = 0.3;
    let moved = points_03(
        &["f1369", "f1370"],
        across.normalize() * d,
        "ctc03-moved.csv",
    );
    let j = gdt(&model_path, &moved, 0);
    // The report shows the size checks under the GD&T, judged in its verdict.
    let page = std::env::temp_dir().join(format!("cas-ctc03-{}.html", std::process::id()));
    let out = cas(&[
        "gdt",
        "--model",
        &model_path,
        "--points",
        moved.to_str().unwrap(),
        "--report",
        page.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<table class=\"grid\" id=\"sizes\">"));
    for z in j["sizes"].as_array().unwrap() {
        assert!(
            html.contains(&format!("<tr><td>{}</td>", z["id"].as_str().unwrap())),
            "{z}"
        );
    }
    assert!(html.contains("class=\"verdict pass\">PASS"));
    let c = control(&j, "Position.5");
    assert!((c["value"].as_f64().unwrap() - 2.0 * d).abs() < 1e-6, "{c}");
    for c in j["controls"].as_array().unwrap() {
        if c["id"] != "Position.5" {
            assert!(c["value"].as_f64().unwrap().abs() < 1e-6, "{c}");
        }
    }
    // The same specification written out and read back with --spec: the same results.
    let spec = std::env::temp_dir().join("cas-ctc03-spec.json");
    let json_model = std::env::temp_dir().join("cas-ctc03-model.json");
    let out = cas(&[
        "model",
        "import",
        &model_path,
        "--out",
        json_model.to_str().unwrap(),
        "--spec-out",
        spec.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("not in the specification Flatness.1: a tolerance per unit"));
    // Every control of the written specification evaluates (Position.1's datums A, B leave
    // the rotation about B's axis free: its zone turns about it) to the same results.
    let k = cas_json(&[
        "gdt",
        "--model",
        &model_path,
        "--points",
        moved.to_str().unwrap(),
        "--spec",
        spec.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(k["controls"], j["controls"]);
}
