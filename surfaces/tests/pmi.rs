//! The semantic PMI of NIST's seven AP242 test parts (`tests/pmi/`) against OpenCASCADE's
//! independent reading of the same files (its XCAF GD&T reader): the multiset of (tolerance
//! type, value, material modifier, zone) and of (dimension type, value, plus, minus). Where the
//! two differ, the file decides; each difference is listed below with the entities that show
//! it. Every tolerance and dimension names faces except the few whose shape aspect names no
//! face of the model, and those are in `unmapped` with the reason.

use std::collections::BTreeMap;
use surfaces::step::{import, parse, ImportOptions, Imported};

fn read(file: &str) -> (Imported, serde_json::Value) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pmi");
    let text = String::from_utf8_lossy(&std::fs::read(dir.join(file)).unwrap()).into_owned();
    let occt: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(format!("{file}.occ-pmi.json"))).unwrap(),
    )
    .unwrap();
    let imp = import(&parse(&text).unwrap(), file, &ImportOptions::default()).unwrap();
    (imp, occt)
}

/// OCCT's name of our characteristic.
fn occt_type(characteristic: &str) -> &'static str {
    match characteristic {
        "flatness" => "Flatness",
        "straightness" => "Straightness",
        "circularity" => "CircularityOrRoundness",
        "cylindricity" => "Cylindricity",
        "profile" => "ProfileOfSurface",
        "profile_line" => "ProfileOfLine",
        "position" => "Position",
        "coaxiality" => "Concentricity",
        "symmetry" => "Symmetry",
        "parallelism" => "Parallelism",
        "perpendicularity" => "Perpendicularity",
        "angularity" => "Angularity",
        "circular_runout" => "CircularRunout",
        "total_runout" => "TotalRunout",
        other => panic!("unknown characteristic {other}"),
    }
}

/// OCCT's dimension type of our kind.
fn occt_kind(kind: &str) -> String {
    match kind {
        "diameter" => "Size_Diameter".into(),
        "radius" => "Size_Radius".into(),
        "thickness" => "Size_Thickness".into(),
        "spherical_diameter" => "Size_SphericalDiameter".into(),
        "spherical_radius" => "Size_SphericalRadius".into(),
        "angular_size" => "Size_Angular".into(),
        "linear_distance" => "Location_LinearDistance".into(),
        "angular_location" => "Location_Angular".into(),
        other => format!("ours:{other}"),
    }
}

fn num(x: Option<f64>) -> String {
    x.map_or("-".into(), |x| format!("{:.6}", x + 0.0))
}

fn multiset(keys: impl IntoIterator<Item = String>) -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for k in keys {
        *m.entry(k).or_default() += 1;
    }
    m
}

/// Our tolerances and dimensions, and OCCT's, as multisets of keys.
fn keys(imp: &Imported, occt: &serde_json::Value) -> [BTreeMap<String, usize>; 4] {
    let ours_t = imp.pmi.tolerances.iter().map(|t| {
        let material = if t.modifiers.iter().any(|m| m == "mmc") {
            "M"
        } else if t.modifiers.iter().any(|m| m == "lmc") {
            "L"
        } else {
            "None"
        };
        let zone = match t.zone.as_str() {
            "width" => "None",
            "diameter" => "Diameter",
            "spherical_diameter" => "SphericalDiameter",
            other => other,
        };
        format!(
            "{} {} {material} {zone}",
            occt_type(t.characteristic),
            num(Some(t.value))
        )
    });
    let last = |s: &str| s.rsplit('_').next().unwrap().to_string();
    let occt_t = occt["tolerances"].as_array().unwrap().iter().map(|t| {
        format!(
            "{} {} {} {}",
            last(t["type"].as_str().unwrap()),
            num(t["value"].as_f64()),
            last(t["material"].as_str().unwrap()),
            last(t["zone"].as_str().unwrap())
        )
    });
    let ours_d = imp.pmi.dimensions.iter().map(|d| {
        format!(
            "{} {} {} {}",
            occt_kind(&d.kind),
            num(d.nominal),
            num(d.plus),
            num(d.minus)
        )
    });
    // OCCT's presentation-only callouts (DimensionPresentation, CommonLabel) are no
    // semantic dimensions.
    let occt_d = occt["dimensions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| {
            let t = d["type"].as_str().unwrap();
            !t.ends_with("DimensionPresentation") && !t.ends_with("CommonLabel")
        })
        .map(|d| {
            format!(
                "{} {} {} {}",
                d["type"]
                    .as_str()
                    .unwrap()
                    .trim_start_matches("XCAFDimTolObjects_DimensionType_"),
                num(d["value"].as_f64()),
                num(d["plus"].as_f64()),
                num(d["minus"].as_f64())
            )
        });
    [
        multiset(ours_t),
        multiset(occt_t),
        multiset(ours_d),
        multiset(occt_d),
    ]
}

