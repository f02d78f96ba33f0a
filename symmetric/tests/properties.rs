//! Properties on random poses of the paraboloid, a cylinder and two intersecting planes:
//! STSL and SFSL decrease the objective monotonically (paper eq. 11), and the results do not
//! depend on the initial pose's component along G0: starting from g·exp(λ̂), λ ∈ 𝒢0, gives the
//! same coset, for SFSL, FSL and STSL (STSL after the same 60 iterations, unconverged on the
//! paraboloid's weak direction: the iterates themselves commute with the symmetry because 𝓜0 is
//! a reductive complement).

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
    fn stsl_and_sfsl_are_monotone(which in 0usize..3, seed in any::<u64>()) {
        let f = feature(FEATURES[which]);
        let (problem, _, start) = random_problem(&f, seed);
        for alg in [Algorithm::Stsl, Algorithm::Sfsl] {
            let r = symmetric_localize(&problem, alg, &start, &options(), None).unwrap();
            let h = &r.run.objective_history;
            for k in 1..h.len() {
                prop_assert!(
                    h[k] <= h[k - 1] * (1.0 + 1e-12) + 1e-24,
                    "{} {alg:?}: ε rose from {:e} to {:e} at iteration {k}", f.name, h[k - 1], h[k]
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
            let a = symmetric_localize(&problem, alg, &start, &options(), None).unwrap();
            let b = symmetric_localize(&problem, alg, &moved, &options(), None).unwrap();
            let d = a.distance_to(&b.run.pose);
            prop_assert!(
                d.rotation < 1e-8 && d.translation < 1e-6,
                "{} {alg:?}: cosets differ by {:.2e} rad, {:.2e} mm ({} vs {} iterations)",
                f.name, d.rotation, d.translation, a.run.iterations, b.run.iterations
            );
        }
    }
}
