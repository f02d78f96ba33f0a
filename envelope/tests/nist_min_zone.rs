//! Minimum-zone flatness of the NIST plane data sets: the engine's SMZL fit against an
//! independent computation (a sequence of vertical-distance LPs, each solved by clarabel in the
//! frame of the previous plane, converging to the minimum normal-distance zone), and never wider
//! than the least-squares zone. The data sets are the fixtures of `symmetric` (`symmetric::nist`,
//! one copy, with its provenance README).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use lie::SE3;
use localize::{Measurement, Problem};
use nalgebra::{Matrix3, Vector3};
use surfaces::analytic::Plane;
use surfaces::{AnySurface, Face, Model};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

/// min (u − l) over (a, b, c, u, l) with l ≤ z − a x − b y − c ≤ u: the vertical zone.
fn vertical_lp(p: &[Vector3<f64>]) -> (f64, f64, f64) {
    // Variables (a, b, c, u, l); minimize u − l.
    let mut rows = Vec::new();
    let mut h = Vec::new();
    for q in p {
        // z − a x − b y − c ≤ u  →  −x a − y b − c − u ≤ −z
        rows.push(vec![-q.x, -q.y, -1.0, -1.0, 0.0]);
        h.push(-q.z);
        // l ≤ z − a x − b y − c  →  x a + y b + c + l ≤ z
        rows.push(vec![q.x, q.y, 1.0, 0.0, 1.0]);
        h.push(q.z);
    }
    let a = CscMatrix::from(&rows);
    let pm = CscMatrix::zeros((5, 5));
    let c = [0.0, 0.0, 0.0, 1.0, -1.0];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-14,
        tol_gap_rel: 1e-14,
        tol_feas: 1e-14,
        ..DefaultSettings::default()
    };
    let mut s = DefaultSolver::new(
        &pm,
        &c,
        &a,
        &h,
        &[SupportedConeT::NonnegativeConeT(h.len())],
        settings,
    )
    .unwrap();
    s.solve();
    let x = &s.solution.x;
    (x[0], x[1], x[3] - x[4])
}

/// The minimum normal-distance zone by iterated vertical LPs in successive plane frames.
fn independent_flatness(points: &[Vector3<f64>]) -> f64 {
    let c = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let mut frame = Matrix3::identity();
    // Start in the least-squares frame (normal = smallest singular vector).
    let m = nalgebra::DMatrix::from_fn(points.len(), 3, |i, j| points[i][j] - c[j]);
    let v = m.svd(false, true).v_t.unwrap();
    let n = Vector3::new(v[(2, 0)], v[(2, 1)], v[(2, 2)]);
    let t1 = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (t1 - n * n.dot(&t1)).normalize();
    frame.set_row(0, &e1.transpose());
    frame.set_row(1, &n.cross(&e1).transpose());
    frame.set_row(2, &n.transpose());
    let mut zone = 0.0;
    for _ in 0..8 {
        let local: Vec<Vector3<f64>> = points.iter().map(|p| frame * (p - c)).collect();
        let (a, b, w) = vertical_lp(&local);
        let k = (1.0 + a * a + b * b).sqrt();
        zone = w / k;
        // The new normal (−a, −b, 1)/k in the current frame.
        let nl = Vector3::new(-a, -b, 1.0) / k;
        let n_new = frame.transpose() * nl;
        let e1 =
            (frame.row(0).transpose() - n_new * n_new.dot(&frame.row(0).transpose())).normalize();
        frame.set_row(0, &e1.transpose());
        frame.set_row(1, &n_new.cross(&e1).transpose());
        frame.set_row(2, &n_new.transpose());
        if a.abs() + b.abs() < 1e-15 {
            break;
        }
    }
    zone
}

#[test]
fn minimum_zone_flatness_matches_an_independent_lp_and_is_never_wider_than_least_squares() {
    let sets = symmetric::nist::plane_sets().unwrap();
    assert_eq!(sets.len(), 4);
    for set in sets {
        let points = set.points.clone();
        let model = Model::new(
            "plane",
            "mm",
            vec![Face::new("p", AnySurface::Plane(Plane), SE3::identity())],
        )
        .unwrap();
        let m: Vec<Measurement> = points.iter().map(|p| Measurement::new(*p, "p")).collect();
        let problem = Problem::new(model, &m).unwrap();
        let ls = symmetric_localize(
            &problem,
            Algorithm::Sfsl,
            &problem.initial_pose(),
            &SymmetricOptions::default(),
            None,
        )
        .unwrap();
        let ls_zone = {
            let d = &ls.run.residuals;
            d.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - d.iter().copied().fold(f64::INFINITY, f64::min)
        };
        let fit = envelope::zones::minimum_zone(&problem, &ls.representative, problem.symmetry())
            .unwrap();
        let (_, min, max, profile) = fit.faces[0];
        let flatness = max - min;
        let reference = independent_flatness(&points);
        eprintln!(
            "{}: {} points, minimum zone {flatness:.12} (independent {reference:.12}), least squares {ls_zone:.12}, {} iterations, {}",
            set.name,
            points.len(),
            fit.iterations,
            fit.status.reason()
        );
        // At the independent optimum the run says it converged (pla26 ended `no_descent`
        // before the solve's resolution bounded the predicted decrease).
        assert!(
            fit.status.is_converged(),
            "{}: {}",
            set.name,
            fit.status.reason()
        );
        assert!(
            (flatness - reference).abs() < 1e-9,
            "{}: {flatness} vs {reference}",
            set.name
        );
        assert!(flatness <= ls_zone + 1e-12);
        // Centered band: the profile zone equals the form zone for a free offset.
        assert!((profile - flatness).abs() < 1e-9);
    }
}
