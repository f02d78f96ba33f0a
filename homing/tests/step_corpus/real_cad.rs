//! Real files written by other CAD systems (`tests/real-cad/`, copied from
//! `../shared/step-corpus/` with OpenCASCADE's readings made there): the same industry test part
//! written by Pro/ENGINEER, Unigraphics and CoCreate SolidDesigner. Each once imported wrong
//! (spheres bounded by a meridian through their pole at 2–3× their area; a plane whose hole and
//! outer loop run across the seam of closed B-spline curves at a tenth of its area). And five
//! files that were refused: an AutoCAD assembly, CATIA V4 mapped items, a Unigraphics solid
//! whose void is an ORIENTED_CLOSED_SHELL, a HiCAD assembly, an ACIS part whose components
//! are in different length units. Checked
//! here: every face imports, OCCT's face count, the areas per surface kind, and the distance of
//! OCCT's 200 points to the whole part (its nearest face's foot point) against
//! `BRepExtrema_DistShapeShape`.

use homing::ModelHoming;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use surfaces::step::{import, parse, ImportOptions};

/// OCCT's kind names for the STEP surface types.
fn kind(step_type: &str) -> &'static str {
    match step_type {
        "PLANE" => "plane",
        "CYLINDRICAL_SURFACE" => "cylinder",
        "CONICAL_SURFACE" => "cone",
        "SPHERICAL_SURFACE" => "sphere",
        "TOROIDAL_SURFACE" => "torus",
        "SURFACE_OF_LINEAR_EXTRUSION" => "extrusion",
        _ => "bspline",
    }
}

fn check(file: &str) {
    check_corrected(file, &[], &[]);
}

/// [`check`], with OCCT's area of some faces replaced by an independent value: `(OCCT's,
/// the true area)`, and the areas of the surface kinds `unchecked` not compared with OCCT's.
/// Returns the import.
fn check_corrected(
    file: &str,
    corrections: &[(f64, f64)],
    unchecked: &[&str],
) -> surfaces::step::Imported {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/real-cad");
    let text = String::from_utf8_lossy(&std::fs::read(dir.join(file)).unwrap()).into_owned();
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(format!("{file}.occt.json"))).unwrap(),
    )
    .unwrap();
    let imp = import(&parse(&text).unwrap(), file, &ImportOptions::default()).unwrap();
    assert_eq!(
        imp.model.faces().len() as u64,
        r["nfaces"].as_u64().unwrap(),
        "{file}: OCCT's face count"
    );
    // Per kind, the faces' areas sorted, face by face. Analytic faces within 5e-4: planes
    // bounded by B-spline edges come out up to 2.5e-4 small (the edges' polygons); swept and
    // B-spline faces within 2e-3 (the area integration on them, not their trim: the distances
    // below are exact).
    let mut areas: BTreeMap<&str, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for (t, a) in imp.surface_types.iter().zip(&imp.areas) {
        areas.entry(kind(t)).or_default().0.push(*a);
    }
    for f in r["faces"].as_array().unwrap() {
        let k = kind_of_occt(f["kind"].as_str().unwrap());
        areas.entry(k).or_default().1.push({
            let a = f["area"].as_f64().unwrap();
            corrections
                .iter()
                .find(|c| (c.0 - a).abs() < 1e-7 * a)
                .map_or(a, |c| c.1)
        });
    }
    for (k, (mut ours, mut occt)) in areas {
        if unchecked.contains(&k) {
            continue;
        }
        ours.sort_by(f64::total_cmp);
        occt.sort_by(f64::total_cmp);
        assert_eq!(ours.len(), occt.len(), "{file}: {k} faces");
        let tol = if matches!(k, "extrusion" | "bspline") {
            2e-3
        } else {
            5e-4
        };
        for (a, b) in ours.iter().zip(&occt) {
            assert!(
                (a - b).abs() <= tol * b,
                "{file}: a {k} face of area {a} where OCCT has {b}"
            );
        }
    }
    let diag = r["diag"].as_f64().unwrap();
    let (q, occ): (Vec<Vector3<f64>>, Vec<f64>) = r["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c: Vec<f64> = p["p"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            (Vector3::new(c[0], c[1], c[2]), p["occ"].as_f64().unwrap())
        })
        .unzip();
    assert_eq!(q.len(), 200);
    let feet = ModelHoming::new(&imp.model).nearest_faces(&q).unwrap();
    let mut worst = 0.0f64;
    for ((p, d), (_, foot)) in q.iter().zip(&occ).zip(&feet) {
        let off = (foot.signed_distance.abs() - d).abs();
        worst = worst.max(off);
        assert!(
            off <= 1e-6 * diag,
            "{file}: at {p:?} the distance is {} where OCCT has {d}",
            foot.signed_distance.abs()
        );
    }
    eprintln!("{file}: 200 distances within {worst:.1e} mm of OCCT's");
    imp
}

