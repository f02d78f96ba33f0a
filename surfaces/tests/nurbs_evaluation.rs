//! NURBS evaluation against independent references: the Cox-de Boor recursion written here
//! separately (values and the derivative recursion N' = p/(u_{i+p} − u_i) N_{i,p−1} − …), the
//! worked examples of The NURBS Book (Ex. 2.3, 2.4), central differences for the rational
//! derivatives, and exact conics (quarter circle, quarter cylinder, sphere octant).

use nalgebra::Vector3;
use surfaces::nurbs::{
    basis_functions_with_derivatives, find_span, interpolate_curve, interpolate_grid, BasisRow,
    NurbsCurve, NurbsSurface, MAX_DEGREE,
};
use surfaces::Surface;

/// N_{i,p}(u) by the Cox-de Boor recursion (0/0 = 0), with the right end included.
fn cox_de_boor(i: usize, p: usize, u: f64, k: &[f64]) -> f64 {
    if p == 0 {
        let last = k[k.len() - 1];
        let inside =
            (k[i] <= u && u < k[i + 1]) || (u == last && k[i] < k[i + 1] && k[i + 1] == last);
        return if inside { 1.0 } else { 0.0 };
    }
    let mut out = 0.0;
    if k[i + p] > k[i] {
        out += (u - k[i]) / (k[i + p] - k[i]) * cox_de_boor(i, p - 1, u, k);
    }
    if k[i + p + 1] > k[i + 1] {
        out += (k[i + p + 1] - u) / (k[i + p + 1] - k[i + 1]) * cox_de_boor(i + 1, p - 1, u, k);
    }
    out
}

