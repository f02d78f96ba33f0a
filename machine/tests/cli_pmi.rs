//! `cas model info` on AP242 files with semantic PMI: the pinned keys of `pmi`, the
//! tolerances and dimensions of NIST's CTC 02 as OpenCASCADE reads them (its XCAF reader, an
//! independent implementation: `surfaces/tests/pmi/*.occ-pmi.json`), the feature control
//! frames in the text form, and an empty `pmi` for a file without.

mod common;
use common::*;
use std::collections::BTreeMap;

fn occt(name: &str) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(nist_pmi(&format!("{name}.occ-pmi.json"))).unwrap(),
    )
    .unwrap()
}

const CTC_02: &str = "nist_ctc_02_asme1_ap242-e2.stp";

#[test]
fn model_info_json_has_the_pinned_pmi_keys() {
    let j = cas_json(&["model", "info", &nist_pmi(CTC_02), "--json"]);
    let pmi = &j["pmi"];
    for d in pmi["datums"].as_array().unwrap() {
        assert!(d["label"].is_string(), "{d}");
        assert!(!d["faces"].as_array().unwrap().is_empty(), "{d}");
    }
    for t in pmi["tolerances"].as_array().unwrap() {
        for k in ["id", "characteristic", "zone"] {
            assert!(t[k].is_string(), "{k}: {t}");
        }
        assert!(t["value"].is_number(), "{t}");
        for k in ["modifiers", "datums", "faces"] {
            assert!(t[k].is_array(), "{k}: {t}");
        }
        assert!(!t["faces"].as_array().unwrap().is_empty(), "{t}");
    }
    for d in pmi["dimensions"].as_array().unwrap() {
        assert!(d["id"].is_string() && d["kind"].is_string(), "{d}");
        for k in ["nominal", "plus", "minus"] {
            assert!(d[k].is_number() || d[k].is_null(), "{k}: {d}");
        }
        assert!(d["faces"].is_array(), "{d}");
    }
    assert_eq!(pmi["unmapped"].as_array().unwrap().len(), 0, "{pmi}");
    // Every face named is a face of the model.
    let ids: Vec<&str> = j["faces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["id"].as_str().unwrap())
        .collect();
    for group in ["datums", "tolerances", "dimensions"] {
        for x in pmi[group].as_array().unwrap() {
            for f in x["faces"].as_array().unwrap() {
                assert!(ids.contains(&f.as_str().unwrap()), "{group}: {f}");
            }
        }
    }
}

#[test]
fn model_info_lists_the_tolerances_and_dimensions_opencascade_reads() {
    let j = cas_json(&["model", "info", &nist_pmi(CTC_02), "--json"]);
    let o = occt(CTC_02);
    let count = |it: Vec<String>| {
        let mut m: BTreeMap<String, usize> = BTreeMap::new();
        for k in it {
            *m.entry(k).or_default() += 1;
        }
        m
    };
    let name = |c: &str| match c {
        "profile" => "ProfileOfSurface",
        "profile_line" => "ProfileOfLine",
        "position" => "Position",
        "flatness" => "Flatness",
        "perpendicularity" => "Perpendicularity",
        other => panic!("CTC 02 has no {other}"),
    };
    let ours = count(
        j["pmi"]["tolerances"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                let m: Vec<&str> = t["modifiers"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter_map(|m| m.as_str())
                    .filter(|m| *m == "mmc" || *m == "lmc")
                    .collect();
                format!(
                    "{} {:.6} {} {}",
                    name(t["characteristic"].as_str().unwrap()),
                    t["value"].as_f64().unwrap(),
                    match m.first() {
                        Some(&"mmc") => "M",
                        Some(_) => "L",
                        None => "None",
                    },
                    if t["zone"] == "diameter" {
                        "Diameter"
                    } else {
                        "None"
                    }
                )
            })
            .collect(),
    );
    let last = |v: &serde_json::Value| v.as_str().unwrap().rsplit('_').next().unwrap().to_string();
    let theirs = count(
        o["tolerances"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                format!(
                    "{} {:.6} {} {}",
                    last(&t["type"]),
                    t["value"].as_f64().unwrap(),
                    last(&t["material"]),
                    last(&t["zone"])
                )
            })
            .collect(),
    );
    assert_eq!(ours, theirs);
    let dims = |v: &serde_json::Value, value: &str| {
        count(
            v.as_array()
                .unwrap()
                .iter()
                .filter(|d| {
                    d.get("type")
                        .is_none_or(|t| t == "XCAFDimTolObjects_DimensionType_Size_Diameter")
                })
                .map(|d| {
                    format!(
                        "{:.6} {:.6} {:.6}",
                        d[value].as_f64().unwrap(),
                        d["plus"].as_f64().unwrap(),
                        d["minus"].as_f64().unwrap()
                    )
                })
                .collect(),
        )
    };
    assert_eq!(
        dims(&j["pmi"]["dimensions"], "nominal"),
        dims(&o["dimensions"], "value")
    );
}

