//! Acceptance: for every surface type the foot point is optimal — the residual q − x is
//! orthogonal to ψ_u and ψ_v within 1e-10 of the part size at interior feet, and no point of an
//! independent dense search (a 120 × 120 grid of the parameter box, its best cells refined by a
//! derivative-free pattern search) is nearer by more than 1e-9 mm. Queries range from on the
//! surface to 10× the part size away, and include points on axes and at centers.

mod common;
use common::Rng;
use homing::{HomeSurface, Location, Status};
use lie::{SE3, SO3};
use nalgebra::Vector3;
use surfaces::analytic::*;
use surfaces::nurbs::{interpolate_grid, NurbsCurve, NurbsSurface};
use surfaces::swept::{Extrusion, Revolution};
use surfaces::{AnySurface, Face, Interval};

fn placed(rng: &mut Rng) -> SE3<f64> {
    SE3::from_parts(
        SO3::exp(&(rng.unit_vector() * rng.range(0.0, 3.0))),
        rng.unit_vector() * rng.range(0.0, 50.0),
    )
}

fn iv(a: f64, b: f64) -> Interval {
    Interval::new(a, b)
}

/// Test faces: (name, face, special query points in the local frame).
fn faces(rng: &mut Rng) -> Vec<(&'static str, Face, Vec<Vector3<f64>>)> {
    let tau = core::f64::consts::TAU;
    let wavy: Vec<Vec<Vector3<f64>>> = (0..6)
        .map(|i| {
            (0..5)
                .map(|j| {
                    Vector3::new(
                        10.0 * i as f64,
                        10.0 * j as f64,
                        6.0 * ((i as f64) * 0.9).sin() * ((j as f64) * 0.7).cos(),
                    )
                })
                .collect()
        })
        .collect();
    let quarter_cyl = {
        let w = 0.5f64.sqrt();
        let row = |x: f64, y: f64| vec![Vector3::new(x, y, 0.0), Vector3::new(x, y, 30.0)];
        NurbsSurface::new(
            2,
            1,
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            vec![0.0, 0.0, 1.0, 1.0],
            vec![row(10.0, 0.0), row(10.0, 10.0), row(0.0, 10.0)],
            Some(vec![vec![1.0, 1.0], vec![w, w], vec![1.0, 1.0]]),
        )
        .unwrap()
    };
    let curve = NurbsCurve::clamped_uniform(
        3,
        vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(10.0, 8.0, 0.0),
            Vector3::new(20.0, -6.0, 0.0),
            Vector3::new(30.0, 5.0, 0.0),
            Vector3::new(40.0, 0.0, 0.0),
        ],
    )
    .unwrap();
    let profile = NurbsCurve::clamped_uniform(
        3,
        vec![
            Vector3::new(5.0, 0.0, 0.0),
            Vector3::new(12.0, 0.0, 5.0),
            Vector3::new(6.0, 0.0, 12.0),
            Vector3::new(9.0, 0.0, 20.0),
        ],
    )
    .unwrap();
    let mk = |s: AnySurface, rng: &mut Rng| Face::new("f", s, placed(rng));
    vec![
        (
            "plane",
            mk(AnySurface::Plane(Plane), rng)
                .trimmed(iv(-10.0, 10.0), iv(-5.0, 15.0))
                .unwrap(),
            vec![Vector3::zeros()],
        ),
        (
            "sphere",
            mk(AnySurface::Sphere(Sphere::new(10.0).unwrap()), rng),
            vec![Vector3::zeros(), Vector3::new(0.0, 0.0, 5.0)],
        ),
        (
            "sphere patch",
            mk(AnySurface::Sphere(Sphere::new(10.0).unwrap()), rng)
                .trimmed(iv(0.0, 2.0), iv(-0.5, 0.8))
                .unwrap(),
            vec![Vector3::zeros()],
        ),
        (
            "cylinder",
            mk(AnySurface::Cylinder(Cylinder::new(5.0).unwrap()), rng)
                .trimmed(iv(0.0, tau), iv(-10.0, 10.0))
                .unwrap(),
            vec![Vector3::zeros(), Vector3::new(0.0, 0.0, 30.0)],
        ),
        (
            "cylinder patch",
            mk(AnySurface::Cylinder(Cylinder::new(5.0).unwrap()), rng)
                .trimmed(iv(0.5, 2.5), iv(-10.0, 10.0))
                .unwrap(),
            vec![Vector3::zeros()],
        ),
        (
            "cone",
            mk(
                AnySurface::Cone(Cone::new(30f64.to_radians()).unwrap()),
                rng,
            )
            .trimmed(iv(0.0, tau), iv(0.0, 20.0))
            .unwrap(),
            vec![Vector3::new(0.0, 0.0, 8.0), Vector3::new(0.0, 0.0, -4.0)],
        ),
        (
            "torus",
            mk(AnySurface::Torus(Torus::new(10.0, 3.0).unwrap()), rng),
            vec![
                Vector3::zeros(),
                Vector3::new(10.0, 0.0, 0.0),
                Vector3::new(0.0, 0.0, 7.0),
            ],
        ),
        (
            "paraboloid",
            mk(AnySurface::Paraboloid(Paraboloid::new(50.0).unwrap()), rng)
                .trimmed(iv(-20.0, 20.0), iv(-20.0, 20.0))
                .unwrap(),
            vec![Vector3::new(0.0, 0.0, 80.0), Vector3::new(0.0, 0.0, 20.0)],
        ),
        (
            "asphere",
            mk(
                AnySurface::Asphere(EvenAsphere::new(40.0, -0.5, vec![1e-6], 15.0).unwrap()),
                rng,
            ),
            vec![Vector3::new(0.0, 0.0, 30.0)],
        ),
        (
            "helicoid",
            mk(AnySurface::Helicoid(Helicoid::new(2.0).unwrap()), rng)
                .trimmed(iv(-3.0, 3.0), iv(-8.0, 8.0))
                .unwrap(),
            vec![Vector3::new(0.0, 0.0, 1.0)],
        ),
        (
            "extrusion",
            mk(AnySurface::Extrusion(Extrusion::new(curve).unwrap()), rng)
                .trimmed(iv(0.0, 1.0), iv(-5.0, 5.0))
                .unwrap(),
            vec![],
        ),
        (
            "revolution",
            mk(
                AnySurface::Revolution(Revolution::new(profile).unwrap()),
                rng,
            ),
            vec![Vector3::new(0.0, 0.0, 6.0)],
        ),
        (
            "nurbs bicubic",
            Face::new(
                "f",
                AnySurface::Nurbs(interpolate_grid(&wavy, 3, 3).unwrap()),
                placed(rng),
            ),
            vec![],
        ),
        (
            "nurbs quarter cylinder",
            Face::new("f", AnySurface::Nurbs(quarter_cyl), placed(rng)),
            vec![Vector3::new(0.0, 0.0, 15.0)],
        ),
    ]
}

