//! Properties on random poses of the paraboloid, a cylinder and two intersecting planes:
//! STSL decreases the objective monotonically (paper eq. 11: its Wolfe search on eq. 12 with the
//! foot points fixed, then nearer foot points; the executor accepts every step, so this can
//! fail); SFSL's safeguard accepts only poses whose objective, evaluated independently with cold
//! foot points, does not increase and equals what the executor recorded; and the results do not
//! depend on the initial pose's component along G0: starting from g·exp(λ̂), λ ∈ 𝒢0, gives the
//! same coset, for SFSL, FSL and STSL (STSL after the same 60 iterations, unconverged on the
//! paraboloid's weak direction: the iterates themselves commute with the symmetry because 𝓜0 is
//! a reductive complement); runs that diverge do so from both starts.

use lie::random::Rng;
use lie::SE3;
use localize::{Measurement, Problem};
use proptest::prelude::*;
use symmetric::features::{catalog, perturb, sample, Feature};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

fn feature(name: &str) -> Feature {
    catalog()
        .unwrap()
        .into_iter()
        .find(|f| f.name == name)
        .unwrap()
}

fn random_problem(f: &Feature, seed: u64) -> (Problem, SE3<f64>, SE3<f64>) {
    let mut rng = Rng::new(seed);
    let pts = sample(&f.model, 15, &mut rng);
    let truth = SE3::from_parts(rng.rotation(), rng.unit_vector() * rng.range(0.0, 200.0));
    let m: Vec<Measurement> = pts
        .iter()
        .map(|(p, face)| Measurement::new(truth.act_point(p), face.as_str()))
        .collect();
    let start = perturb(&truth, rng.range(0.0, 0.5), rng.range(0.0, 5.0), &mut rng);
    (Problem::new(f.model.clone(), &m).unwrap(), truth, start)
}

fn options() -> SymmetricOptions {
    let mut o = SymmetricOptions::default();
    o.local.max_iterations = 60;
    o
}

const FEATURES: [&str; 3] = ["paraboloid", "cylinder", "two intersecting planes"];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn stsl_is_monotone_and_sfsl_accepts_only_true_descent(which in 0usize..3, seed in any::<u64>()) {
        let f = feature(FEATURES[which]);
        let (problem, _, start) = random_problem(&f, seed);
        let r = symmetric_localize(&problem, Algorithm::Stsl, &start, &options(), None).unwrap();
        let h = &r.run.objective_history;
        for k in 1..h.len() {
            prop_assert!(
                h[k] <= h[k - 1] * (1.0 + 1e-12) + 1e-24,
                "{} STSL: ε rose from {:e} to {:e} at iteration {k}", f.name, h[k - 1], h[k]
            );
        }
        let mut poses = vec![start];
        let mut seen = |it: &localize::Iteration| if it.accepted { poses.push(it.pose) };
        let r = symmetric_localize(&problem, Algorithm::Sfsl, &start, &options(), Some(&mut seen)).unwrap();
        let untrimmed = problem.with_symmetric_faces_untrimmed().unwrap();
        let e: Vec<f64> = poses
            .iter()
            .map(|g| untrimmed.feet_at(g).unwrap().1.iter().map(|f| f.signed_distance.powi(2)).sum())
            .collect();
        let h = &r.run.objective_history;
        prop_assert_eq!(e.len(), h.len());
        for k in 0..e.len() {
            prop_assert!((e[k] - h[k]).abs() <= 1e-9 * e[k] + 1e-24, "{}: recorded {:e}, independent {:e}", f.name, h[k], e[k]);
            if k > 0 {
                prop_assert!(
                    e[k] <= e[k - 1] * (1.0 + 1e-12) + 1e-24,
                    "{} SFSL: independent ε rose from {:e} to {:e} at iteration {k}", f.name, e[k - 1], e[k]
                );
            }
        }
    }

    #[test]
    fn results_do_not_depend_on_the_start_along_g0(which in 0usize..3, seed in any::<u64>()) {
        let f = feature(FEATURES[which]);
        let (problem, _, start) = random_problem(&f, seed);
        let mut rng = Rng::new(seed ^ 0x5eed);
        let g0 = problem.symmetry().clone();
        let l = problem.length_scale();
        let c: Vec<f64> = (0..g0.dim()).map(|_| rng.range(-0.3, 0.3) * l).collect();
        let moved = start * SE3::exp(&g0.from_coordinates(&c));
        for alg in [Algorithm::Sfsl, Algorithm::Fsl, Algorithm::Stsl] {
            // FSL and SFSL run to the objective floor or the step tolerance (no relative test,
            // which stops the slow weak direction of the paraboloid at a rounding-dependent
            // iteration); STSL runs its 60 iterations.
            let mut o = options();
            if alg != Algorithm::Stsl {
                o.local.relative_decrease = 0.0;
                o.local.max_iterations = 400;
            }
            let a = symmetric_localize(&problem, alg, &start, &o, None).unwrap();
            let b = symmetric_localize(&problem, alg, &moved, &o, None).unwrap();
            // A diverged run (FSL carried 10⁵ mm away along the paraboloid) is compared by its
            // status only: its pose holds nothing that rounding does not swamp.
            prop_assert_eq!(a.run.status.as_str(), b.run.status.as_str(), "{} {:?}", f.name, alg);
            if a.run.status == localize::Status::Diverged {
                continue;
            }
            let d = a.distance_to(&b.run.pose);
            prop_assert!(
                d.rotation < 1e-8 && d.translation < 1e-6,
                "{} {alg:?}: cosets differ by {:.2e} rad, {:.2e} mm ({} vs {} iterations)",
                f.name, d.rotation, d.translation, a.run.iterations, b.run.iterations
            );
        }
    }
}