/// d^order/du^order N_{i,p}(u) by the derivative recursion.
fn cox_de_boor_derivative(i: usize, p: usize, order: usize, u: f64, k: &[f64]) -> f64 {
    if order == 0 {
        return cox_de_boor(i, p, u, k);
    }
    if p == 0 {
        return 0.0;
    }
    let mut out = 0.0;
    if k[i + p] > k[i] {
        out += p as f64 / (k[i + p] - k[i]) * cox_de_boor_derivative(i, p - 1, order - 1, u, k);
    }
    if k[i + p + 1] > k[i + 1] {
        out -= p as f64 / (k[i + p + 1] - k[i + 1])
            * cox_de_boor_derivative(i + 1, p - 1, order - 1, u, k);
    }
    out
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn nurbs_book_examples_2_3_and_2_4() {
    // U = {0,0,0,1,2,3,4,4,5,5,5}, p = 2, u = 5/2: span 4, N_{2,2} = 1/8, N_{3,2} = 6/8,
    // N_{4,2} = 1/8; derivatives −1/2, 0, 1/2.
    let k = [0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 5.0, 5.0, 5.0];
    let span = find_span(8, 2, 2.5, &k);
    assert_eq!(span, 4);
    let mut n: [BasisRow; 2] = [[0.0; MAX_DEGREE + 1]; 2];
    basis_functions_with_derivatives(span, 2.5, 2, &k, &mut n);
    let expect = [0.125, 0.75, 0.125];
    let dexpect = [-0.5, 0.0, 0.5];
    for j in 0..3 {
        assert!((n[0][j] - expect[j]).abs() < 1e-15);
        assert!((n[1][j] - dexpect[j]).abs() < 1e-15);
    }
}

#[test]
fn basis_functions_match_cox_de_boor_for_random_knots() {
    let mut rng = Lcg(17);
    for p in 1..=6usize {
        for _ in 0..20 {
            let n_ctrl = p + 1 + (rng.next() * 6.0) as usize;
            let mut interior: Vec<f64> = (0..n_ctrl - p - 1)
                .map(|_| (rng.next() * 10.0).round() / 2.0)
                .collect();
            interior.sort_by(f64::total_cmp);
            // Keep interior multiplicities ≤ p so every span is valid.
            let mut knots = vec![0.0; p + 1];
            knots.extend(interior.iter().map(|x| x.clamp(0.01, 4.99)));
            knots.extend(vec![5.0; p + 1]);
            if surfaces::nurbs::validate_knots(&knots, n_ctrl, p).is_err() {
                continue;
            }
            for _ in 0..30 {
                let u = if rng.next() < 0.1 {
                    5.0
                } else {
                    rng.next() * 5.0
                };
                let span = find_span(n_ctrl, p, u, &knots);
                let mut ders: [BasisRow; 3] = [[0.0; MAX_DEGREE + 1]; 3];
                basis_functions_with_derivatives(span, u, p, &knots, &mut ders);
                for i in 0..n_ctrl {
                    let local = i as isize - (span as isize - p as isize);
                    for order in 0..=2usize {
                        let ours = if (0..=p as isize).contains(&local) {
                            ders[order][local as usize]
                        } else {
                            0.0
                        };
                        let reference = cox_de_boor_derivative(i, p, order, u, &knots);
                        // At a knot the left and right derivatives of order ≥ 1 may differ; both
                        // codes take the right-hand side except at the last knot.
                        assert!((ours - reference).abs() <= 1e-10 * (1.0 + reference.abs()), "p = {p}, i = {i}, order {order}, u = {u}, knots {knots:?}: {ours} vs {reference}");
                    }
                }
            }
        }
    }
}

#[test]
fn surface_matches_the_definition_and_central_differences() {
    let mut rng = Lcg(3);
    let grid: Vec<Vec<Vector3<f64>>> = (0..6)
        .map(|i| {
            (0..5)
                .map(|j| Vector3::new(i as f64 * 10.0, j as f64 * 8.0, rng.next() * 10.0))
                .collect()
        })
        .collect();
    let weights: Vec<Vec<f64>> = (0..6)
        .map(|_| (0..5).map(|_| 0.5 + rng.next() * 2.0).collect())
        .collect();
    let ku = vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.6, 1.0, 1.0, 1.0, 1.0];
    let kv = vec![0.0, 0.0, 0.0, 0.4, 0.7, 1.0, 1.0, 1.0];
    let s = NurbsSurface::new(
        3,
        2,
        ku.clone(),
        kv.clone(),
        grid.clone(),
        Some(weights.clone()),
    )
    .unwrap();
    let by_definition = |u: f64, v: f64| {
        let mut num = Vector3::zeros();
        let mut den = 0.0;
        for i in 0..6 {
            for j in 0..5 {
                let b = cox_de_boor(i, 3, u, &ku) * cox_de_boor(j, 2, v, &kv) * weights[i][j];
                num += grid[i][j] * b;
                den += b;
            }
        }
        num / den
    };
    for _ in 0..200 {
        let (u, v) = (rng.next(), rng.next());
        let d = s.derivatives(u, v);
        assert!((d.point - by_definition(u, v)).norm() <= 1e-12 * 50.0);
        let h = 1e-5;
        let fd = |du: f64, dv: f64| s.point(u + du, v + dv);
        if u > 2.0 * h
            && u < 1.0 - 2.0 * h
            && v > 2.0 * h
            && v < 1.0 - 2.0 * h
            && [0.3, 0.6].iter().all(|k| (u - k).abs() > 2.0 * h)
            && [0.4, 0.7].iter().all(|k| (v - k).abs() > 2.0 * h)
        {
            let su = (fd(h, 0.0) - fd(-h, 0.0)) / (2.0 * h);
            let sv = (fd(0.0, h) - fd(0.0, -h)) / (2.0 * h);
            let suu = (fd(h, 0.0) - 2.0 * d.point + fd(-h, 0.0)) / (h * h);
            let svv = (fd(0.0, h) - 2.0 * d.point + fd(0.0, -h)) / (h * h);
            let suv = (fd(h, h) - fd(h, -h) - fd(-h, h) + fd(-h, -h)) / (4.0 * h * h);
            let scale = 100.0;
            assert!((su - d.du).norm() <= 1e-6 * scale);
            assert!((sv - d.dv).norm() <= 1e-6 * scale);
            assert!((suu - d.duu).norm() <= 1e-3 * scale);
            assert!((svv - d.dvv).norm() <= 1e-3 * scale);
            assert!((suv - d.duv).norm() <= 1e-3 * scale);
        }
    }
}