fn dist(face: &Face, u: f64, v: f64, q: &Vector3<f64>) -> f64 {
    (face.point(u, v) - q).norm()
}

/// Independent dense search: grid of the (bounded) box, then a pattern search from the best
/// cells, shrinking the step until it is below 1e-13 of the box.
fn dense_search(face: &Face, q: &Vector3<f64>, ubox: Interval, vbox: Interval) -> f64 {
    let n = 120;
    let mut cells: Vec<(f64, f64, f64)> = Vec::with_capacity((n + 1) * (n + 1));
    for i in 0..=n {
        for j in 0..=n {
            let u = ubox.min + ubox.length() * i as f64 / n as f64;
            let v = vbox.min + vbox.length() * j as f64 / n as f64;
            cells.push((dist(face, u, v, q), u, v));
        }
    }
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = cells[0].0;
    for &(d0, u0, v0) in cells.iter().take(6) {
        let (mut u, mut v, mut d) = (u0, v0, d0);
        let (mut hu, mut hv) = (ubox.length() / n as f64, vbox.length() / n as f64);
        while hu > 1e-13 * ubox.length() || hv > 1e-13 * vbox.length() {
            let mut moved = false;
            for (du, dv) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
            ] {
                let (un, vn) = (ubox.clamp(u + du * hu), vbox.clamp(v + dv * hv));
                let dn = dist(face, un, vn, q);
                if dn < d {
                    (u, v, d, moved) = (un, vn, dn, true);
                }
            }
            if !moved {
                hu *= 0.5;
                hv *= 0.5;
            }
        }
        best = best.min(d);
    }
    best
}

