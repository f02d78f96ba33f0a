//! The worked example of docs/gdt/ (`cargo xtask reproduce gdt`): `cas gdt` on the committed
//! points of NIST's seven parts, each control's value against the closed form of the deviation
//! the example built into its faces (`docs/gdt/expected.json`, written from the construction:
//! a stepped plane δ, 2δ for a profile; a hole moved d, 2d; the sizes of a hole nominal or
//! moved, its nominal), and every control and size check evaluated there has an expected value.

mod common;
use common::*;

/// One part of the example: `cas gdt` on its points against `expected.json`.
fn check(name: &str, file: &str) {
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(in_repo("docs/gdt/expected.json")).unwrap())
            .unwrap();

    let (code, j) = cas_exit_json(&[
        "gdt",
        "--model",
        &in_repo(&format!("surfaces/tests/pmi/{file}")),
        "--points",
        &in_repo(&format!("docs/gdt/{name}.csv")),
        "--json",
    ]);
    let want = expected[name]["controls"].as_object().unwrap();
    let controls = j["controls"].as_array().unwrap();
    assert_eq!(controls.len(), want.len(), "{name}: {j}");
    let mut failed = false;
    for c in controls {
        let id = c["id"].as_str().unwrap();
        let w = want[id].as_f64().unwrap_or_else(|| panic!("{name}: {id}"));
        let v = c["value"].as_f64().unwrap();
        assert!((v - w).abs() < 1e-6, "{name} {id}: {v} vs {w}");
        let limit = c["tolerance"].as_f64().unwrap() + c["bonus"].as_f64().unwrap();
        assert_eq!(c["pass"], v <= limit + 1e-12, "{name} {id}");
        failed |= c["pass"] == false;
    }
    // The size checks: every envelope's size the construction's.
    let sizes = expected[name]["sizes"].as_object().unwrap();
    let checks = j["sizes"].as_array().map_or(&[][..], Vec::as_slice);
    assert_eq!(checks.len(), sizes.len(), "{name}: {j}");
    for z in checks {
        let id = z["id"].as_str().unwrap();
        let w = sizes[id].as_f64().unwrap();
        for k in ["mating", "minimum_material", "least_squares"] {
            let v = z[k].as_f64().unwrap();
            assert!((v - w).abs() < 1e-6, "{name} {id} {k}: {v} vs {w}");
        }
        let inside =
            w >= z["lower"].as_f64().unwrap() - 1e-9 && w <= z["upper"].as_f64().unwrap() + 1e-9;
        assert_eq!(z["pass"], inside, "{name} {id}");
        failed |= z["pass"] == false;
    }
    assert_eq!(code, if failed { 3 } else { 0 }, "{name}");
}

#[test]
fn ctc01_computes_the_values_its_construction_gives() {
    check("ctc01", "nist_ctc_01_asme1_ap242-e1.stp");
}

#[test]
fn ctc02_computes_the_values_its_construction_gives() {
    check("ctc02", "nist_ctc_02_asme1_ap242-e2.stp");
}

#[test]
fn ctc03_computes_the_values_its_construction_gives() {
    check("ctc03", "nist_ctc_03_asme1_ap242-e2.stp");
}

#[test]
fn ctc04_computes_the_values_its_construction_gives() {
    check("ctc04", "nist_ctc_04_asme1_ap242-e1.stp");
}

#[test]
fn ctc05_computes_the_values_its_construction_gives() {
    check("ctc05", "nist_ctc_05_asme1_ap242-e1.stp");
}

#[test]
fn ftc06_computes_the_values_its_construction_gives() {
    check("ftc06", "nist_ftc_06_asme1_ap242-e2.stp");
}

#[test]
fn ftc07_computes_the_values_its_construction_gives() {
    check("ftc07", "nist_ftc_07_asme1_ap242-e2.stp");
}
