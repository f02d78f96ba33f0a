//! For every Fig. 4.1 feature and the §4.2 two-face combinations: the derived 𝒢0 has the
//! figure's dimension, it is the expected subalgebra (an independent check: its motions keep
//! the sampled points on their faces), symmetric localization recovers the coset of the true
//! pose (SFSL and FSL from 1.7° and 1 mm), and with `Symmetry::None` the same data end `Degenerate` with as many free twists.

use lie::random::Rng;
use lie::SE3;
use localize::{Measurement, Problem, Status};
use nalgebra::Vector3;
use symmetric::features::{catalog, perturb, sample};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions, Symmetry};

#[test]
fn derived_g0_has_the_figures_dimension_and_localization_recovers_the_coset() {
    let mut rng = Rng::new(41);
    for feature in catalog().unwrap() {
        let pts = sample(&feature.model, 30, &mut rng);
        let truth = SE3::from_yaw_pitch_roll(0.5, -0.3, 0.2, Vector3::new(100.0, -50.0, 30.0));
        let m: Vec<Measurement> = pts
            .iter()
            .map(|(p, f)| Measurement::new(truth.act_point(p), f.as_str()))
            .collect();
        let problem = Problem::new(feature.model.clone(), &m).unwrap();
        let g0 = problem.symmetry();
        assert_eq!(g0.dim(), feature.g0_dim, "{}", feature.name);
        // Independent check: each 𝒢0 motion keeps every model point on its face.
        for b in g0.basis() {
            for (p, f) in pts.iter().take(60) {
                let face = feature.model.face(f).unwrap();
                let solver = homing::HomeSurface::new(face);
                let moved = SE3::exp(&b.scale(0.3)).act_point(p);
                let d = solver.foot_point(&moved, None).unwrap().signed_distance;
                assert!(
                    d.abs() < 1e-8,
                    "{}: a G0 motion moved a point {d:e} off",
                    feature.name
                );
            }
        }
        let start = perturb(&truth, 0.03, 1.0, &mut rng);
        // SFSL and FSL converge in 3-4 iterations here; the point-to-point TSL family converges
        // linearly (hundreds of iterations, like the Tangent update) and is tested for monotone
        // descent in `properties.rs` instead.
        for alg in [Algorithm::Sfsl, Algorithm::Fsl] {
            let r = symmetric_localize(&problem, alg, &start, &SymmetricOptions::default(), None)
                .unwrap();
            assert_eq!(
                r.free_twists.len(),
                feature.g0_dim,
                "{} {alg:?}",
                feature.name
            );
            assert!(
                matches!(r.run.status, Status::Converged { .. }),
                "{} {alg:?}: {:?}",
                feature.name,
                r.run.status
            );
            let d = r.distance_to(&truth);
            assert!(
                d.rotation < 1e-8 && d.translation < 1e-6,
                "{} {alg:?}: {:.2e} rad {:.2e} mm after {} iterations",
                feature.name,
                d.rotation,
                d.translation,
                r.run.iterations
            );
        }
        // Without the symmetry, the same data are degenerate with the same free motions.
        if feature.g0_dim > 0 {
            let o = {
                let mut o = SymmetricOptions::default();
                o.symmetry = Symmetry::None;
                o
            };
            let r = symmetric_localize(&problem, Algorithm::Sfsl, &start, &o, None).unwrap();
            assert_eq!(r.run.status, Status::Degenerate, "{}", feature.name);
            assert_eq!(r.free_twists.len(), feature.g0_dim, "{}", feature.name);
        }
    }
}

#[test]
fn translation_groups_skip_the_line_search() {
    // A sphere: SE(3)/G0 = T(3), e^{m̂} = I + m̂ exactly, the line search is skipped (paper
    // Remark 3); a cylinder's 𝓜0 has rotations and keeps it.
    use lie::{CosetSpace, Subalgebra};
    use symmetric::{LineSearch, SymmetricUpdate};
    let c = Vector3::new(10.0, -5.0, 3.0);
    let sphere = CosetSpace::reductive(Subalgebra::sphere(&c, 50.0).unwrap(), &Vector3::zeros());
    let u = SymmetricUpdate::new(Algorithm::Stsl, sphere.m0().basis(), None);
    assert_eq!(u.line_search(), LineSearch::None);
    let cyl = CosetSpace::reductive(
        Subalgebra::cylinder(&c, &Vector3::z(), 50.0).unwrap(),
        &Vector3::zeros(),
    );
    let u = SymmetricUpdate::new(Algorithm::Stsl, cyl.m0().basis(), None);
    assert_eq!(u.line_search(), LineSearch::Wolfe);
}