#[test]
fn foot_points_are_optimal_on_every_surface_type() {
    let mut rng = Rng::new(2024);
    for (name, face, special) in faces(&mut rng) {
        let solver = HomeSurface::new(&face);
        let size = face.size().max(10.0);
        let d = face.domain();
        let mut queries: Vec<Vector3<f64>> = special
            .iter()
            .map(|p| face.placement().act_point(p))
            .collect();
        for k in 0..60 {
            // A point of the face pushed off along a random direction by 0 .. 10× the size.
            let u = if d.u.is_bounded() {
                rng.range(d.u.min, d.u.max)
            } else {
                rng.range(-10.0, 10.0)
            };
            let v = if d.v.is_bounded() {
                rng.range(d.v.min, d.v.max)
            } else {
                rng.range(-10.0, 10.0)
            };
            let off = match k % 4 {
                0 => 0.0,
                1 => rng.range(0.0, 0.1) * size,
                2 => rng.range(0.0, 1.0) * size,
                _ => rng.range(1.0, 10.0) * size,
            };
            queries.push(face.point(u, v) + rng.unit_vector() * off);
        }
        for q in &queries {
            let f = solver.foot_point(q, None).unwrap();
            assert!(
                f.point.iter().all(|x| x.is_finite()) && f.normal.iter().all(|x| x.is_finite()),
                "{name}: non-finite foot"
            );
            assert!(
                (f.point - face.point(f.u, f.v)).norm() <= 1e-9 * size,
                "{name}: parameters do not give the point"
            );
            let dq = (q - f.point).norm();
            assert!(
                (f.signed_distance.abs() - dq).abs() <= 1e-12 * size,
                "{name}: signed distance"
            );
            if f.location == Location::Interior && dq > 1e-9 * size {
                let der = face.derivatives(f.u, f.v);
                let r = q - f.point;
                for (t, which) in [(der.du, "u"), (der.dv, "v")] {
                    if t.norm() > 1e-9 {
                        let tang = r.dot(&t) / t.norm();
                        assert!(tang.abs() <= 1e-10 * size, "{name}: residual not orthogonal to ψ_{which}: {tang:e} at q = {q:?}, foot {f:?}");
                    }
                }
            }
            // Dense search over the box (a box around the query in unbounded directions).
            let ql = face.placement().inverse().act_point(q);
            let span = 3.0 * (ql.norm() + size);
            let ub = if d.u.is_bounded() {
                d.u
            } else {
                Interval::new(-span, span)
            };
            let vb = if d.v.is_bounded() {
                d.v
            } else {
                Interval::new(-span, span)
            };
            let dense = dense_search(&face, q, ub, vb);
            assert!(
                f.signed_distance.abs() <= dense + 1e-9,
                "{name}: dense search found {dense} < {} at q = {q:?} (foot {f:?})",
                f.signed_distance.abs()
            );
        }
    }
}

#[test]
fn centers_and_axes_give_valid_non_unique_feet() {
    let face = Face::new(
        "s",
        AnySurface::Sphere(Sphere::new(10.0).unwrap()),
        SE3::identity(),
    );
    let f = HomeSurface::new(&face)
        .foot_point(&Vector3::zeros(), None)
        .unwrap();
    assert_eq!(f.status, Status::NonUnique);
    assert!((f.point.norm() - 10.0).abs() < 1e-12 && (f.signed_distance + 10.0).abs() < 1e-12);
    let face = Face::new(
        "c",
        AnySurface::Cylinder(Cylinder::new(4.0).unwrap()),
        SE3::identity(),
    );
    let f = HomeSurface::new(&face)
        .foot_point(&Vector3::new(0.0, 0.0, 7.0), None)
        .unwrap();
    assert_eq!(f.status, Status::NonUnique);
    assert!((f.point.xy().norm() - 4.0).abs() < 1e-12 && (f.point.z - 7.0).abs() < 1e-12);
    let face = Face::new(
        "p",
        AnySurface::Paraboloid(Paraboloid::new(10.0).unwrap()),
        SE3::identity(),
    );
    let solver = HomeSurface::new(&face);
    // Above the center of curvature of the vertex (z > p): a circle of feet.
    let f = solver
        .foot_point(&Vector3::new(0.0, 0.0, 30.0), None)
        .unwrap();
    assert_eq!(f.status, Status::NonUnique);
    // The distance to the circle: s² = 2p(z − p) = 400, foot (20, 0, 20), distance √(400 + 100).
    assert!(
        (f.signed_distance.abs() - 500f64.sqrt()).abs() < 1e-12,
        "{f:?}"
    );
    // Below it: the vertex, unique.
    let f = solver
        .foot_point(&Vector3::new(0.0, 0.0, 5.0), None)
        .unwrap();
    assert_eq!(f.status, Status::Unique);
    assert!(f.point.norm() < 1e-15);
    assert!(solver
        .foot_point(&Vector3::new(f64::NAN, 0.0, 0.0), None)
        .is_err());
}
