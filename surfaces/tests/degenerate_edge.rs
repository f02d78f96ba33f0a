//! A face of a rational B-spline blend (from OCCT's test file bug33398, extracted with
//! `tests/step/extract_face.py`) whose patch collapses to a point along u = u_max: the file's
//! loop has three edges, and its polygon in (u, v) crosses the collapsed side in one straight
//! step from v = 0 to v = 1. That side is as long after refining the curved edges as before,
//! so the trapezoidal rule on it was not extrapolated away: the area came out 5.7 % high
//! (1.9231 mm²). Against OpenCASCADE's BRepGProp at 1e-9 on the extracted face (1.8196480
//! mm²; on the whole part, after its healing, 1.8194406; a 1e-3 mm mesh 1.82016): within
//! 2e-4, the spread of those readings.

#![cfg(feature = "step")]

use surfaces::step::{import, parse, ImportOptions};

#[test]
fn a_loop_across_a_collapsed_patch_edge_has_the_faces_area() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/step");
    let text = std::fs::read_to_string(dir.join("bug33398-f111.step")).unwrap();
    let imp = import(&parse(&text).unwrap(), "f111", &ImportOptions::default()).unwrap();
    let occt = 1.819_648_0;
    let a = imp.areas[0];
    assert!(
        (a - occt).abs() <= 2e-4 * occt,
        "area {a} mm², OCCT's {occt}"
    );
}
