//! 2.5D localization (thesis Chapter 5) on the catalog `workpiece-a`: points probed at a height
//! on its vertical faces, the bottom face on the table; each 2.5D update recovers random planar
//! poses from 30°; non-vertical faces are rejected; one line of points leaves one free motion.

mod common;
use common::*;
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::*;
use nalgebra::Vector2;
use surfaces::Model;

const SIDES: [&str; 5] = ["front", "ellipse", "parabola", "hyperbola", "left"];

/// Points on the side faces at height `h0` (model z: the bottom is the contact face at z = 0),
/// placed by the machine pose `truth`.
fn probe(
    model: &Model,
    truth: &lie::SE3<f64>,
    h0: f64,
    per_face: usize,
    rng: &mut Rng,
) -> Vec<Measurement> {
    let mut out = Vec::new();
    for f in SIDES {
        let face = model.face(f).unwrap();
        let d = face.domain();
        for _ in 0..per_face {
            // Every side face has v = model z (the extrusions' v and the planes' second edge).
            let u = d.u.min + (0.05 + 0.9 * rng.uniform()) * d.u.length();
            let x = face.point(u, h0);
            assert!((x.z - h0).abs() < 1e-12);
            out.push(Measurement::new(truth.act_point(&x), f));
        }
    }
    out
}

#[test]
fn each_planar_update_recovers_random_planar_poses() {
    let model = Model::catalog("workpiece-a").unwrap();
    let mut rng = Rng::new(61);
    for kind in [
        PlanarKind::Variational,
        PlanarKind::Tangent,
        PlanarKind::HongTan,
    ] {
        let mut worst = (0.0f64, 0.0f64, 0usize);
        for _ in 0..20 {
            // The setup's frame, then a hidden planar pose of the part on a table at z = 40.
            let m0 = probe(&model, &lie::SE3::identity(), 10.0, 8, &mut rng);
            let p0 = Problem::new(model.clone(), &m0).unwrap();
            let frame = PlanarFrame::new(&p0, "bottom", 40.0).unwrap();
            let theta = rng.range(-3.1, 3.1);
            let truth = frame.pose(&lie::SE2::new(
                theta,
                Vector2::new(rng.range(-200.0, 200.0), rng.range(-200.0, 200.0)),
            ));
            let m = probe(&model, &truth, 10.0, 8, &mut rng);
            let p = Problem::new(model.clone(), &m).unwrap();
            let frame = PlanarFrame::new(&p, "bottom", 40.0).unwrap();
            let pt = *frame.planar(&truth).translation();
            let start = frame.pose(&lie::SE2::new(
                theta + 30f64.to_radians(),
                pt + Vector2::new(3.0, -4.0),
            ));
            let mut strategy = Planar::new(kind, frame.clone());
            let r = localize(
                &p,
                &mut strategy,
                &start,
                &LocalizeOptions::new().with_max_iterations(3000),
                None,
            )
            .unwrap();
            let e = truth.error_to(&r.pose);
            assert!(r.free_twists.is_empty(), "{kind:?}: {:?}", r.free_twists);
            assert!(
                e.rotation < 1e-9 && e.translation < 1e-9,
                "{kind:?}: {e:?} after {} iterations ({:?})",
                r.iterations,
                r.status
            );
            // The result is a planar pose of the same setup: table height kept, no tilt.
            let lift = r.pose * frame.contact().inverse();
            assert!((lift.translation().z - 40.0).abs() < 1e-9);
            assert!((lift.rotation().matrix()[(2, 2)] - 1.0).abs() < 1e-12);
            worst = (
                worst.0.max(e.rotation),
                worst.1.max(e.translation),
                worst.2.max(r.iterations),
            );
        }
        eprintln!(
            "{kind:?}: worst {:.1e} rad, {:.1e} mm, {} iterations",
            worst.0, worst.1, worst.2
        );
    }
}

#[test]
fn non_vertical_faces_are_rejected_and_a_line_of_points_is_degenerate() {
    let model = Model::catalog("workpiece-a").unwrap();
    let mut rng = Rng::new(62);
    let mut m = probe(&model, &lie::SE3::identity(), 10.0, 3, &mut rng);
    let top = model.face("top").unwrap();
    m.push(Measurement::new(top.point(20.0, 20.0), "top"));
    let p = Problem::new(model.clone(), &m).unwrap();
    let e = PlanarFrame::new(&p, "bottom", 0.0).unwrap_err().to_string();
    assert!(e.contains("'top'") && e.contains("perpendicular"), "{e}");
    assert!(PlanarFrame::new(&p, "ellipse", 0.0)
        .unwrap_err()
        .to_string()
        .contains("plane"));
    // Points on the front face only: its line leaves the translation along it free.
    let front = model.face("front").unwrap();
    let m: Vec<Measurement> = (0..8)
        .map(|k| Measurement::new(front.point(5.0 + 9.0 * k as f64, 10.0), "front"))
        .collect();
    let p = Problem::new(model, &m).unwrap();
    let frame = PlanarFrame::new(&p, "bottom", 0.0).unwrap();
    let start = frame.initial_pose(&p);
    let r = localize(
        &p,
        &mut Planar::new(PlanarKind::HongTan, frame),
        &start,
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    assert_eq!(r.status, Status::Degenerate);
    assert_eq!(
        r.free_twists.len(),
        1,
        "{:?} {:?}",
        r.free_twists,
        r.residuals
    );
    assert!(
        (r.free_twists[0].v.normalize().x.abs() - 1.0).abs() < 1e-9,
        "{:?}",
        r.free_twists
    );
}