#[test]
fn model_info_text_prints_the_feature_control_frames() {
    let out = cas(&["model", "info", &nist_pmi(CTC_02)]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("PMI (AP242 semantic): 10 datums, 22 tolerances, 7 dimensions"),
        "{text}"
    );
    // Position.1: ⌀1.5 at MMC to A, B, C; Perpendicularity.3: ⌀0.1 at LMC to G; the
    // unequally disposed profile of 2.5 with 0.5 outside; a ±0.15 diameter.
    for frame in [
        "⌀1.5 (M) | A | B | C",
        "⌀0.1 (L) | G",
        "2.5 UZ 0.5 | A | B | C",
        "100 ±0.15 mm",
    ] {
        assert!(text.contains(frame), "{frame}: {text}");
    }
}

#[test]
fn a_file_without_pmi_has_an_empty_pmi() {
    let j = cas_json(&["model", "info", &corpus("block-bore"), "--json"]);
    for k in ["datums", "tolerances", "dimensions", "unmapped"] {
        assert_eq!(j["pmi"][k].as_array().map(Vec::len), Some(0), "{k}");
    }
    let out = cas(&["model", "info", &corpus("block-bore")]);
    assert!(!String::from_utf8(out.stdout).unwrap().contains("PMI"));
}

/// CTC 01 or 02 with `from` replaced by `to` (one line of its PMI), as a temporary file.
fn edited(part: &str, from: &str, to: &str, name: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(nist_pmi(part)).unwrap();
    assert!(text.contains(from), "{from}");
    temp(name, &text.replacen(from, to, 1))
}

#[test]
fn invalid_pmi_is_refused_naming_the_instance() {
    let cases = [
        // A usage naming a face the file does not have.
        (
            edited(
                "nist_ctc_01_asme1_ap242-e1.stp",
                "#245=GEOMETRIC_ITEM_SPECIFIC_USAGE('','GDT',#297,#643,#861);",
                "#245=GEOMETRIC_ITEM_SPECIFIC_USAGE('','GDT',#297,#643,#99861);",
                "dangling.stp",
            ),
            ":398: #245 (GEOMETRIC_ITEM_SPECIFIC_USAGE): it references #99861, which the file does not define",
        ),
        // Datum feature A's relationship turned back onto the feature's own aspect: a cycle.
        (
            edited(
                "nist_ctc_01_asme1_ap242-e1.stp",
                "#187=SHAPE_ASPECT_RELATIONSHIP('',$,#34,#37);",
                "#187=SHAPE_ASPECT_RELATIONSHIP('',$,#34,#34);",
                "cycle.stp",
            ),
            "#34 (DATUM_FEATURE): shape aspects or datum references contain themselves: #34 → #34",
        ),
        // A material modifier AP242 does not have.
        (
            edited(
                CTC_02,
                "GEOMETRIC_TOLERANCE_WITH_MODIFIERS((.LEAST_MATERIAL_REQUIREMENT.))",
                "GEOMETRIC_TOLERANCE_WITH_MODIFIERS((.LEAST_MATERIAL.))",
                "modifier.stp",
            ),
            "the tolerance modifier .LEAST_MATERIAL. is not one of AP242's",
        ),
    ];
    for (file, want) in cases {
        for args in [
            vec!["model", "info", file.to_str().unwrap()],
            vec![
                "gdt",
                "--model",
                file.to_str().unwrap(),
                "--points",
                file.to_str().unwrap(),
            ],
        ] {
            let out = cas(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(want), "{args:?}: {err}");
        }
    }
}
