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
