//! Loops that close at a shared vertex within the writer's tolerance (real files: NX, SolidWorks
//! and Creo parts whose edges end 5e-5 to 1.6e-4 mm apart at the vertex they share): the block
//! with a bore written by OpenCASCADE, with the vertex of the bore's bottom circle (radius 6,
//! at (36, 20, 0)) moved radially out by d. The circle then starts and ends at the vertex's
//! projection onto it, d from where the seam line that shares the vertex ends: taken as closed
//! up to the file's tolerance (1e-3 mm when it states none, else its
//! UNCERTAINTY_MEASURE_WITH_UNIT); beyond it, up to 100 times it, closed across the gap with a
//! warning; refused further, naming the tolerance.

#![cfg(feature = "step")]

use surfaces::step::{import, parse, ImportOptions};

fn block(d: f64, uncertainty: Option<f64>) -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/step");
    let text = std::fs::read_to_string(dir.join("block-bore.step")).unwrap();
    let vertex = "#374 = CARTESIAN_POINT('',(36.,20.,0.));";
    assert!(text.contains(vertex));
    let mut text = text.replacen(
        vertex,
        &format!("#374 = CARTESIAN_POINT('',({:e},20.,0.));", 36.0 + d),
        1,
    );
    if let Some(u) = uncertainty {
        text = text.replacen(
            "DATA;",
            &format!("DATA;\n#999990 = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({u:e}),#23,'distance_accuracy_value','');"),
            1,
        );
    }
    text
}

fn areas(text: &str) -> Result<Vec<f64>, String> {
    read(text).map(|r| r.0)
}

/// The areas and the warnings.
fn read(text: &str) -> Result<(Vec<f64>, Vec<String>), String> {
    import(
        &parse(text).map_err(|e| e.to_string())?,
        "block",
        &ImportOptions::default(),
    )
    .map(|i| (i.areas, i.warnings))
    .map_err(|e| e.to_string())
}

#[test]
fn loops_close_at_a_shared_vertex_within_the_files_tolerance() {
    let exact = areas(&block(0.0, None)).unwrap();
    // 5e-4 mm: within the default 1e-3 mm; the areas as the exact block's (the seam line
    // leans by 5e-4 mm over its 15 mm, the circle is unchanged).
    let near = areas(&block(5e-4, None)).unwrap();
    assert_eq!(near.len(), exact.len());
    for (a, b) in near.iter().zip(&exact) {
        assert!(
            (a - b).abs() <= 1e-6 * b,
            "area {a} where the exact block has {b}"
        );
    }
    assert!(read(&block(5e-4, None)).unwrap().1.is_empty());
    // 0.01 mm, ten times the tolerance: closed across the gap, with a warning that names the
    // face, the gap and the tolerance; the areas within 1e-4 of the exact block's.
    let (far, warnings) = read(&block(0.01, None)).unwrap();
    assert_eq!(far.len(), exact.len());
    for (a, b) in far.iter().zip(&exact) {
        assert!(
            (a - b).abs() <= 1e-4 * b,
            "area {a} where the exact block has {b}"
        );
    }
    assert!(!warnings.is_empty());
    for w in &warnings {
        assert!(w.starts_with("face "), "{w}");
        assert!(w.contains("1.000e-2 mm"), "{w}");
        assert!(w.contains("tolerance 0.001 mm"), "{w}");
    }
    // 0.2 mm, beyond 100 times it: refused, with the gap and the tolerance named.
    let err = areas(&block(0.2, None)).unwrap_err();
    assert!(err.contains("the loop does not close"), "{err}");
    assert!(err.contains("2.000e-1 mm"), "{err}");
    assert!(err.contains("tolerance 0.001 mm"), "{err}");
    // The same file stating a tolerance of 0.02 mm closes 0.01 mm without a word.
    let (stated, warnings) = read(&block(0.01, Some(0.02))).unwrap();
    assert_eq!(stated.len(), exact.len());
    assert!(warnings.is_empty(), "{warnings:?}");
}

/// The model of a file whose loops close within its tolerance reads back from its model JSON:
/// each such loop states the largest gap it is closed across (`closure`); without it the loop
/// is refused, naming the field.
#[test]
fn a_model_closed_across_gaps_reads_back_from_json() {
    let text = block(5e-4, None);
    let imp = import(&parse(&text).unwrap(), "block", &ImportOptions::default()).unwrap();
    let json = imp.model.to_json_string();
    assert!(json.contains("\"closure\""));
    let back = surfaces::Model::from_json_str(&json).unwrap();
    assert_eq!(back.faces().len(), imp.model.faces().len());
    let mut doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    for f in doc["faces"].as_array_mut().unwrap() {
        for l in f["boundary"]["loops"].as_array_mut().into_iter().flatten() {
            l.as_object_mut().unwrap().remove("closure");
        }
    }
    let err = surfaces::Model::from_json_str(&doc.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("a loop must close") && err.contains("closure"),
        "{err}"
    );
}
