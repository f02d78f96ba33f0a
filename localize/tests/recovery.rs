//! Acceptance: noise-free data on the bracket and the turbine blade, random true poses: every
//! strategy recovers the pose to 1e-9 rad and 1e-9 mm from initial errors of 30° (Hong-Tan: 45°).
//!
//! The default run uses 8 poses per strategy and model; the full study (100 poses each) is
//! `cargo test -p localize --release --test recovery -- --ignored`.
//! Menq's update (a faithful baseline: a general 3×3 matrix from a generalized inverse, then
//! Euler angles) is not robust at 30°: in the full study it fails on 4% of the bracket poses even
//! with the safeguard and on most turbine-blade poses, where its objective grows. Its success
//! rates are printed, and the test asserts what it does achieve: recovery from 5°.

mod common;
use common::*;
use localize::*;
use surfaces::Model;

fn recover(
    model_name: &str,
    strategy: &mut dyn UpdateStrategy,
    angle_deg: f64,
    poses: usize,
    line_search: bool,
    seed: u64,
) -> (usize, f64, f64, usize) {
    let model = Model::catalog(model_name).unwrap();
    let mut rng = Rng::new(seed);
    let opts = LocalizeOptions::new()
        .with_max_iterations(5000)
        .with_acceptance(if line_search {
            Acceptance::Backtracking
        } else {
            Acceptance::None
        });
    let (mut ok, mut worst_r, mut worst_p, mut worst_it) = (0, 0.0f64, 0.0f64, 0);
    for _ in 0..poses {
        let truth = random_pose(&mut rng);
        let m = sample(&model, &truth, 70, &mut rng, 0.0, 0.0);
        let p = Problem::new(model.clone(), &m).unwrap();
        let start = perturbed(&truth, &mut rng, angle_deg.to_radians(), 5.0);
        let r = localize(&p, strategy, &start, &opts, None).unwrap();
        let e = truth.error_to(&r.pose);
        if e.rotation <= 1e-9 && e.translation <= 1e-9 {
            ok += 1;
        }
        worst_r = worst_r.max(e.rotation);
        worst_p = worst_p.max(e.translation);
        worst_it = worst_it.max(r.iterations);
    }
    (ok, worst_r, worst_p, worst_it)
}

fn check_all(poses: usize) {
    for model in ["bracket", "turbine-blade"] {
        for (s, angle) in [
            ("variational", 30.0),
            ("tangent", 30.0),
            ("icp", 30.0),
            ("hong-tan", 45.0),
        ] {
            let mut strategy = s
                .parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .unwrap();
            let (ok, r, p, it) = recover(model, strategy.as_mut(), angle, poses, false, 11);
            eprintln!("{model} {s} from {angle}°: {ok}/{poses} within 1e-9; worst {r:.1e} rad, {p:.1e} mm, {it} iterations");
            assert_eq!(ok, poses, "{model} {s}: worst {r:e} rad {p:e} mm");
        }
        // Menq's update is measured, not asserted, at 30° (see `menq_is_measured`).
        for (linearized, ls) in [(false, false), (false, true), (true, false), (true, true)] {
            let (ok, r, p, it) = recover(
                model,
                &mut Menq::new(linearized, false),
                30.0,
                poses,
                ls,
                11,
            );
            eprintln!("{model} menq (linearized {linearized}, safeguard {ls}) from 30°: {ok}/{poses} within 1e-9; worst {r:.1e} rad, {p:.1e} mm, {it} iterations");
        }
        // The orthogonalized variant (not Menq's update), measured for the open decision.
        for linearized in [false, true] {
            let (ok, r, p, it) = recover(
                model,
                &mut Menq::new(linearized, true),
                30.0,
                poses,
                false,
                11,
            );
            eprintln!("{model} menq orthogonalized (linearized {linearized}) from 30°: {ok}/{poses} within 1e-9; worst {r:.1e} rad, {p:.1e} mm, {it} iterations");
            // With the Euler-angle step replaced by the nearest rotation every pose is recovered:
            // the Euler step is what fails (localize/README.md).
            assert_eq!(ok, poses, "{model}: orthogonalized Menq {ok}/{poses}");
        }
    }
}

#[test]
fn every_strategy_recovers_random_poses() {
    check_all(8);
}

#[test]
#[ignore = "the full study: 100 poses per strategy and model (minutes); run with --release --ignored"]
fn every_strategy_recovers_100_random_poses() {
    check_all(100);
}

#[test]
fn menq_is_measured() {
    // Measured, not asserted, at 30°: the counts are printed. Asserted: recovery from 5° to 1e-9
    // for the linearized update on both workpieces, and for the update as printed on the bracket
    // (on the blade the printed update fails even from 5° for some point sets).
    for model in ["bracket", "turbine-blade"] {
        for linearized in [false, true] {
            let (ok, _, _, _) =
                recover(model, &mut Menq::new(linearized, false), 30.0, 6, false, 3);
            eprintln!("{model} menq (linearized {linearized}) from 30°: {ok}/6 within 1e-9");
            let (ok_small, r, p, _) =
                recover(model, &mut Menq::new(linearized, false), 5.0, 4, false, 3);
            eprintln!("{model} menq (linearized {linearized}) from 5°: {ok_small}/4 within 1e-9");
            if linearized || model == "bracket" {
                assert_eq!(
                    ok_small, 4,
                    "{model} menq (linearized {linearized}) from 5°: worst {r:e} rad {p:e} mm"
                );
            }
        }
    }
}