/// One part: OCCT's multisets with `replaced` (OCCT's key, ours, the file's reason) and our
/// `extra` tolerances and dimensions (key, reason) equal ours; the instances that name no
/// face are exactly `faceless` and are in `unmapped`, which holds nothing else.
fn check(file: &str, replaced: &[(&str, &str)], extra: &[&str], faceless: &[u64]) -> Imported {
    let (imp, occt) = read(file);
    let [ours_t, mut occt_t, ours_d, mut occt_d] = keys(&imp, &occt);
    for (theirs, ours) in replaced {
        for m in [&mut occt_t, &mut occt_d] {
            if let Some(c) = m.get_mut(*theirs) {
                *c -= 1;
                if *c == 0 {
                    m.remove(*theirs);
                }
                *m.entry(ours.to_string()).or_default() += 1;
                break;
            }
        }
    }
    for k in extra {
        let m = if ours_t.contains_key(*k) {
            &mut occt_t
        } else {
            &mut occt_d
        };
        *m.entry(k.to_string()).or_default() += 1;
    }
    assert_eq!(ours_t, occt_t, "{file}: the tolerances");
    assert_eq!(ours_d, occt_d, "{file}: the dimensions");
    let mut without: Vec<u64> = imp
        .pmi
        .tolerances
        .iter()
        .filter(|t| t.faces.is_empty())
        .map(|t| t.instance)
        .chain(
            imp.pmi
                .dimensions
                .iter()
                .filter(|d| d.faces.is_empty())
                .map(|d| d.instance),
        )
        .collect();
    without.sort_unstable();
    let mut unmapped: Vec<u64> = imp.pmi.unmapped.iter().map(|u| u.instance).collect();
    unmapped.sort_unstable();
    assert_eq!(without, faceless, "{file}: what names no face");
    assert_eq!(
        unmapped, faceless,
        "{file}: unmapped: {:?}",
        imp.pmi.unmapped
    );
    assert!(imp.pmi.invalid.is_empty(), "{file}: {:?}", imp.pmi.invalid);
    assert!(
        imp.pmi.datums.iter().all(|d| !d.faces.is_empty()),
        "{file}: every datum has faces: {:?}",
        imp.pmi.datums
    );
    imp
}

#[test]
fn ctc_01() {
    let imp = check(
        "nist_ctc_01_asme1_ap242-e1.stp",
        &[
            // Two linear distances (#24, #25) and two diameters (#126, #127) have no
            // DIMENSIONAL_CHARACTERISTIC_REPRESENTATION: no value. OCCT makes each a
            // 'Location_None' of value 0.
            (
                "Location_None 0.000000 - -",
                "Location_LinearDistance - - -",
            ),
            (
                "Location_None 0.000000 - -",
                "Location_LinearDistance - - -",
            ),
            ("Location_None 0.000000 - -", "Size_Diameter - - -"),
            ("Location_None 0.000000 - -", "Size_Diameter - - -"),
            // #108 and #109: 'nominal value' 35, 'upper limit' 35.2, 'lower limit' 34.8 in the
            // SHAPE_DIMENSION_REPRESENTATION; OCCT keeps the nominal only.
            (
                "Size_Diameter 35.000000 - -",
                "Size_Diameter 35.000000 0.200000 0.200000",
            ),
            (
                "Size_Diameter 35.000000 - -",
                "Size_Diameter 35.000000 0.200000 0.200000",
            ),
        ],
        &[],
        &[],
    );
    // Datum A is the face flatness controls; B and C the two halves of the Ø35 bores.
    let flat = imp
        .pmi
        .tolerances
        .iter()
        .find(|t| t.characteristic == "flatness")
        .unwrap();
    let a = imp.pmi.datums.iter().find(|d| d.label == "A").unwrap();
    assert_eq!(flat.faces, a.faces);
    let positions: Vec<_> = imp
        .pmi
        .tolerances
        .iter()
        .filter(|t| t.characteristic == "position")
        .collect();
    assert_eq!(positions.len(), 2);
    assert!(positions.iter().all(|t| t.datums == ["A", "B", "C"]));
}