/// OCCT's kind as one of the names of [`kind`].
fn kind_of_occt(k: &str) -> &'static str {
    match k {
        "plane" => "plane",
        "cylinder" => "cylinder",
        "cone" => "cone",
        "sphere" => "sphere",
        "torus" => "torus",
        "extrusion" => "extrusion",
        _ => "bspline",
    }
}

#[test]
fn pro_engineer_spheres_bounded_through_their_pole() {
    check("occt__trj7_k1-pe-203.stp");
}

#[test]
fn unigraphics_spheres_bounded_by_a_meridian_across_the_pole() {
    check("occt__trj7_k1-ug-214.stp");
}

#[test]
fn soliddesigner_loops_across_the_seam_of_closed_b_splines() {
    check("occt__trj7_k1-sd-214.stp");
}

#[test]
fn autocad_assembly_placing_a_component() {
    check("occt__trj1_io1-ac.stp");
}

#[test]
fn catia_v4_mapped_items() {
    check("occt__trj3_d1-db-214.stp");
}

#[test]
fn unigraphics_oriented_closed_shell_of_a_void() {
    check("occt__tr8_bv1_ug.stp");
}

#[test]
fn hicad_assembly_root_without_a_shape_of_its_own() {
    check("occt__trj6_c1-hc-214.stp");
}

/// OCCT gets three small fillets wrong: quarter cylinders of radius 0.1 mm mitred at 45° by
/// ELLIPSE edges (f2279, f2506: 0.180642 mm², f2371: 0.204204), as if the ellipses were straight
/// in the cylinder's (angle, axial) chart. Green's theorem on that chart over the ellipses
/// sampled 20,000 times (`tests/real-cad/cylinder_area.py`, numpy only) gives 0.18278760 and
/// 0.19991149; the closed form of the first, r (1.1 π/2 + 0.1) with r = 0.1 mm, 0.18278760.
#[test]
fn acis_components_in_inch_and_millimetre_contexts() {
    check_corrected(
        "vhw__2PinTactileButton.step",
        &[
            (0.18064157728192343, 0.1827875959423134),
            (0.20420352248334706, 0.19991148576157622),
        ],
        &[],
    );
}

/// Inventor (QUASI_UNIFORM_CURVE and QUASI_UNIFORM_SURFACE: knots the file implies), and six
/// rational B-spline cylinders closed in u (radius 3.5 mm between x = 0 and x = 6: their exact
/// area 42π mm²) bounded by two circles and a seam, once of area 0. OCCT gives these
/// 132.300974 mm², 0.27 % high, and its other B-spline areas of this file are 0.27 % above ours
/// alike: the B-spline areas are checked against the closed form, not against OCCT.
#[test]
fn inventor_quasi_uniform_b_splines_and_closed_b_spline_cylinders() {
    let imp = check_corrected("occt__trj9_io1-id-214.stp", &[], &["bspline"]);
    let exact = 42.0 * std::f64::consts::PI;
    let cylinders = imp
        .areas
        .iter()
        .filter(|a| (*a - exact).abs() <= 1e-6 * exact)
        .count();
    assert_eq!(cylinders, 6, "{:?}", imp.areas);
}

/// SolidWorks 2023 (no stated tolerance): a loop whose edges end 1.0e-4 mm apart at their shared
/// vertex, once refused.
#[test]
fn solidworks_loops_closed_within_the_writers_tolerance() {
    check("vhw__V0-Umbilical_STLs_V0.2_V0.2_Toolhead_PCB_Mount.STEP");
}

/// EUCLID Designer: spindle tori (minor radius 2.0 mm, major 0.32 and 1.13), once skipped.
#[test]
fn euclid_spindle_tori() {
    check("occt__r103ec.stp");
}

/// EUCLID's screw: cones whose faces lie beyond the apex of their CONICAL_SURFACE's placement
/// (the other nappe; once "the trim box does not meet the surface's domain"), and the slotted
/// dome of its head, three faces on the inner part (the lemon) of a spindle torus (minor radius
/// 54.87 mm, major 8.25), once refused: their points lie on the tube circle of the meridian
/// opposite theirs. Every face, OCCT's areas and distances.
#[test]
fn euclid_cones_beyond_their_apex_and_a_lemon_dome() {
    check("occt__screw.step");
}
