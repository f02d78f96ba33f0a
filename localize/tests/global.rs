//! Acceptance: global localization finds the true pose of the turbine blade from random poses with
//! arbitrary orientation, every time, with 50 noisy points (N(0, 0.01²) mm along the normals).
//! "Finds" means: its result equals the local result started at the true pose (the global
//! optimum for that data) within 1e-7, and is near the truth within the noise.
//! Default: 40 poses; all 200 with `--ignored`.

mod common;
use common::*;
use localize::global::{global_localize, so3_cover, table_2_1, GlobalOptions};
use localize::*;
use surfaces::Model;

fn run(poses: usize) {
    let model = Model::catalog("turbine-blade").unwrap();
    let mut rng = Rng::new(51);
    let options = {
        let mut o = GlobalOptions::default();
        o.acceptance_rms = Some(0.03);
        o
    };
    let mut tried = Vec::new();
    for i in 0..poses {
        let truth = random_pose(&mut rng);
        let m = sample(&model, &truth, 50, &mut rng, 0.0, 0.01);
        let p = Problem::new(model.clone(), &m).unwrap();
        let g = global_localize(&p, &mut HongTan, &options).unwrap();
        let reference =
            localize(&p, &mut HongTan, &truth, &LocalizeOptions::default(), None).unwrap();
        let e = reference.pose.error_to(&g.best.pose);
        assert!(
            g.accepted,
            "pose {i}: nothing accepted after {} starts (best rms {})",
            g.tried,
            g.best.rms()
        );
        assert!(
            e.rotation < 1e-7 && e.translation < 1e-5,
            "pose {i}: global result differs from the optimum: {e:?}"
        );
        let t = truth.error_to(&g.best.pose);
        assert!(t.rotation < 1e-3 && t.translation < 0.05, "pose {i}: {t:?}");
        tried.push(g.tried);
    }
    tried.sort();
    eprintln!(
        "local runs per global localization: median {}, max {}",
        tried[tried.len() / 2],
        tried[tried.len() - 1]
    );
}

#[test]
fn turbine_blade_from_any_orientation() {
    run(40);
}

#[test]
#[ignore = "200 poses (about a minute in release); run with --release --ignored"]
fn turbine_blade_from_200_orientations() {
    run(200);
}

#[test]
fn starts_are_the_table_and_a_uniform_cover() {
    let t = table_2_1();
    assert_eq!(t.len(), 16);
    assert!(t.iter().all(|(_, b, _)| *b == 45.0));
    // The default cover is dense enough for the basins of the local updates: every rotation of a
    // random sample is within 30° of a cover element.
    let n = GlobalOptions::default().cover;
    let cover = so3_cover(n);
    let mut rng = Rng::new(7);
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        let r = lie::SO3::from_quaternion_components(rng.quaternion()).unwrap();
        let d = cover
            .iter()
            .map(|c| c.angle_to(&r))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d);
    }
    eprintln!(
        "{n} cover rotations: largest gap {:.1}°",
        worst.to_degrees()
    );
    assert!(
        worst < 30f64.to_radians(),
        "largest gap {}°",
        worst.to_degrees()
    );
}
