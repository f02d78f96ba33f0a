//! The hybrid algorithm on the thesis's examples, the infeasible cases, and the engine's
//! guarantees on random feasible problems.

use envelope::engine::{restore, slp, SlpOptions, SlpProblem};
use envelope::hybrid::{hybrid, HybridStatus, Method};
use envelope::simulate::{measurements, Sampling};
use envelope::strategies::{min_margin, Envelopment, Machinability};
use envelope::thesis::{blade_example_4_3_3, exact_pose, initial_pose};
use lie::random::Rng;
use lie::SE3;
use localize::Problem;
use nalgebra::Vector3;
use proptest::prelude::*;
use surfaces::{Model, Role};

fn sampling(fin: usize, unf: usize, extra: f64) -> Sampling {
    Sampling::new(fin, unf, extra, 0.02, 0.01)
}

#[test]
fn thesis_examples_envelop_within_the_allowances_near_the_exact_pose() {
    for (model, method, fin, unf) in [
        ("one-finished-plane", Method::LeastSquares, 30, 70),
        ("two-finished-planes", Method::LeastSquares, 40, 50),
        ("one-finished-plane", Method::Minimax, 30, 70),
        ("two-finished-planes", Method::Minimax, 40, 50),
    ] {
        let m = Model::catalog(model).unwrap();
        let points = measurements(&m, &exact_pose(), &sampling(fin, unf, 0.0), 431);
        let problem = Problem::new(m, &points).unwrap();
        let r = hybrid(&problem, method, &initial_pose().unwrap()).unwrap();
        // Every SLP stage reaches its optimum and says so (issue 24: two of these ended
        // `no_descent` when the solver's rounding was taken for a predicted decrease).
        for s in &r.stages {
            eprintln!(
                "{model} {method:?}: {} {} after {}",
                s.stage,
                s.status.reason(),
                s.iterations
            );
            assert!(
                s.status.is_converged(),
                "{model} {method:?}: stage {} ended {}",
                s.stage,
                s.status.reason()
            );
        }
        // The fit of the finished faces leaves the G0 component of the start.
        let rep = exact_pose().error_to(&r.representative);
        assert!(
            rep.translation > 10.0,
            "{model} {method:?}: representative only {:.3} mm off",
            rep.translation
        );
        // The envelopment keeps every allowance and lands near the exact pose.
        let c = r.min_clearance.unwrap();
        assert!(c >= -1e-9, "{model} {method:?}: clearance {c}");
        for f in r.faces.iter().filter(|f| f.role == Role::Unfinished) {
            assert_eq!(f.met, Some(true), "{model}: {}", f.id);
        }
        let e = exact_pose().error_to(&r.pose);
        assert!(
            e.translation <= 0.2 && e.rotation.to_degrees() <= 0.1,
            "{model} {method:?}: {:.4} mm, {:.4}°",
            e.translation,
            e.rotation.to_degrees()
        );
        // G0: the plane's SE(2), or translation along the two planes' common line.
        assert_eq!(
            r.free_twists.len(),
            if model == "one-finished-plane" { 3 } else { 1 }
        );
    }
}

#[test]
fn infeasible_cases_are_results_with_the_violated_faces() {
    // Less stock than the allowances: no motion along G0 keeps them.
    let m = Model::catalog("one-finished-plane").unwrap();
    let points = measurements(&m, &exact_pose(), &sampling(30, 70, -0.5), 7);
    let problem = Problem::new(m, &points).unwrap();
    let r = hybrid(&problem, Method::LeastSquares, &initial_pose().unwrap()).unwrap();
    assert_eq!(r.status, HybridStatus::InsufficientAllowance);
    assert!(r.min_clearance.unwrap() < -0.3);
    assert!(!r.violated.is_empty());
    // The top (u1) cannot be helped by any motion along the plane's G0; it is named.
    assert!(r.violated.iter().any(|v| v == "u1"), "{:?}", r.violated);
    for f in r.faces.iter().filter(|f| f.met == Some(false)) {
        assert!(r.violated.contains(&f.id));
    }
    // The blade with t = 0.02: no satisfactory transformation (thesis Example 4.3.3); t = 0.03
    // has one.
    for (t, expect) in [
        (0.02, HybridStatus::Infeasible),
        (0.03, HybridStatus::Satisfactory),
    ] {
        let model = blade_example_4_3_3(t).unwrap();
        let truth = SE3::from_yaw_pitch_roll(0.4, -0.1, 0.2, Vector3::new(150.0, -80.0, 40.0));
        let pts = measurements(&model, &truth, &sampling(150, 100, 0.2), 433);
        let problem = Problem::new(model, &pts).unwrap();
        let r = hybrid(&problem, Method::LeastSquares, &truth).unwrap();
        assert_eq!(r.status, expect, "t = {t}");
        if expect == HybridStatus::Infeasible {
            assert!(
                r.violated.iter().any(|v| v.starts_with("root-")),
                "{:?}",
                r.violated
            );
        }
    }
}

