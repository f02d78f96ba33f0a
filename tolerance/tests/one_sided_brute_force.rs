//! Maximum inscribed and minimum circumscribed circles and spheres against brute force on
//! random point sets (not constructed ones): points near a circle or sphere with radial noise
//! of ±5 %, far from the origin. (Measured once with 1000 rings and 200 shells: all agree.)
//!
//! - Minimum circumscribed: the smallest of the circles (spheres) through 2 or 3 (2, 3 or 4)
//!   of the points that holds every point — the minimum enclosing ball is determined by at most
//!   d + 1 points on its boundary, so the search is exhaustive.
//! - Maximum inscribed: the largest of the circles (spheres) through 3 (4) of the points that
//!   holds no point inside, its center inside the points' convex hull (2-D: the hull by the
//!   monotone chain; 3-D: inside some tetrahedron of the points, Carathéodory). A largest empty
//!   circle with its center inside the hull touches at least three points (with two, the
//!   center could move along their bisector away from both and grow), so the search is
//!   exhaustive.

use lie::random::Rng;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use tolerance::elements::{fit, Element, ElementKind, FitMethod};

/// The circle through three points in the plane (center, radius), if they are not collinear.
fn circumcircle(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> Option<(Vector2<f64>, f64)> {
    // |x − a|² = |x − b|² = |x − c|²: 2(b − a)·x = |b|² − |a|², likewise for c.
    let m = Matrix2::from_rows(&[(b - a).transpose() * 2.0, (c - a).transpose() * 2.0]);
    let rhs = Vector2::new(
        b.norm_squared() - a.norm_squared(),
        c.norm_squared() - a.norm_squared(),
    );
    let x = m.lu().solve(&rhs)?;
    Some((x, (x - a).norm()))
}

/// The sphere through four points (center, radius), if they are not coplanar.
fn circumsphere(p: [Vector3<f64>; 4]) -> Option<(Vector3<f64>, f64)> {
    let rows: Vec<_> = (1..4).map(|i| ((p[i] - p[0]) * 2.0).transpose()).collect();
    let m = Matrix3::from_rows(&rows);
    let rhs = Vector3::from_fn(|i, _| p[i + 1].norm_squared() - p[0].norm_squared());
    let x = m.lu().solve(&rhs)?;
    Some((x, (x - p[0]).norm()))
}

/// The smallest sphere through three points (its center in their plane), if not collinear.
fn sphere_through_three(
    a: Vector3<f64>,
    b: Vector3<f64>,
    c: Vector3<f64>,
) -> Option<(Vector3<f64>, f64)> {
    let (u, v) = (b - a, c - a);
    let n = u.cross(&v);
    if n.norm_squared() < 1e-20 * u.norm_squared() * v.norm_squared() {
        return None;
    }
    // The circumcenter of a triangle: a + (|u|² v × n + |v|² n × u) / (2|n|²).
    let x = a
        + (v.cross(&n) * u.norm_squared() + n.cross(&u) * v.norm_squared())
            / (2.0 * n.norm_squared());
    Some((x, (x - a).norm()))
}

/// Whether c lies inside the convex hull of the points (2-D), by the monotone chain hull.
fn inside_hull_2d(p: &[Vector2<f64>], c: &Vector2<f64>) -> bool {
    let mut pts = p.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a - o).x * (b - o).y - (a - o).y * (b - o).x
    };
    let mut hull: Vec<Vector2<f64>> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vector2<f64>>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for q in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    // Counter-clockwise: c is inside when it is left of every edge.
    (0..hull.len()).all(|i| cross(&hull[i], &hull[(i + 1) % hull.len()], c) > 0.0)
}

/// Whether c lies inside some tetrahedron of the points (so inside their convex hull).
fn inside_hull_3d(p: &[Vector3<f64>], c: &Vector3<f64>) -> bool {
    let n = p.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                for l in k + 1..n {
                    let m = Matrix3::from_columns(&[p[j] - p[i], p[k] - p[i], p[l] - p[i]]);
                    if let Some(w) = m.lu().solve(&(c - p[i])) {
                        if w.iter().all(|x| *x > 0.0) && w.sum() < 1.0 {
                            return true;
                        }
                    }
                }
            }
        }
    }
    false
}

fn ring(rng: &mut Rng, m: usize) -> (Vec<Vector3<f64>>, f64) {
    let c = Vector2::new(rng.range(-1000.0, 1000.0), rng.range(-1000.0, 1000.0));
    let r = rng.range(5.0, 50.0);
    let pts = (0..m)
        .map(|_| {
            let w = rng.range(0.0, core::f64::consts::TAU);
            let rho = r * (1.0 + rng.range(-0.05, 0.05));
            Vector3::new(c.x + rho * w.cos(), c.y + rho * w.sin(), 0.0)
        })
        .collect();
    (pts, r)
}

fn shell(rng: &mut Rng, m: usize) -> (Vec<Vector3<f64>>, f64) {
    let c = Vector3::new(
        rng.range(-1000.0, 1000.0),
        rng.range(-1000.0, 1000.0),
        rng.range(-1000.0, 1000.0),
    );
    let r = rng.range(5.0, 50.0);
    let pts = (0..m)
        .map(|_| c + rng.unit_vector() * (r * (1.0 + rng.range(-0.05, 0.05))))
        .collect();
    (pts, r)
}

fn radius(e: &Element) -> f64 {
    match e {
        Element::Circle { radius, .. } | Element::Sphere { radius, .. } => *radius,
        other => panic!("{other:?}"),
    }
}

