//! Assemblies: one box (`[0,10]×[0,20]×[0,30]` mm) placed twice by OpenCASCADE's XCAF writer
//! (`surfaces/tests/step/make_assembly.py`): translated by (100, 0, 0), and turned 90° about +z
//! then translated by (0, 50, 5). The distance from a point to the two boxes' surfaces is
//! computed here in closed form; the file is also read as Alibre writes its relationships
//! (rep_1 the assembly, its placements listed in the component), which must give the same part.

use homing::ModelHoming;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::step::{import, parse, ImportOptions};

/// The unsigned distance from `p` (box coordinates) to the surface of `[0,10]×[0,20]×[0,30]`.
fn box_distance(p: Vector3<f64>) -> f64 {
    let hi = Vector3::new(10.0, 20.0, 30.0);
    let outside = Vector3::from_fn(|i, _| (-p[i]).max(p[i] - hi[i]).max(0.0));
    if outside.norm() > 0.0 {
        outside.norm()
    } else {
        (0..3)
            .map(|i| p[i].min(hi[i] - p[i]))
            .fold(f64::INFINITY, f64::min)
    }
}

fn placements() -> [SE3<f64>; 2] {
    let first = SE3::from_translation(Vector3::new(100.0, 0.0, 0.0));
    let second = SE3::from_axis_angle(
        &Vector3::z(),
        std::f64::consts::FRAC_PI_2,
        Vector3::new(0.0, 50.0, 5.0),
    )
    .unwrap();
    [first, second]
}

fn check(file: &str) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let imp = import(&parse(&text).unwrap(), file, &ImportOptions::default()).unwrap();
    let faces = imp.model.faces();
    assert_eq!(faces.len(), 12, "{file}: six faces per placement");
    let mut ids: Vec<&str> = faces.iter().map(|f| f.id()).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(
        ids.len(),
        12,
        "{file}: a face placed twice has two ids: {ids:?}"
    );
    // OCCT names both occurrences alike ('=>[0:1:1:1]'): their ids ('1', '2') name them.
    assert!(
        ids.iter()
            .all(|i| i.starts_with("1/f") || i.starts_with("2/f")),
        "{file}: {ids:?}"
    );
    let mut total = 0.0;
    for a in &imp.areas {
        total += a;
    }
    assert!((total - 2.0 * 2200.0).abs() < 1e-9, "{file}: area {total}");
    // Points around, between and inside the two boxes.
    let homing = ModelHoming::new(&imp.model);
    let mut q = Vec::new();
    for i in 0..9 {
        for j in 0..9 {
            for k in 0..5 {
                q.push(Vector3::new(
                    -20.0 + 17.0 * i as f64,
                    -15.0 + 11.0 * j as f64,
                    -10.0 + 11.0 * k as f64,
                ));
            }
        }
    }
    let feet = homing.nearest_faces(&q).unwrap();
    let at = placements();
    for (p, (_, foot)) in q.iter().zip(&feet) {
        let truth = at
            .iter()
            .map(|t| box_distance(t.inverse_act_point(p)))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (foot.signed_distance.abs() - truth).abs() < 1e-9,
            "{file}: at {p:?} the distance is {} where the two boxes give {truth}",
            foot.signed_distance.abs()
        );
    }
}

#[test]
fn a_component_placed_twice() {
    check("two-boxes.step");
}

#[test]
fn relationships_written_assembly_first_place_by_position() {
    check("two-boxes-reversed.step");
}
