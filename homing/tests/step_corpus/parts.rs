//! The corpus parts as OpenCASCADE wrote them.

use super::reference::*;
use surfaces::step::{import, parse, ImportOptions};

#[test]
fn block_with_a_bore_and_a_counterbore() {
    check("block-bore");
}

#[test]
fn block_with_fillets_and_a_chamfered_bore() {
    check("block-blends");
}

#[test]
fn the_block_written_in_inches_reads_in_millimetres() {
    let (imp, _) = corpus("block-bore-inch");
    assert_eq!(imp.unit.0, "INCH");
    assert_eq!(imp.unit.1, 25.4);
    check("block-bore-inch");
}

#[test]
fn turned_shaft_with_cone_ball_end_and_groove() {
    check("shaft");
}

#[test]
fn inclined_hole_with_elliptic_edges() {
    check("inclined-hole");
}

#[test]
fn flange_with_a_bolt_hole_pattern() {
    check("flange");
}

#[test]
fn an_ap242_file() {
    let (imp, _) = corpus("block-bore-ap242");
    assert_eq!(imp.model.faces().len(), 9);
    check("block-bore-ap242");
}

/// The freeform part: a B-spline top and bottom (natural boundaries) and four sides that are
/// extrusions of B-spline curves; and the same file with the sides made a surface this reader
/// does not support (CURVE_BOUNDED_SURFACE): an error naming the face, or skipped and listed.
#[test]
fn freeform_part_with_b_spline_faces_and_extruded_sides() {
    let (imp, _) = corpus("freeform");
    assert_eq!(imp.model.faces().len(), 6);
    check("freeform");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    let text = std::fs::read_to_string(dir.join("freeform.step"))
        .unwrap()
        .replace("SURFACE_OF_LINEAR_EXTRUSION", "CURVE_BOUNDED_SURFACE");
    let x = parse(&text).unwrap();
    let e = import(&x, "freeform", &ImportOptions::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("CURVE_BOUNDED_SURFACE is not supported yet"),
        "{e}"
    );
    assert!(e.face.is_some(), "{e}");
    let skipped = import(
        &x,
        "freeform",
        &ImportOptions::default().skipping_unsupported(),
    )
    .unwrap();
    assert_eq!(skipped.skipped.len(), 4, "{:?}", skipped.skipped);
    assert_eq!(skipped.model.faces().len(), 2);
}

/// A knob turned from a B-spline profile: its side a SURFACE_OF_REVOLUTION (kept a surface of
/// revolution of that profile, seam on the curve), holed by a cross bore whose edges are
/// B-spline intersection curves.
#[test]
fn knob_with_a_surface_of_revolution_and_a_cross_hole() {
    assert_eq!(kinds("knob"), ["plane", "revolution", "plane", "cylinder"]);
    check("knob");
}

/// Five faces on OFFSET_SURFACEs of a plane, a cylinder, a sphere, a cone and a torus, some
/// moved outwards and some inwards: each becomes the analytic surface of its basis type, and
/// the distances agree with OCCT's.
#[test]
fn offsets_of_analytic_surfaces_stay_analytic() {
    assert_eq!(
        kinds("offsets"),
        ["plane", "cylinder", "sphere", "cone", "torus"]
    );
    check("offsets");
}

/// The freeform part drilled through and with a corner cut away: its B-spline top and bottom
/// are trimmed inside their parameter box (outer loops crossing the box, a hole each), bounded
/// by B-spline intersection curves.
#[test]
fn b_spline_faces_trimmed_inside_their_box() {
    let (imp, _) = corpus("freeform-holed");
    let holed: Vec<usize> = imp
        .model
        .faces()
        .iter()
        .filter(|f| f.surface().type_name() == "nurbs")
        .map(|f| f.boundary().unwrap().loops.len())
        .collect();
    assert_eq!(
        holed,
        [2, 2],
        "two B-spline faces, each an outer loop and a hole"
    );
    check("freeform-holed");
}

/// The probe-plan plate of issue 29: a top face with a pocket's opening, four holes and a
/// boss's footprint as inner loops, a blind bore in the boss.
#[test]
fn plate_with_a_pocket_holes_and_a_bored_boss() {
    check("plate");
}
