//! Least-squares tolerance zones against an independent computation of the deviations from the
//! faces' equations (plane: the offset along the normal; cylinder: radial distance − radius).

use lie::random::Rng;
use lie::SE3;
use localize::{Measurement, Problem};
use nalgebra::Vector3;
use surfaces::analytic::{Cylinder, Plane};
use surfaces::{AnySurface, Face, Model, Role};
use tolerance::{tolerance_weighted, tolerance_zones};

fn model() -> Model {
    let top = surfaces::face::frame_from_axes(&Vector3::new(0.0, 0.0, 40.0), &Vector3::z(), None)
        .unwrap();
    let side = surfaces::face::frame_from_axes(&Vector3::new(60.0, 0.0, 0.0), &Vector3::x(), None)
        .unwrap();
    let bore = surfaces::face::frame_from_axes(&Vector3::new(20.0, 30.0, 0.0), &Vector3::z(), None)
        .unwrap();
    Model::new(
        "block",
        "mm",
        vec![
            Face::new("top", AnySurface::Plane(Plane), top)
                .with_tolerance(0.05)
                .unwrap(),
            Face::new("side", AnySurface::Plane(Plane), side)
                .with_tolerance(0.02)
                .unwrap(),
            Face::new(
                "bore",
                AnySurface::Cylinder(Cylinder::new(8.0).unwrap()),
                bore,
            )
            .reversed(true)
            .with_tolerance(0.01)
            .unwrap(),
            Face::new("rough", AnySurface::Plane(Plane), SE3::identity())
                .with_role(Role::Unfinished),
        ],
    )
    .unwrap()
}

/// Signed deviation from the face equations (outward positive), model frame.
fn deviation(face: &str, q: &Vector3<f64>) -> f64 {
    match face {
        "top" => q.z - 40.0,
        "side" => q.x - 60.0,
        // A bore: the material is outside the cylinder, so outward (into the hole) is −radial.
        "bore" => 8.0 - ((q.x - 20.0).powi(2) + (q.y - 30.0).powi(2)).sqrt(),
        _ => q.z,
    }
}

#[test]
fn zones_match_the_face_equations() {
    let model = model();
    let pose = SE3::from_yaw_pitch_roll(0.3, 0.1, -0.2, Vector3::new(10.0, 20.0, 5.0));
    let mut rng = Rng::new(3);
    let mut m = Vec::new();
    let mut truth: Vec<(String, f64)> = Vec::new();
    for _ in 0..12 {
        let e = 0.01 * rng.normal();
        let top = Vector3::new(rng.range(0.0, 50.0), rng.range(0.0, 50.0), 40.0 + e);
        m.push(Measurement::new(pose.act_point(&top), "top"));
        let e2 = 0.01 * rng.normal();
        let side = Vector3::new(60.0 + e2, rng.range(0.0, 50.0), rng.range(0.0, 40.0));
        m.push(Measurement::new(pose.act_point(&side), "side"));
        let a = rng.range(0.0, std::f64::consts::TAU);
        let rad = 8.0 + 0.004 * rng.normal();
        let bore = Vector3::new(
            20.0 + rad * a.cos(),
            30.0 + rad * a.sin(),
            rng.range(0.0, 40.0),
        );
        m.push(Measurement::new(pose.act_point(&bore), "bore"));
        m.push(Measurement::new(
            pose.act_point(&Vector3::new(rng.range(0.0, 9.0), 1.0, -2.0)),
            "rough",
        ));
    }
    for mm in &m {
        truth.push((
            mm.face.clone(),
            deviation(&mm.face, &pose.inverse_act_point(&mm.point)),
        ));
    }
    let problem = Problem::new(model, &m).unwrap();
    let zones = tolerance_zones(&problem, &pose).unwrap();
    assert_eq!(
        zones.iter().map(|z| z.id.as_str()).collect::<Vec<_>>(),
        ["top", "side", "bore"]
    );
    for z in &zones {
        let d: Vec<f64> = truth
            .iter()
            .filter(|(f, _)| *f == z.id)
            .map(|(_, d)| *d)
            .collect();
        let min = d.iter().copied().fold(f64::INFINITY, f64::min);
        let max = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(z.points, 12);
        assert!(
            (z.min - min).abs() < 1e-9 && (z.max - max).abs() < 1e-9,
            "{}",
            z.id
        );
        assert!((z.form_zone - (max - min)).abs() < 1e-9);
        assert!((z.profile_zone - 2.0 * min.abs().max(max.abs())).abs() < 1e-9);
        assert_eq!(
            z.within_tolerance,
            Some(z.profile_zone <= z.tolerance.unwrap())
        );
    }
}

#[test]
fn tolerance_weights_follow_the_faces() {
    let model = model();
    let m = vec![
        Measurement::new(Vector3::new(1.0, 2.0, 40.0), "top"),
        Measurement::new(Vector3::new(60.0, 2.0, 3.0), "side"),
        Measurement::new(Vector3::new(28.0, 30.0, 3.0), "bore"),
        Measurement::new(Vector3::new(3.0, 2.0, 0.0), "rough"),
        Measurement::new(Vector3::new(4.0, 2.0, 40.0), "top"),
        Measurement::new(Vector3::new(60.0, 9.0, 3.0), "side"),
    ];
    let w = tolerance_weighted(&Problem::new(model, &m).unwrap()).unwrap();
    let expect = [0.04, 0.25, 1.0, 1.0, 0.04, 0.25];
    for (a, b) in w.weights().iter().zip(expect) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}
