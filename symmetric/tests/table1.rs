//! The paper's Section 4 experiment against its Table 1 (`symmetric-localization-convergence.txt`).
//! The configuration is compared modulo G0 (rotations about the paraboloid's axis): the third
//! column of R (the image of the axis) and the translation p.

use lie::SE3;
use localize::Status;
use nalgebra::Matrix3x4;
use symmetric::paper::{section4_problem, section4_truth, SECTION4_DELTA, TABLE_1};
use symmetric::{symmetric_localize, Algorithm, LineSearch, SymmetricOptions, SymmetricResult};

fn run(alg: Algorithm, ball: Option<f64>, search: Option<LineSearch>) -> SymmetricResult {
    let problem = section4_problem().unwrap();
    let mut o = SymmetricOptions::default();
    o.local.relative_decrease = SECTION4_DELTA;
    o.ball_radius = ball;
    o.line_search = search;
    symmetric_localize(&problem, alg, &SE3::identity(), &o, None).unwrap()
}

/// max |Δ| over the third column of R and over p.
fn modulo_g0(g: &SE3<f64>, printed: &Matrix3x4<f64>) -> (f64, f64) {
    let h = g.to_homogeneous();
    let mut axis: f64 = 0.0;
    let mut p: f64 = 0.0;
    for i in 0..3 {
        axis = axis.max((h[(i, 2)] - printed[(i, 2)]).abs());
        p = p.max((h[(i, 3)] - printed[(i, 3)]).abs());
    }
    (axis, p)
}

fn printed(name: &str) -> Matrix3x4<f64> {
    TABLE_1
        .iter()
        .find(|r| r.algorithm == name)
        .and_then(|r| r.matrix())
        .unwrap()
}

#[test]
fn tsl_converges_falsely_to_the_papers_configuration() {
    let r = run(Algorithm::Tsl, None, None);
    let (axis, p) = modulo_g0(&r.run.pose, &printed("TSL"));
    assert!(axis < 5e-4 && p < 5e-4, "axis {axis:.2e}, p {p:.2e}");
    assert!(matches!(r.run.status, Status::Converged { .. }));
    // False: the axis is flipped (coset distance to the truth ≈ π).
    assert!(r.distance_to(&section4_truth()).rotation > 3.0);
    assert_eq!(r.run.iterations, 6, "the paper's count");
}

#[test]
fn fsl_diverges() {
    let r = run(Algorithm::Fsl, None, None);
    assert_eq!(r.run.status, Status::Diverged);
}

#[test]
fn stsl_stops_at_the_papers_configuration() {
    let r = run(Algorithm::Stsl, None, None);
    let (axis, p) = modulo_g0(&r.run.pose, &printed("STSL"));
    assert!(axis < 5e-4 && p < 5e-3, "axis {axis:.2e}, p {p:.2e}");
    let exact = run(Algorithm::Stsl, None, Some(LineSearch::Exact));
    let (axis, p) = modulo_g0(&exact.run.pose, &printed("STSL"));
    assert!(
        axis < 1e-4 && p < 1e-4,
        "exact search: axis {axis:.2e}, p {p:.2e}"
    );
}

#[test]
fn bounded_fsl_and_sfsl_recover_the_truth() {
    let truth = section4_truth();
    for (alg, ball) in [(Algorithm::Fsl, Some(10.0)), (Algorithm::Sfsl, None)] {
        let r = run(alg, ball, None);
        let d = r.distance_to(&truth);
        assert!(
            d.rotation < 1e-6 && d.translation < 1e-6,
            "{alg:?}: {:.2e} rad, {:.2e}",
            d.rotation,
            d.translation
        );
        assert!(
            r.run.iterations <= 10,
            "{alg:?}: {} iterations",
            r.run.iterations
        );
        // The representative keeps the identity's G0 component: it is exp(m), m ∈ M0, which for
        // this truth (a rotation about (1, 1, 0)) is the truth itself, as printed by the paper.
        let (axis, p) = modulo_g0(&r.representative, &printed("SFSL"));
        assert!(axis < 1e-4 && p < 1e-4);
        let h = r.representative.to_homogeneous();
        let full = printed("SFSL");
        for i in 0..3 {
            for j in 0..4 {
                assert!((h[(i, j)] - full[(i, j)]).abs() < 1e-4, "({i},{j})");
            }
        }
    }
}
