//! The reliability formulas against hand-computed cases: one plane (closed forms for every
//! quantity) and the corner of a cube (three planes: closed-form translation bound; the rest
//! against an independent finite-difference Jacobian).

use lie::{Subalgebra, SE3};
use localize::{Measurement, Problem};
use nalgebra::{DMatrix, Matrix3, Vector3};
use surfaces::analytic::Plane;
use surfaces::{AnySurface, Face, Model};
use tolerance::quantiles::f_critical;
use tolerance::reliability;

fn plane_model() -> Model {
    Model::new(
        "plane",
        "mm",
        vec![Face::new("p", AnySurface::Plane(Plane), SE3::identity())],
    )
    .unwrap()
}

#[test]
fn single_plane_matches_the_closed_forms() {
    // Points (±a, ±b) at height +δ and (±2a, ±2b) at −δ: the deviations are orthogonal to the
    // plane's motions (1, x, y), so the identity is the least-squares pose, E* = 8δ².
    let (a, b, delta) = (30.0, 20.0, 0.01);
    let mut m = Vec::new();
    for (k, s) in [(1.0, 1.0), (2.0, -1.0)] {
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            m.push(Measurement::new(
                Vector3::new(sx * k * a, sy * k * b, s * delta),
                "p",
            ));
        }
    }
    let problem = Problem::new(plane_model(), &m).unwrap();
    let g0 = problem.symmetry().clone();
    assert_eq!(g0.dim(), 3);
    let conf = 0.99;
    let r = reliability(&problem, &SE3::identity(), &g0, conf).unwrap();
    assert_eq!(r.dof, 5);
    assert_eq!(r.determined, 3);
    assert!(r.determined_only);
    let e_star = 8.0 * delta * delta;
    assert!((r.residual - e_star).abs() < 1e-15);
    // F-test: λ_p = 8 (the normal only), λ_r = 20 min(a, b)² (axes x and y; z is in G0).
    let f = f_critical(0.01, 5.0, 5.0).unwrap();
    let d = ((f - 1.0) * e_star / 8.0).sqrt();
    let theta = ((f - 1.0) * e_star / (20.0 * b * b)).sqrt();
    assert!((r.f_test.translation_bound - d).abs() < 1e-12 * d);
    assert!((r.f_test.rotation_bound - theta).abs() < 1e-10 * theta);
    assert!((r.f_test.worst_translation_direction.z.abs() - 1.0).abs() < 1e-12);
    // b < a: the weakest rotation is about x (the short side's lever arm is b).
    assert!((r.f_test.worst_rotation_axis.x.abs() - 1.0).abs() < 1e-12);
    // Covariance: JᵀJ = diag(8, 20b², 20a²) in (v_z, ω_x, ω_y), σ̂² = E*/5.
    let s2 = e_star / 5.0;
    let t_bound = (f_critical(0.01, 1.0, 5.0).unwrap() * s2 / 8.0).sqrt();
    let r_bound = (2.0 * f_critical(0.01, 2.0, 5.0).unwrap() * s2 / (20.0 * b * b)).sqrt();
    let c = &r.covariance;
    assert!((c.sigma - s2.sqrt()).abs() < 1e-15);
    assert!((c.bounds.translation_bound - t_bound).abs() < 1e-12 * t_bound);
    assert!((c.bounds.rotation_bound - r_bound).abs() < 1e-10);
    assert!((c.matrix[(2, 2)] - s2 / 8.0).abs() < 1e-15);
    assert!((c.matrix[(3, 3)] - s2 / (20.0 * b * b)).abs() < 1e-15);
    assert!((c.matrix[(4, 4)] - s2 / (20.0 * a * a)).abs() < 1e-15);
    for i in [0, 1, 5] {
        assert!(
            c.matrix[(i, i)].abs() < 1e-18,
            "G0 direction {i} has variance"
        );
    }
}

/// Three faces of a cube meeting at the origin (x = 0, y = 0, z = 0, outward normals −x, −y, −z).
fn corner_model() -> Model {
    let face = |id: &str, normal: Vector3<f64>| {
        let g = surfaces::face::frame_from_axes(&Vector3::zeros(), &normal, None).unwrap();
        Face::new(id, AnySurface::Plane(Plane), g)
    };
    Model::new(
        "corner",
        "mm",
        vec![
            face("x0", -Vector3::x()),
            face("y0", -Vector3::y()),
            face("z0", -Vector3::z()),
        ],
    )
    .unwrap()
}

