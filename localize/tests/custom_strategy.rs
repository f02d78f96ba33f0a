//! The Levenberg–Marquardt strategy of `examples/custom_strategy.rs`, written against the public
//! API only, runs on the executor: from 60° it reaches the truth on noise-free data, and on noisy
//! data the same least-squares optimum as the built-in Hong-Tan update (an independent
//! implementation of the point-to-plane fit).

#[path = "../examples/custom_strategy.rs"]
mod example;

use localize::{localize, HongTan, LocalizeOptions, Status};

#[test]
fn a_third_party_strategy_runs_on_the_executor() {
    for seed in 0..12 {
        let (problem, truth, start) = example::setup(seed, 0.0).unwrap();
        let r = example::run(&problem, &start).unwrap();
        let e = truth.error_to(&r.pose);
        assert!(
            e.rotation < 1e-8 && e.translation < 1e-8,
            "seed {seed}: {e:?} ({})",
            r.status.as_str()
        );
        assert!(
            matches!(r.status, Status::Converged { .. }),
            "{:?}",
            r.status
        );
    }
    for seed in 0..6 {
        let (problem, _, start) = example::setup(100 + seed, 0.01).unwrap();
        let lm = example::run(&problem, &start).unwrap();
        let ht = localize(
            &problem,
            &mut HongTan,
            &start,
            &LocalizeOptions::new()
                .with_max_iterations(300)
                .with_relative_decrease(1e-15),
            None,
        )
        .unwrap();
        let e = lm.pose.error_to(&ht.pose);
        // Both stop where the decrease left is at the rounding level of E ≈ 8e-3 mm² (σ = 0.01
        // mm on 80 points): 1e-7 mm is four orders of magnitude below the noise.
        assert!(
            e.rotation < 1e-9 && e.translation < 1e-7,
            "seed {seed}: {e:?}"
        );
    }
}

/// Issue 24: the strategy's state lives across the whole run of an unlabelled robust fit (the
/// correspondence and weighting stages run inside the executor, which calls `init` once): the
/// damping λ an observer sees follows λ_k = λ_{k−1}/3 after an accepted step and ×10 after a
/// rejected one from λ_0 = 10⁻², through every level. (Re-initializing the strategy per
/// iteration, as the outer loops did, resets λ to 10⁻² each time.) And each iteration makes
/// exactly one foot-point pass: the correspondence stage reuses the trial's foot points.
#[test]
fn strategy_state_and_one_foot_point_pass_per_iteration_in_a_robust_scan_fit() {
    use lie::SE3;
    use localize::{Iteration, Kernel, Problem, Weighting};
    use nalgebra::Vector3;
    let model = surfaces::Model::catalog("bracket").unwrap();
    let mut rng = lie::random::Rng::new(5);
    let truth = SE3::from_yaw_pitch_roll(0.3, -0.1, 0.2, Vector3::new(20.0, 10.0, -5.0));
    let mut m = localize::simulate::sample(&model, &truth, 300, &mut rng, 0.0, 0.002);
    for (i, p) in m.iter_mut().enumerate() {
        p.face.clear();
        if i % 10 == 0 {
            p.point += rng.unit_vector() * 2.0;
        }
    }
    let problem = Problem::new(model, &m).unwrap();
    assert_eq!(problem.unlabelled().len(), 300);
    let start = truth * SE3::from_yaw_pitch_roll(0.02, 0.01, -0.01, Vector3::new(0.3, -0.2, 0.2));
    let options = LocalizeOptions::new()
        .with_max_iterations(300)
        .with_relative_decrease(1e-12)
        .with_weighting(Weighting::new(Some(Kernel::Tukey)));
    let mut seen: Vec<Iteration> = Vec::new();
    let mut observer = |it: &Iteration| seen.push(it.clone());
    let mut lm = example::LevenbergMarquardt::new(1e-2);
    let r = localize(&problem, &mut lm, &start, &options, Some(&mut observer)).unwrap();
    assert!(r.status.is_converged(), "{:?}", r.status);
    assert!(r.scale_path.len() >= 2, "levels {:?}", r.scale_path);
    let e = truth.error_to(&r.pose);
    assert!(e.translation < 2e-3 && e.rotation < 2e-5, "{e:?}");
    let mut lambda = 1e-2;
    let mut rejected = 0;
    for it in &seen {
        lambda = if it.accepted {
            f64::max(lambda / 3.0, 1e-12)
        } else {
            rejected += 1;
            f64::min(lambda * 10.0, 1e12)
        };
        let shown = it
            .strategy_state
            .iter()
            .find(|(n, _)| *n == "lambda")
            .map(|(_, v)| *v)
            .unwrap();
        assert!(
            (shown - lambda).abs() <= 1e-12 * lambda,
            "iteration {}: λ {shown} where the run's feedback gives {lambda}",
            it.k
        );
    }
    assert!(seen.len() > 3 && rejected < seen.len());

    // Hong-Tan takes every proposal: one trial pose, one foot-point pass per iteration (plus
    // the pass at the start).
    let mut passes: Vec<usize> = Vec::new();
    let mut count = |it: &Iteration| passes.push(it.foot_point_passes);
    let r = localize(&problem, &mut HongTan, &start, &options, Some(&mut count)).unwrap();
    assert!(r.status.is_converged(), "{:?}", r.status);
    assert_eq!(passes.len(), r.iterations);
    for (k, p) in passes.iter().enumerate() {
        assert_eq!(*p, k + 2, "iteration {}: {passes:?}", k + 1);
    }
    assert_eq!(r.foot_point_passes, r.iterations + 1);
}