#[test]
fn ctc_02() {
    let imp = check("nist_ctc_02_asme1_ap242-e2.stp", &[], &[], &[]);
    // Datum references with material boundaries: DATUM_REFERENCE_COMPARTMENT #146 and #148
    // (LEAST_MATERIAL_REQUIREMENT on H and J), #154, #155 (MAXIMUM on E, F).
    let frames: Vec<Vec<String>> = imp
        .pmi
        .tolerances
        .iter()
        .map(|t| t.datums.clone())
        .collect();
    assert!(frames.contains(&vec!["G".into(), "H(L)".into(), "J(L)".into()]));
    assert!(frames.contains(&vec!["D".into(), "E(M)".into(), "F(M)".into()]));
    // Three unequally disposed profiles (UNEQUALLY_DISPOSED_GEOMETRIC_TOLERANCE #374, #376,
    // #379: 0, 0.5 and 2.5 of a 2.5 zone).
    let mut displaced: Vec<f64> = imp
        .pmi
        .tolerances
        .iter()
        .filter_map(|t| t.displacement)
        .collect();
    displaced.sort_by(f64::total_cmp);
    assert_eq!(displaced.len(), 3);
    for (d, want) in displaced.iter().zip([0.0, 0.5, 2.5]) {
        assert!((d - want).abs() < 1e-9, "{displaced:?}");
    }
    // Datums A, B and C are established by datum target points (PLACED_DATUM_TARGET_FEATURE
    // on isolated CARTESIAN_POINTs): their faces are those the points lie on.
    for (label, targets) in [("A", 3), ("B", 4), ("C", 1)] {
        let d = imp.pmi.datums.iter().find(|d| d.label == label).unwrap();
        assert_eq!(d.targets, targets, "{label}");
        assert!(!d.faces.is_empty());
    }
}

#[test]
fn ctc_03() {
    check(
        "nist_ctc_03_asme1_ap242-e2.stp",
        &[("Location_None 0.000000 - -", "Size_Diameter - - -")],
        // #37: a flatness of 0.005 in per 1 in square (GEOMETRIC_TOLERANCE_WITH_DEFINED_AREA_UNIT
        // .RECTANGULAR.), which OCCT does not list.
        &["Flatness 0.127000 None None"],
        &[],
    );
}

#[test]
fn ctc_04() {
    let imp = check(
        "nist_ctc_04_asme1_ap242-e1.stp",
        &[],
        // #18891 (position Ø0.75 of a pattern of tapped holes) and #18938 (their Ø12 size):
        // their COMPOSITE_GROUP_SHAPE_ASPECT #18866 names only the threads' supplemental
        // cylinders (GEOMETRIC_CURVE_SET 'Thread Cylinder.1', …, in a
        // CONSTRUCTIVE_GEOMETRY_REPRESENTATION), no face; OCCT drops both.
        &[
            "Position 0.750000 None Diameter",
            "Size_Diameter 12.000000 - -",
        ],
        &[18891, 18938],
    );
    // A composite frame: GEOMETRIC_TOLERANCE_RELATIONSHIP 'composite' #18733 (#18715 over
    // #18730).
    let lower = imp
        .pmi
        .tolerances
        .iter()
        .find(|t| t.instance == 18730)
        .unwrap();
    let upper = imp
        .pmi
        .tolerances
        .iter()
        .find(|t| t.instance == 18715)
        .unwrap();
    assert_eq!(lower.composite_of.as_deref(), Some(upper.id.as_str()));
}

#[test]
fn ctc_05() {
    let imp = check("nist_ctc_05_asme1_ap242-e1.stp", &[], &[], &[]);
    // A common datum A-B (COMMON_DATUM_LIST of DATUM_REFERENCE_ELEMENTs #949, #950) for the
    // three circular runouts.
    let runouts: Vec<_> = imp
        .pmi
        .tolerances
        .iter()
        .filter(|t| t.characteristic == "circular_runout")
        .collect();
    assert_eq!(runouts.len(), 3);
    assert!(runouts.iter().all(|t| t.datums == ["A-B"]));
    // The straightness (#957) of a line element named by a TRIMMED_CURVE: the face it lies on.
    let s = imp
        .pmi
        .tolerances
        .iter()
        .find(|t| t.characteristic == "straightness")
        .unwrap();
    assert_eq!(s.faces.len(), 1);
}

#[test]
fn ftc_06() {
    check(
        "nist_ftc_06_asme1_ap242-e2.stp",
        &[],
        // #348: a surface profile of 0.05 in whose SHAPE_ASPECT #2818 has no usage at all.
        &["ProfileOfSurface 1.270000 None None"],
        &[348],
    );
}

#[test]
fn ftc_07() {
    check(
        "nist_ftc_07_asme1_ap242-e2.stp",
        &[
            // #16188: 'nominal value' 0.017 in, 'lower limit' 0.012, 'upper limit' 0.022
            // (#16184-#16186); OCCT gives 0.0195 in without limits.
            (
                "Size_Radius 0.495300 - -",
                "Size_Radius 0.431800 0.127000 0.127000",
            ),
        ],
        &[
            // #14257: flatness 0.01 in per a circular area of 1 in (DEFINED_AREA_UNIT .CIRCULAR.).
            "Flatness 0.254000 None None",
            // #13917: a profile of 0.06 in of the whole part (its target is the
            // PRODUCT_DEFINITION_SHAPE #15).
            "ProfileOfSurface 1.524000 None None",
        ],
        &[],
    );
}
