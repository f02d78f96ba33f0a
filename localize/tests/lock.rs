//! DOF locks ([`localize::Lock`], issue 24): a fit constrained to a subset of the six motions.
//!
//! - With z, rx and ry locked in the machine frame, a part on the table localized from a pose on
//!   the table ends where the 2.5D variational fit (thesis Chapter 5, an independent
//!   implementation: closed-form planar steps in SE(2)) ends, on noisy points.
//! - A machine-frame lock of a part rotated in space: the motion from the start to the result,
//!   g·g_start⁻¹, is a rotation about the machine z axis and a translation in machine x, y; a
//!   model-frame lock keeps g_start⁻¹·g about the model's z instead. Both to rounding.
//! - Every strategy honours the lock, directly or through the executor's point-to-plane step.

mod common;
use common::*;
use lie::{SE2, SE3};
use localize::planar::{Planar, PlanarFrame, PlanarKind};
use localize::*;
use nalgebra::{Vector2, Vector3};
use surfaces::Model;

const SIDES: [&str; 5] = ["front", "ellipse", "parabola", "hyperbola", "left"];

/// Noisy points on the side faces of workpiece-a between heights 3 and 17 (model z; the bottom
/// is the contact face at z = 0), placed by `truth`.
fn probe(model: &Model, truth: &SE3<f64>, rng: &mut Rng, sigma: f64) -> Vec<Measurement> {
    let mut out = Vec::new();
    for f in SIDES {
        let face = model.face(f).unwrap();
        let d = face.domain();
        for _ in 0..12 {
            let u = d.u.min + (0.05 + 0.9 * rng.uniform()) * d.u.length();
            let v = 3.0 + 14.0 * rng.uniform();
            let x = face.point(u, v);
            let n = face.outward_normal(u, v).unwrap();
            out.push(Measurement::new(
                truth.act_point(&(x + n * sigma * rng.normal())),
                f,
            ));
        }
    }
    out
}

fn tight() -> LocalizeOptions {
    LocalizeOptions::new()
        .with_max_iterations(3000)
        .with_relative_decrease(1e-15)
        .with_step_tolerance(1e-13)
}

#[test]
fn a_lock_of_z_rx_ry_in_the_machine_frame_is_the_planar_fit() {
    let model = Model::catalog("workpiece-a").unwrap();
    let mut rng = Rng::new(77);
    let m0 = probe(&model, &SE3::identity(), &mut rng, 0.0);
    let frame =
        PlanarFrame::new(&Problem::new(model.clone(), &m0).unwrap(), "bottom", 40.0).unwrap();
    for trial in 0..5 {
        let theta = rng.range(-3.0, 3.0);
        let truth = frame.pose(&SE2::new(
            theta,
            Vector2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0)),
        ));
        let m = probe(&model, &truth, &mut rng, 0.01);
        let p = Problem::new(model.clone(), &m).unwrap();
        let frame = PlanarFrame::new(&p, "bottom", 40.0).unwrap();
        let pt = *frame.planar(&truth).translation();
        let start = frame.pose(&SE2::new(theta + 0.2, pt + Vector2::new(2.0, -3.0)));
        let planar = localize(
            &p,
            &mut Planar::new(PlanarKind::Variational, frame.clone()),
            &start,
            &tight(),
            None,
        )
        .unwrap();
        let lock = Lock::motions(&[Motion::Z, Motion::Rx, Motion::Ry], LockFrame::Machine);
        for (name, strategy) in [
            ("hong-tan", Box::new(HongTan) as Box<dyn UpdateStrategy>),
            ("variational", Box::new(Variational)),
            ("tangent", Box::new(Tangent)),
            ("icp", Box::new(Icp)),
        ] {
            let mut s = strategy;
            let locked = localize(
                &p,
                s.as_mut(),
                &start,
                &tight().with_lock(lock.clone()),
                None,
            )
            .unwrap();
            let e = planar.pose.error_to(&locked.pose);
            // To the accuracy of the foot points on the curved sides (the objectives agree to
            // 1e-13 relatively); the noise puts both 1e-3 mm from the truth.
            assert!(
                e.rotation < 1e-9 && e.translation < 1e-7,
                "trial {trial} {name}: {e:?} ({:?} vs {:?})",
                locked.status,
                planar.status
            );
            // The noise moved the fit off the truth: the agreement is not the trivial one.
            assert!(truth.error_to(&locked.pose).translation > 1e-4);
        }
    }
}

#[test]
fn a_machine_frame_lock_is_honoured_when_the_part_is_rotated() {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(78);
    let truth = SE3::from_yaw_pitch_roll(0.7, -0.5, 0.9, Vector3::new(120.0, -40.0, 75.0));
    let m = localize::simulate::sample(&model, &truth, 120, &mut rng, 0.0, 0.005);
    let p = Problem::new(model, &m).unwrap();
    let start = truth * SE3::from_yaw_pitch_roll(0.05, -0.04, 0.03, Vector3::new(1.0, -1.0, 0.5));
    let locked = [Motion::Z, Motion::Rx, Motion::Ry];
    for frame in [LockFrame::Machine, LockFrame::Model] {
        for (name, strategy) in [
            ("hong-tan", Box::new(HongTan) as Box<dyn UpdateStrategy>),
            ("menq", Box::new(Menq::default())),
            ("variational", Box::new(Variational)),
        ] {
            let mut s = strategy;
            let options = tight().with_lock(Lock::motions(&locked, frame));
            let r = localize(&p, s.as_mut(), &start, &options, None).unwrap();
            // The motion in the lock's frame: machine g·g_start⁻¹, model g_start⁻¹·g.
            let d = match frame {
                LockFrame::Machine => r.pose * start.inverse(),
                _ => start.inverse() * r.pose,
            };
            let axis_kept = d.rotation().act(&Vector3::z());
            assert!(
                (axis_kept - Vector3::z()).norm() < 1e-12 && d.translation().z.abs() < 1e-10,
                "{frame:?} {name}: {d:?} ({:?})",
                r.status
            );
            // It moved: the free motions were fitted.
            let moved = d.translation().xy().norm() + d.rotation().log().norm();
            assert!(moved > 1e-3, "{frame:?} {name}: no motion");
        }
    }
}