#[test]
fn minimum_zones_are_never_wider_than_least_squares_zones() {
    for model in ["one-finished-plane", "two-finished-planes"] {
        let m = Model::catalog(model).unwrap();
        let finished: Vec<_> = measurements(&m, &exact_pose(), &sampling(40, 0, 0.0), 99);
        let problem = Problem::new(m, &finished).unwrap();
        let ls = symmetric::symmetric_localize(
            &problem,
            symmetric::Algorithm::Sfsl,
            &initial_pose().unwrap(),
            &Default::default(),
            None,
        )
        .unwrap();
        let lsz = envelope::hybrid::face_reports(&problem, &ls.representative).unwrap();
        let mz = envelope::zones::minimum_zone(&problem, &ls.representative, problem.symmetry())
            .unwrap();
        let ls_sum: f64 = lsz.iter().filter_map(|f| f.zone).sum();
        let mz_sum: f64 = mz.faces.iter().map(|f| f.3).sum();
        assert!(mz_sum <= ls_sum + 1e-12, "{model}: {mz_sum} vs {ls_sum}");
        if mz.faces.len() == 1 {
            assert!(mz.faces[0].3 <= lsz[0].zone.unwrap() + 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn envelopment_keeps_every_constraint_and_never_worsens_a_feasible_start(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let m = Model::catalog("one-finished-plane").unwrap();
        let m = m.with_symmetric_faces_untrimmed(m.size());
        let base = Model::catalog("one-finished-plane").unwrap();
        let truth = SE3::from_yaw_pitch_roll(rng.range(-3.0, 3.0), 0.0, 0.0, Vector3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), 5.0));
        let s = Sampling::new(0, 40, rng.range(0.1, 1.0), 0.0, 0.01);
        let pts = measurements(&base, &truth, &s, seed ^ 1);
        let u = Problem::new(m.clone(), &pts).unwrap();
        let g0 = lie::Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), 100.0).unwrap().basis();
        let allow: Vec<Option<f64>> = m.faces().iter().map(|f| f.allowance()).collect();
        // A feasible start: the machinability optimum from a perturbed pose.
        let start = truth * SE3::exp(&lie::Twist::new(Vector3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), 0.0), Vector3::z() * rng.range(-0.02, 0.02)));
        let mach = Machinability::new(allow.clone());
        let feasible = slp(&u, &g0, &mach, &start, &SlpOptions::default()).unwrap();
        prop_assume!(min_margin(&allow, &feasible.residuals, u.faces()) >= 0.0);
        let env = Envelopment::new(allow.clone(), envelope::strategies::EnvelopmentObjective::Stock);
        let r = slp(&u, &g0, &env, &feasible.pose, &SlpOptions::default()).unwrap();
        let pose = restore(&u, &g0, &env, &r.pose).unwrap();
        let res: Vec<f64> = u.feet_at(&pose).unwrap().1.iter().map(|f| f.signed_distance).collect();
        let margin = min_margin(&allow, &res, u.faces());
        prop_assert!(margin >= -1e-9, "constraint broken by {margin:e}");
        let before = env.merit(&feasible.residuals, u.faces());
        let after = env.merit(&res, u.faces());
        prop_assert!(after <= before * (1.0 + 1e-12), "objective {after} > {before}");
    }
}