#[test]
fn corner_of_a_cube_matches_closed_forms_and_an_independent_jacobian() {
    let model = corner_model();
    let mut rng = lie::random::Rng::new(5);
    let counts = [7usize, 9, 12];
    let mut m = Vec::new();
    for (axis, count) in counts.iter().enumerate() {
        for _ in 0..*count {
            let mut p = Vector3::new(
                rng.range(5.0, 95.0),
                rng.range(5.0, 95.0),
                rng.range(5.0, 95.0),
            );
            p[axis] = 0.01 * rng.normal();
            m.push(Measurement::new(p, ["x0", "y0", "z0"][axis]));
        }
    }
    let problem = Problem::new(model, &m).unwrap();
    // Localize (Hong-Tan) so that the pose is the least-squares optimum.
    let res = localize::localize(
        &problem,
        &mut localize::HongTan,
        &SE3::identity(),
        &localize::LocalizeOptions::default(),
        None,
    )
    .unwrap();
    let pose = res.pose;
    let g0 = Subalgebra::trivial(problem.length_scale()).unwrap();
    let rel = reliability(&problem, &pose, &g0, 0.99).unwrap();
    let n = m.len();
    assert_eq!(rel.dof, n - 6);
    // F-test translation: J_p = diag(7, 9, 12) in the model frame, so λ_p = 7 along x.
    let f = f_critical(0.01, (n - 6) as f64, (n - 6) as f64).unwrap();
    let d = ((f - 1.0) * rel.residual / 7.0).sqrt();
    assert!((rel.f_test.translation_bound - d).abs() < 1e-9 * d);
    let dir = pose
        .rotation()
        .inverse()
        .act(&rel.f_test.worst_translation_direction);
    assert!((dir.x.abs() - 1.0).abs() < 1e-6);
    // F-test rotation: J_r summed here independently, q_i = g⁻¹y_i.
    let mut jr = Matrix3::zeros();
    for mm in &m {
        let q = pose.inverse_act_point(&mm.point);
        let normal = match mm.face.as_str() {
            "x0" => -Vector3::x(),
            "y0" => -Vector3::y(),
            _ => -Vector3::z(),
        };
        let v = normal.cross(&q);
        jr += v * v.transpose();
    }
    let lam_r = jr.symmetric_eigen().eigenvalues.min();
    let theta = ((f - 1.0) * rel.residual / lam_r).sqrt();
    assert!((rel.f_test.rotation_bound - theta).abs() < 1e-9 * theta);
    // Covariance against a finite-difference Jacobian of the signed distances with respect to
    // the pose error (δp, δθ) in the machine frame: g(ε) = (exp(δθ) R, p + δp).
    let dist = |g: &SE3<f64>| -> Vec<f64> {
        m.iter()
            .map(|mm| {
                let q = g.inverse_act_point(&mm.point);
                match mm.face.as_str() {
                    "x0" => -q.x,
                    "y0" => -q.y,
                    _ => -q.z,
                }
            })
            .collect()
    };
    let h = 1e-6;
    let mut jac = DMatrix::<f64>::zeros(n, 6);
    for k in 0..6 {
        let mut e = [0.0; 6];
        e[k] = h;
        let pert = |s: f64| {
            let dp = Vector3::new(e[0], e[1], e[2]) * s;
            let dth = Vector3::new(e[3], e[4], e[5]) * s;
            let rot = lie::SO3::exp(&dth) * *pose.rotation();
            SE3::from_parts(rot, pose.translation() + dp)
        };
        let (a, b) = (dist(&pert(1.0)), dist(&pert(-1.0)));
        for i in 0..n {
            jac[(i, k)] = (a[i] - b[i]) / (2.0 * h);
        }
    }
    let s2 = rel.residual / (n - 6) as f64;
    let cov = (jac.transpose() * &jac).try_inverse().unwrap() * s2;
    for i in 0..6 {
        for j in 0..6 {
            let tol = 1e-5 * (cov[(i, i)] * cov[(j, j)]).sqrt();
            assert!(
                (rel.covariance.matrix[(i, j)] - cov[(i, j)]).abs() <= tol,
                "({i},{j}): {} vs {}",
                rel.covariance.matrix[(i, j)],
                cov[(i, j)]
            );
        }
    }
    let ct = cov.fixed_view::<3, 3>(0, 0).into_owned();
    let lam = ct.symmetric_eigen().eigenvalues.max();
    let tb = (3.0 * f_critical(0.01, 3.0, (n - 6) as f64).unwrap() * lam).sqrt();
    assert!((rel.covariance.bounds.translation_bound - tb).abs() < 1e-5 * tb);
}

#[test]
fn bad_requests_are_errors() {
    let problem = Problem::new(
        plane_model(),
        &[
            Measurement::new(Vector3::new(0.0, 0.0, 0.0), "p"),
            Measurement::new(Vector3::new(1.0, 0.0, 0.0), "p"),
            Measurement::new(Vector3::new(0.0, 1.0, 0.0), "p"),
        ],
    )
    .unwrap();
    let g0 = problem.symmetry().clone();
    for c in [0.0, 1.0, -0.5, f64::NAN, 1.5] {
        assert!(reliability(&problem, &SE3::identity(), &g0, c).is_err());
    }
    // Three points, three motions: no degrees of freedom left.
    let e = reliability(&problem, &SE3::identity(), &g0, 0.99).unwrap_err();
    assert!(e.to_string().contains("degrees of freedom"));
}