/// (circumscribed, inscribed) radii by brute force over a ring in the plane z = 0.
fn brute_force_circles(pts: &[Vector3<f64>]) -> (f64, f64) {
    let p: Vec<Vector2<f64>> = pts.iter().map(|x| x.xy()).collect();
    let n = p.len();
    let centroid = p.iter().sum::<Vector2<f64>>() / n as f64;
    let mean = p.iter().map(|x| (x - centroid).norm()).sum::<f64>() / n as f64;
    let tol = 1e-9 * mean;
    let holds_all = |c: &Vector2<f64>, r: f64| p.iter().all(|x| (x - c).norm() <= r + tol);
    let holds_none = |c: &Vector2<f64>, r: f64| p.iter().all(|x| (x - c).norm() >= r - tol);
    let (mut outer, mut inner) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        for j in i + 1..n {
            let (c, r) = ((p[i] + p[j]) / 2.0, (p[i] - p[j]).norm() / 2.0);
            if r < outer && holds_all(&c, r) {
                outer = r;
            }
            for k in j + 1..n {
                let Some((c, r)) = circumcircle(p[i], p[j], p[k]) else {
                    continue;
                };
                if r < outer && holds_all(&c, r) {
                    outer = r;
                }
                if r > inner && holds_none(&c, r) && inside_hull_2d(&p, &c) {
                    inner = r;
                }
            }
        }
    }
    (outer, inner)
}

/// (circumscribed, inscribed) radii by brute force over a shell.
fn brute_force_spheres(p: &[Vector3<f64>]) -> (f64, f64) {
    let n = p.len();
    let centroid = p.iter().sum::<Vector3<f64>>() / n as f64;
    let mean = p.iter().map(|x| (x - centroid).norm()).sum::<f64>() / n as f64;
    let tol = 1e-9 * mean;
    let holds_all = |c: &Vector3<f64>, r: f64| p.iter().all(|x| (x - c).norm() <= r + tol);
    let holds_none = |c: &Vector3<f64>, r: f64| p.iter().all(|x| (x - c).norm() >= r - tol);
    let (mut outer, mut inner) = (f64::INFINITY, 0.0f64);
    for i in 0..n {
        for j in i + 1..n {
            let (c, r) = ((p[i] + p[j]) / 2.0, (p[i] - p[j]).norm() / 2.0);
            if r < outer && holds_all(&c, r) {
                outer = r;
            }
            for k in j + 1..n {
                if let Some((c, r)) = sphere_through_three(p[i], p[j], p[k]) {
                    if r < outer && holds_all(&c, r) {
                        outer = r;
                    }
                }
                for l in k + 1..n {
                    let Some((c, r)) = circumsphere([p[i], p[j], p[k], p[l]]) else {
                        continue;
                    };
                    if r < outer && holds_all(&c, r) {
                        outer = r;
                    }
                    if r > inner && holds_none(&c, r) && inside_hull_3d(p, &c) {
                        inner = r;
                    }
                }
            }
        }
    }
    (outer, inner)
}

#[test]
fn circles_match_brute_force() {
    let mut rng = Rng::new(0x5eed_c1c1e);
    let mut worst = 0.0f64;
    for case in 0..300 {
        let (pts, r) = ring(&mut rng, 24);
        let (outer, inner) = brute_force_circles(&pts);
        let fn_ = fit(ElementKind::Circle2, &pts, FitMethod::Circumscribed).unwrap();
        let gn = radius(&fn_.element);
        let fx = fit(ElementKind::Circle2, &pts, FitMethod::Inscribed).unwrap();
        let gx = radius(&fx.element);
        assert!(
            fn_.status.is_converged() && fx.status.is_converged(),
            "case {case}: circumscribed {}, inscribed {}",
            fn_.status.reason(),
            fx.status.reason()
        );
        let (e1, e2) = ((gn - outer).abs() / r, (gx - inner).abs() / r);
        worst = worst.max(e1).max(e2);
        assert!(
            e1 < 1e-9 && e2 < 1e-9,
            "case {case}: circumscribed {gn} vs {outer}, inscribed {gx} vs {inner}"
        );
    }
    eprintln!("circles: worst relative radius difference {worst:.1e} over 300 sets");
}

#[test]
fn spheres_match_brute_force() {
    let mut rng = Rng::new(0x5eed_5fe1e);
    let mut worst = 0.0f64;
    for case in 0..60 {
        let (pts, r) = shell(&mut rng, 30);
        let (outer, inner) = brute_force_spheres(&pts);
        let fn_ = fit(ElementKind::Sphere, &pts, FitMethod::Circumscribed).unwrap();
        let fx = fit(ElementKind::Sphere, &pts, FitMethod::Inscribed).unwrap();
        assert!(
            fn_.status.is_converged() && fx.status.is_converged(),
            "case {case}: circumscribed {}, inscribed {}",
            fn_.status.reason(),
            fx.status.reason()
        );
        let (gn, gx) = (radius(&fn_.element), radius(&fx.element));
        let (e1, e2) = ((gn - outer).abs() / r, (gx - inner).abs() / r);
        worst = worst.max(e1).max(e2);
        assert!(
            e1 < 1e-9 && e2 < 1e-9,
            "case {case}: circumscribed {gn} vs {outer}, inscribed {gx} vs {inner}"
        );
    }
    eprintln!("spheres: worst relative radius difference {worst:.1e} over 60 sets");
}
