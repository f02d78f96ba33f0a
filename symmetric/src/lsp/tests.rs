// The ball-constrained least-squares problem (paper eq. 15) solved by the SVD and the secular
// equation, against clarabel's second-order cone program and against the optimality conditions.

use super::{Linearization, ReducedSystem};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use lie::random::Rng;
use lie::{Twist, SE3};
use localize::Correspondences;
use nalgebra::{DMatrix, DVector, Vector3};

/// Random correspondences: points around a centroid with feet and normals nearby.
fn random_system(
    rng: &mut Rng,
    n: usize,
    lin: Linearization,
    basis: &[Twist<f64>],
) -> ReducedSystem {
    let pose = SE3::identity();
    let y: Vec<Vector3<f64>> = (0..n)
        .map(|_| {
            Vector3::new(
                rng.range(-50.0, 50.0),
                rng.range(-30.0, 30.0),
                rng.range(-5.0, 5.0),
            )
        })
        .collect();
    let x: Vec<Vector3<f64>> = y
        .iter()
        .map(|p| p + Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 0.5)
        .collect();
    let normals: Vec<Vector3<f64>> = (0..n).map(|_| rng.unit_vector()).collect();
    let w: Vec<f64> = (0..n).map(|_| rng.range(0.5, 2.0)).collect();
    let fp: Vec<homing::FootPoint> = x
        .iter()
        .zip(&y)
        .zip(&normals)
        .map(|((xi, yi), ni)| {
            homing::FootPoint::new(
                *xi,
                *ni,
                (0.0, 0.0),
                (yi - xi).dot(ni),
                homing::Location::Interior,
            )
        })
        .collect();
    let faces = vec![0; n];
    let c = Correspondences::new(&pose, &y, &y, &x, &normals, &fp, &faces, &w, 100.0);
    ReducedSystem::new(&c, basis, lin)
}

fn unit_basis() -> Vec<Twist<f64>> {
    (0..6)
        .map(|i| {
            let mut v = [0.0; 6];
            v[i] = 1.0;
            Twist::new(
                Vector3::new(v[0], v[1], v[2]),
                Vector3::new(v[3], v[4], v[5]),
            )
        })
        .collect()
}

