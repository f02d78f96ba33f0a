//! The worked example of docs/gdt/ (`cargo xtask reproduce gdt`): `cas gdt` on the committed
//! points of three NIST parts, each control's value against the closed form of the deviation
//! the example built into its faces (`docs/gdt/expected.json`, written from the construction:
//! a stepped plane δ, 2δ for a profile; a hole moved d, 2d; the sizes of a hole nominal or
//! moved, its nominal), and every control and size check evaluated there has an expected value.

mod common;
use common::*;

#[test]
fn the_worked_example_computes_the_values_its_construction_gives() {
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(in_repo("docs/gdt/expected.json")).unwrap())
            .unwrap();
    for (name, file) in [
        ("ctc02", "nist_ctc_02_asme1_ap242-e2.stp"),
        ("ctc03", "nist_ctc_03_asme1_ap242-e2.stp"),
        ("ftc07", "nist_ftc_07_asme1_ap242-e2.stp"),
    ] {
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
            let inside = w >= z["lower"].as_f64().unwrap() - 1e-9
                && w <= z["upper"].as_f64().unwrap() + 1e-9;
            assert_eq!(z["pass"], inside, "{name} {id}");
            failed |= z["pass"] == false;
        }
        assert_eq!(code, if failed { 3 } else { 0 }, "{name}");
    }
}