#[test]
fn rational_quadratics_are_exact_circles_cylinders_and_spheres() {
    let w = 0.5f64.sqrt();
    // Quarter circle of radius 7.
    let c = NurbsCurve::new(
        2,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vec![
            Vector3::new(7.0, 0.0, 0.0),
            Vector3::new(7.0, 7.0, 0.0),
            Vector3::new(0.0, 7.0, 0.0),
        ],
        Some(vec![1.0, w, 1.0]),
    )
    .unwrap();
    for k in 0..=1000 {
        let p = c.eval(k as f64 / 1000.0);
        assert!((p.point.norm() - 7.0).abs() <= 1e-12);
        // The tangent is perpendicular to the radius.
        assert!(p.point.dot(&p.d1).abs() <= 1e-11 * p.d1.norm() * 7.0);
    }
    // Quarter cylinder: the circle extruded along z.
    let row = |x: f64, y: f64| vec![Vector3::new(x, y, 0.0), Vector3::new(x, y, 30.0)];
    let cyl = NurbsSurface::new(
        2,
        1,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vec![0.0, 0.0, 1.0, 1.0],
        vec![row(7.0, 0.0), row(7.0, 7.0), row(0.0, 7.0)],
        Some(vec![vec![1.0, 1.0], vec![w, w], vec![1.0, 1.0]]),
    )
    .unwrap();
    // Sphere octant of radius 5: the quarter meridian revolved by a quarter turn; control
    // points are products of the two quarter circles, weights the products of their weights.
    let meridian = [(5.0, 0.0), (5.0, 5.0), (0.0, 5.0)]; // (r, z)
    let turn = [(1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let mw = [1.0, w, 1.0];
    let pts: Vec<Vec<Vector3<f64>>> = meridian
        .iter()
        .map(|(r, z)| {
            turn.iter()
                .map(|(a, b)| Vector3::new(r * a, r * b, *z))
                .collect()
        })
        .collect();
    let wts: Vec<Vec<f64>> = mw
        .iter()
        .map(|a| mw.iter().map(|b| a * b).collect())
        .collect();
    let k = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
    let sphere = NurbsSurface::new(2, 2, k.clone(), k, pts, Some(wts)).unwrap();
    let mut worst: f64 = 0.0;
    for i in 0..=100 {
        for j in 0..=100 {
            let (u, v) = (i as f64 / 100.0, j as f64 / 100.0);
            let p = cyl.point(u, v);
            assert!((p.xy().norm() - 7.0).abs() <= 1e-12 && p.z >= -1e-12 && p.z <= 30.0 + 1e-12);
            let s = sphere.point(u, v);
            worst = worst.max((s.norm() - 5.0).abs());
        }
    }
    assert!(worst <= 1e-12, "sphere octant error {worst:e}");
}

#[test]
fn interpolation_passes_through_the_data() {
    let pts: Vec<Vector3<f64>> = (0..9)
        .map(|i| {
            let t = i as f64 * 0.7;
            Vector3::new(t * 10.0, (t).sin() * 5.0, (t * 0.3).cos())
        })
        .collect();
    let c = interpolate_curve(&pts, 3).unwrap();
    // The data are hit at their chord-length parameters (computed here independently).
    let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut acc = 0.0;
    for (k, p) in pts.iter().enumerate() {
        if k > 0 {
            acc += (pts[k] - pts[k - 1]).norm();
        }
        assert!((c.eval(acc / total).point - p).norm() < 1e-11, "point {k}");
    }
    assert!(
        (c.eval(0.0).point - pts[0]).norm() < 1e-12 && (c.eval(1.0).point - pts[8]).norm() < 1e-12
    );
    let grid: Vec<Vec<Vector3<f64>>> = (0..5)
        .map(|i| {
            (0..6)
                .map(|j| Vector3::new(i as f64 * 5.0, j as f64 * 4.0, ((i * j) as f64).sin()))
                .collect()
        })
        .collect();
    let s = interpolate_grid(&grid, 3, 3).unwrap();
    for corner in [
        (0.0, 0.0, grid[0][0]),
        (1.0, 1.0, grid[4][5]),
        (0.0, 1.0, grid[0][5]),
        (1.0, 0.0, grid[4][0]),
    ] {
        assert!((s.point(corner.0, corner.1) - corner.2).norm() < 1e-12);
    }
}

#[test]
fn invalid_nurbs_inputs_are_rejected_with_reasons() {
    let pts = vec![
        vec![Vector3::zeros(), Vector3::x()],
        vec![Vector3::y(), Vector3::new(1.0, 1.0, 0.0)],
    ];
    let k = vec![0.0, 0.0, 1.0, 1.0];
    let e = NurbsSurface::new(1, 1, vec![0.0, 1.0, 0.5, 1.0], k.clone(), pts.clone(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("knots_u") && e.contains("decreasing"), "{e}");
    let e = NurbsSurface::new(1, 1, vec![0.0, 0.0, 1.0], k.clone(), pts.clone(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("wrong count") && e.contains("need 4"), "{e}");
    let e = NurbsCurve::new(
        1,
        vec![0.0, 0.0, 0.0, 1.0, 1.0],
        vec![Vector3::zeros(), Vector3::x(), Vector3::y()],
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("multiplicity 3"), "{e}");
    let e = NurbsSurface::new(
        1,
        1,
        k.clone(),
        k.clone(),
        pts.clone(),
        Some(vec![vec![1.0, 0.0], vec![1.0, 1.0]]),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("weights") && e.contains("positive"), "{e}");
    let e = NurbsSurface::new(
        1,
        1,
        k.clone(),
        k,
        vec![vec![Vector3::zeros()], pts[1].clone()],
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("row 1"), "{e}");
}

/// A point of the Bézier curve of `pts` at t by de Casteljau's construction.
fn de_casteljau(pts: &[Vector3<f64>], t: f64) -> Vector3<f64> {
    let mut q = pts.to_vec();
    for k in (1..q.len()).rev() {
        for i in 0..k {
            q[i] = q[i] * (1.0 - t) + q[i + 1] * t;
        }
    }
    q[0]
}

/// Degrees above 9 (CATIA writes degree-11 Bézier edges; OCCT reads up to 25): one span of
/// degree 11, 17 and 25 against de Casteljau's construction, the first derivative against the
/// hodograph's (p times the Bézier curve of the control polygon's differences).
#[test]
fn high_degree_bezier_curves_match_de_casteljau() {
    for p in [11usize, 17, MAX_DEGREE] {
        let pts: Vec<Vector3<f64>> = (0..=p)
            .map(|i| {
                let x = i as f64;
                Vector3::new(x, (0.7 * x).sin() * 10.0, (x * x * 0.01).cos())
            })
            .collect();
        let knots = [vec![0.0; p + 1], vec![1.0; p + 1]].concat();
        let c = NurbsCurve::new(p, knots, pts.clone(), None).unwrap();
        let diffs: Vec<Vector3<f64>> = pts.windows(2).map(|w| (w[1] - w[0]) * p as f64).collect();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let e = c.eval(t);
            let truth = de_casteljau(&pts, t);
            assert!(
                (e.point - truth).norm() < 1e-11 * (1.0 + truth.norm()),
                "p {p} t {t}"
            );
            let d = de_casteljau(&diffs, t);
            assert!(
                (e.d1 - d).norm() < 1e-9 * (1.0 + d.norm()),
                "p {p} t {t}: {} vs {}",
                e.d1,
                d
            );
        }
    }
}