/// min ‖A m − b‖ s.t. ‖m‖ ≤ α as the SOCP min t s.t. ‖A m − b‖ ≤ t, ‖m‖ ≤ α, with A and b
/// recovered from the system's linearized objective by probing.
fn socp(sys: &ReducedSystem, alpha: f64) -> DVector<f64> {
    let r = sys.dim();
    // Recover A and b: f(m) = ‖Am − b‖², f(0) = ‖b‖²; use the exact quadratic by probing.
    // H = AᵀA and g = Aᵀb from f(e_i), f(e_i + e_j).
    let f = |m: &DVector<f64>| sys.linearized_objective(m);
    let f0 = f(&DVector::zeros(r));
    let mut h = DMatrix::<f64>::zeros(r, r);
    let mut g = DVector::<f64>::zeros(r);
    let e = |i: usize| DVector::from_fn(r, |k, _| if k == i { 1.0 } else { 0.0 });
    for i in 0..r {
        let fp = f(&e(i));
        let fm = f(&(-e(i)));
        h[(i, i)] = 0.5 * (fp + fm) - f0;
        g[i] = -0.25 * (fp - fm);
    }
    for i in 0..r {
        for j in 0..i {
            let fij = f(&(e(i) + e(j)));
            let v = 0.5 * (fij - f0 + 2.0 * g[i] + 2.0 * g[j] - h[(i, i)] - h[(j, j)]);
            h[(i, j)] = v;
            h[(j, i)] = v;
        }
    }
    // min ½ mᵀHm − gᵀm s.t. ‖m‖ ≤ α: a QP with one second-order cone.
    let hp = DMatrix::from_fn(r, r, |i, j| if j >= i { h[(i, j)] } else { 0.0 });
    let p = CscMatrix::from(&rows(&hp));
    let q: Vec<f64> = g.iter().map(|x| -x).collect();
    // s = [α; m] ∈ SOC(r+1): −A_c m + s = b_c with A_c = [0; −I], b_c = [α; 0].
    let mut ac = vec![vec![0.0; r]; r + 1];
    for i in 0..r {
        ac[i + 1][i] = -1.0;
    }
    let a = CscMatrix::from(&ac);
    let mut b = vec![0.0; r + 1];
    b[0] = alpha;
    let cones = [SupportedConeT::SecondOrderConeT(r + 1)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    DVector::from_vec(solver.solution.x.clone())
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[test]
fn ball_solution_matches_the_socp() {
    let mut rng = Rng::new(7);
    let basis = unit_basis();
    let mut active = 0;
    for trial in 0..40 {
        let lin = if trial % 2 == 0 {
            Linearization::PointToPlane
        } else {
            Linearization::PointToPoint
        };
        let sys = random_system(&mut rng, 30, lin, &basis);
        let free = sys.solve(None, 1e-12);
        let alpha = free.coordinates.norm() * rng.range(0.05, 1.5);
        let step = sys.solve(Some(alpha), 1e-12);
        let reference = socp(&sys, alpha);
        let f = sys.linearized_objective(&step.coordinates);
        let fr = sys.linearized_objective(&reference);
        assert!(step.coordinates.norm() <= alpha * (1.0 + 1e-12));
        // Same optimum (the objective is strictly convex here): ours is at least as low as the
        // interior-point solution, and the points agree to the interior point's accuracy.
        assert!(
            f <= fr * (1.0 + 1e-9) + 1e-12,
            "trial {trial}: {f} vs clarabel {fr}"
        );
        let scale = alpha.max(1e-12);
        assert!(
            (step.coordinates.clone() - reference.clone()).norm() <= 1e-4 * scale,
            "trial {trial}: {} vs {} (alpha {alpha}, f {f}, clarabel {fr})",
            step.coordinates,
            reference
        );
        if step.multiplier > 0.0 {
            active += 1;
            assert!((step.coordinates.norm() - alpha).abs() <= 1e-10 * alpha);
        }
    }
    assert!(
        active >= 10,
        "the constraint was active in {active} of 40 trials"
    );
}

#[test]
fn ball_solution_satisfies_the_optimality_conditions() {
    // (AᵀA + μI) m = Aᵀb with μ ≥ 0 and μ(‖m‖ − α) = 0: checked through the gradient of the
    // linearized objective, ∇f = 2(AᵀAm − Aᵀb) = −2μm, by central differences.
    let mut rng = Rng::new(11);
    let basis = unit_basis();
    for _ in 0..20 {
        let sys = random_system(&mut rng, 25, Linearization::PointToPlane, &basis);
        let free = sys.solve(None, 1e-12);
        let alpha = 0.3 * free.coordinates.norm();
        let s = sys.solve(Some(alpha), 1e-12);
        assert!(s.multiplier > 0.0);
        let m = &s.coordinates;
        for i in 0..m.len() {
            let h = 1e-4 * alpha.max(1e-3);
            let mut mp = m.clone();
            mp[i] += h;
            let mut mm = m.clone();
            mm[i] -= h;
            let gi = (sys.linearized_objective(&mp) - sys.linearized_objective(&mm)) / (2.0 * h);
            let expect = -2.0 * s.multiplier * m[i];
            let tol = 1e-6 * (1.0 + expect.abs() + sys.residual_norm_squared() / alpha);
            assert!((gi - expect).abs() <= tol, "{gi} vs {expect}");
        }
    }
}

#[test]
fn inactive_ball_gives_the_least_squares_solution_and_subspaces_are_respected() {
    let mut rng = Rng::new(3);
    // A 3-dimensional subspace (the M0 of a plane: v_z, ω_x, ω_y) with non-orthonormal input.
    let basis = vec![
        Twist::new(Vector3::new(0.0, 0.0, 2.0), Vector3::zeros()),
        Twist::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(1.0, 0.0, 0.0)),
        Twist::new(Vector3::zeros(), Vector3::new(0.3, 1.0, 0.0)),
    ];
    let sys = random_system(&mut rng, 20, Linearization::PointToPlane, &basis);
    assert_eq!(sys.dim(), 3);
    let free = sys.solve(None, 1e-12);
    let big = sys.solve(Some(10.0 * free.coordinates.norm()), 1e-12);
    assert_eq!(big.multiplier, 0.0);
    assert!(
        (big.coordinates.clone() - free.coordinates.clone()).norm()
            < 1e-14 * free.coordinates.norm().max(1.0)
    );
    // The step lies in the subspace: no v_x, v_y, ω_z.
    let t = free.twist;
    assert!(t.v.x.abs() < 1e-12 && t.v.y.abs() < 1e-12 && t.omega.z.abs() < 1e-12);
}
