//! QIF in: `cas gdt --spec PART.qif` reads a QIF document's datums and characteristics as the
//! drawing. On NIST CTC 01 the community's QIF MBD file (an independent reading of the part's
//! PMI by MBDVidia, `tests/qif/nist_ctc_01_asme1_ap242.qif`) and the AP242 file's own PMI give
//! the same tolerances (characteristic, value, datum references, faces) and the same toleranced
//! diameters, and `cas gdt` on the worked example's points gives the same results from both;
//! a results file `cas` wrote reads back as the specification it was evaluated from; bad QIF
//! input exits 2 naming the line and element.

mod common;
use common::{cas, cas_exit_json, in_repo, nist_pmi, temp, validates};
use serde_json::{json, Value};
use std::collections::BTreeSet;

fn ctc01() -> String {
    nist_pmi("nist_ctc_01_asme1_ap242-e1.stp")
}

fn ctc01_qif() -> String {
    in_repo("machine/tests/qif/nist_ctc_01_asme1_ap242.qif")
}

#[test]
fn the_qif_reading_of_ctc01_has_the_tolerances_of_its_ap242_pmi() {
    let text = std::fs::read_to_string(ctc01()).unwrap();
    let x = surfaces::step::parse(&text).unwrap();
    let imported =
        surfaces::step::import(&x, "ctc01", &surfaces::step::ImportOptions::default()).unwrap();
    let names = machine::qif::FaceNames::new(&imported.model, &imported.names);
    let qif = std::fs::read_to_string(ctc01_qif()).unwrap();
    let drawing = machine::qif::read_drawing(&qif, "ctc01.qif", &names).unwrap();
    assert!(drawing.unmapped.is_empty(), "{:?}", drawing.unmapped);
    type Key = (String, &'static str, u64, Vec<String>, Vec<String>);
    let key = |t: &surfaces::step::pmi::PmiTolerance| -> Key {
        let mut faces = t.faces.clone();
        faces.sort();
        (
            t.id.clone(),
            t.characteristic,
            t.value.to_bits(),
            t.datums.clone(),
            faces,
        )
    };
    let from_step: BTreeSet<Key> = imported.pmi.tolerances.iter().map(key).collect();
    let from_qif: BTreeSet<Key> = drawing.tolerances.iter().map(key).collect();
    assert_eq!(from_step.len(), 6);
    assert_eq!(from_qif, from_step);
    // The datums: the same labels on the same faces.
    let datums = |p: &surfaces::step::Pmi| -> BTreeSet<(String, Vec<String>)> {
        p.datums
            .iter()
            .map(|d| {
                let mut f = d.faces.clone();
                f.sort();
                (d.label.clone(), f)
            })
            .collect()
    };
    assert_eq!(datums(&drawing), datums(&imported.pmi));
    // The toleranced diameters: the same limits on the same faces (the STEP file writes two of
    // them as limits 35.2/34.8, the QIF file too; both read as 35 ± 0.2).
    let diameters = |p: &surfaces::step::Pmi| -> BTreeSet<(u64, u64, u64, Vec<String>)> {
        p.dimensions
            .iter()
            .filter(|d| d.kind == "diameter" && d.nominal.is_some())
            .map(|d| {
                let mut f = d.faces.clone();
                f.sort();
                (
                    d.nominal.unwrap().to_bits(),
                    d.plus.unwrap().to_bits(),
                    d.minus.unwrap().to_bits(),
                    f,
                )
            })
            .collect()
    };
    assert_eq!(diameters(&drawing).len(), 7);
    assert_eq!(diameters(&drawing), diameters(&imported.pmi));
    // The angle of the V-slot: 60° ± 0.5° in both (an angular location in the STEP file, an
    // angle characteristic in QIF).
    let angle = drawing
        .dimensions
        .iter()
        .find(|d| d.kind == "angular_size")
        .unwrap();
    let step_angle = imported
        .pmi
        .dimensions
        .iter()
        .find(|d| d.kind == "angular_location")
        .unwrap();
    assert_eq!(
        (angle.nominal, angle.plus, angle.minus, &angle.faces),
        (
            step_angle.nominal,
            step_angle.plus,
            step_angle.minus,
            &step_angle.faces
        )
    );
}

#[test]
fn cas_gdt_gives_the_same_results_from_the_qif_file_and_the_pmi() {
    let points = in_repo("docs/gdt/ctc01.csv");
    // The PMI run writes its QIF results too: they validate, and read back as the
    // specification they came from (the faces by the model's ids this time).
    let ours = temp("ctc01.qif", "");
    let (c1, pmi) = cas_exit_json(&[
        "gdt",
        "--model",
        &ctc01(),
        "--points",
        &points,
        "--json",
        "--qif",
        ours.to_str().unwrap(),
    ]);
    validates(&[&ours]);
    let (c0, back) = cas_exit_json(&[
        "gdt",
        "--model",
        &ctc01(),
        "--points",
        &points,
        "--spec",
        ours.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(c0, c1);
    assert_eq!(back["controls"], pmi["controls"]);
    assert_eq!(back["sizes"], pmi["sizes"]);
    let (c2, qif) = cas_exit_json(&[
        "gdt",
        "--model",
        &ctc01(),
        "--points",
        &points,
        "--spec",
        &ctc01_qif(),
        "--json",
    ]);
    assert_eq!(c1, c2);
    assert_eq!(pmi["controls"], qif["controls"]);
    assert_eq!(pmi["frame"], qif["frame"]);
    let sizes = |j: &Value| -> Vec<(u64, u64, u64, u64)> {
        let mut v: Vec<_> = j["sizes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|z| {
                let b = |k: &str| z[k].as_f64().unwrap().to_bits();
                (b("nominal"), b("lower"), b("upper"), b("mating"))
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(sizes(&pmi).len(), 7);
    assert_eq!(sizes(&pmi), sizes(&qif));
    let left = |j: &Value| -> BTreeSet<String> {
        j["not_evaluated"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n["id"].as_str().unwrap().to_string())
            .collect()
    };
    // The same tolerances are left out, for the same reasons (the angle dimension's id is the
    // STEP file's d33 in one and QIF's name in the other).
    let mut p = left(&pmi);
    p.remove("d33");
    let mut q = left(&qif);
    q.remove("Angular Size.1");
    assert_eq!(p, q);
}

/// The plate of cli_gdt with every datum simulated on the material side (as a drawing's are).
fn plate() -> (Value, String, Value) {
    let model = common::plate_json("mm");
    let s = common::plate_csv(0.03, 0.04, 4.02, |x, i, j| {
        10.0 + 0.0002 * x + if (i, j) == (2, 1) { 0.02 } else { 0.0 }
    });
    let spec = json!({
        "datums": {"A": {"faces": ["A"], "method": "minmax"}, "B": {"faces": ["B"], "method": "minmax"}, "C": {"faces": ["C"], "method": "minmax"}},
        "controls": [
            {"id": "pos-1", "characteristic": "position", "faces": ["H1"], "tolerance": 0.05, "modifier": "mmc", "datums": ["A", "B", "C"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.0}},
            {"id": "flat-1", "characteristic": "flatness", "faces": ["top"], "tolerance": 0.01},
            {"id": "perp-1", "characteristic": "perpendicularity", "faces": ["B"], "tolerance": 0.05, "datums": ["A"]},
            {"id": "par-1", "characteristic": "parallelism", "faces": ["top"], "tolerance": 0.1, "datums": ["A"]}
        ],
        "sizes": [{"id": "H1-size", "faces": ["H1"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.0}}]
    });
    (model, s, spec)
}

#[test]
fn a_results_file_reads_back_as_its_specification() {
    let (model, points, spec) = plate();
    let m = temp("plate.json", &model.to_string());
    let p = m.with_file_name("points.csv");
    std::fs::write(&p, points).unwrap();
    let s = m.with_file_name("spec.json");
    std::fs::write(&s, spec.to_string()).unwrap();
    let q = m.with_file_name("results.qif");
    let args = |spec: &str, qif: Option<&str>| {
        let mut v = vec![
            "gdt".to_string(),
            "--model".into(),
            m.to_str().unwrap().into(),
            "--points".into(),
            p.to_str().unwrap().into(),
            "--spec".into(),
            spec.into(),
            "--json".into(),
        ];
        if let Some(qif) = qif {
            v.extend(["--qif".into(), qif.into()]);
        }
        v
    };
    let a1 = args(s.to_str().unwrap(), Some(q.to_str().unwrap()));
    let (c1, first) = cas_exit_json(&a1.iter().map(String::as_str).collect::<Vec<_>>());
    let a2 = args(q.to_str().unwrap(), None);
    let (c2, again) = cas_exit_json(&a2.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!((c1, c2), (3, 3));
    assert_eq!(first["controls"], again["controls"]);
    assert_eq!(first["frame"], again["frame"]);
    assert_eq!(first["sizes"], again["sizes"]);
    assert!(
        again
            .get("not_evaluated")
            .is_some_and(|n| n.as_array().unwrap().is_empty()),
        "{again}"
    );
}

#[test]
fn bad_qif_specifications_exit_2_naming_the_line_and_element() {
    let (model, points, _) = plate();
    let m = temp("plate.json", &model.to_string());
    let p = m.with_file_name("points.csv");
    std::fs::write(&p, points).unwrap();
    let run = |name: &str, text: &str| {
        let q = m.with_file_name(name);
        std::fs::write(&q, text).unwrap();
        let out = cas(&[
            "gdt",
            "--model",
            m.to_str().unwrap(),
            "--points",
            p.to_str().unwrap(),
            "--spec",
            q.to_str().unwrap(),
        ]);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (c, e) = run(
        "broken.qif",
        "<QIFDocument>\n<Characteristics>\n</QIFDocument>\n",
    );
    assert_eq!(c, Some(2), "{e}");
    assert!(
        e.contains("broken.qif") && e.contains("line 3") && e.contains("XML"),
        "{e}"
    );
    let (c, e) = run("other.qif", "<?xml version=\"1.0\"?>\n<html/>\n");
    assert_eq!(c, Some(2));
    assert!(e.contains("QIFDocument") && e.contains("line 2"), "{e}");
    let dangling = "<QIFDocument>\n<Characteristics>\n<CharacteristicNominals n=\"1\">\n<FlatnessCharacteristicNominal id=\"5\">\n<CharacteristicDefinitionId>77</CharacteristicDefinitionId>\n</FlatnessCharacteristicNominal>\n</CharacteristicNominals>\n</Characteristics>\n</QIFDocument>\n";
    let (c, e) = run("dangling.qif", dangling);
    assert_eq!(c, Some(2));
    assert!(
        e.contains("line 5") && e.contains("CharacteristicDefinitionId") && e.contains("77"),
        "{e}"
    );
    let (c, e) = run(
        "empty.qif",
        "<QIFDocument versionQIF=\"3.0.0\" idMax=\"0\"/>",
    );
    assert_eq!(c, Some(2));
    assert!(e.contains("no characteristic"), "{e}");
}
