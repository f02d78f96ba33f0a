//! Box-trimmed planes and cylinder patches: the foot point of a query anywhere (inside the
//! patch's shadow, beyond an edge, beyond a corner, round the back of the cylinder) is the
//! nearest point of the patch, checked against an independent search: a 201 × 201 grid of the
//! parameter box, then golden-section refinement in u and in v about the best grid point (the
//! squared distance separates into a term of u and one of v on both surfaces, so the
//! coordinate search ends at the true minimum).

mod common;
use common::Rng;
use homing::HomeSurface;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::analytic::{Cylinder, Plane};
use surfaces::{AnySurface, Face, Interval};

fn golden(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) {
            b = d
        } else {
            a = c
        }
    }
    0.5 * (a + b)
}

fn brute(face: &Face, q: &Vector3<f64>) -> f64 {
    let d = face.domain();
    let n = 200;
    let at = |i: usize, iv: &Interval| iv.min + iv.length() * i as f64 / n as f64;
    let dist = |u: f64, v: f64| (face.point(u, v) - q).norm();
    let (mut bi, mut bj, mut best) = (0, 0, f64::INFINITY);
    for i in 0..=n {
        for j in 0..=n {
            let x = dist(at(i, &d.u), at(j, &d.v));
            if x < best {
                (bi, bj, best) = (i, j, x);
            }
        }
    }
    let (ua, ub) = (at(bi.saturating_sub(1), &d.u), at((bi + 1).min(n), &d.u));
    let (va, vb) = (at(bj.saturating_sub(1), &d.v), at((bj + 1).min(n), &d.v));
    let (mut u, mut v) = (at(bi, &d.u), at(bj, &d.v));
    for _ in 0..3 {
        u = golden(&|t| dist(t, v), ua, ub);
        v = golden(&|t| dist(u, t), va, vb);
    }
    best.min(dist(u, v))
}

#[test]
fn box_trimmed_planes_and_cylinder_patches_give_the_nearest_patch_point() {
    let mut rng = Rng::new(5);
    let mut checked = 0;
    for case in 0..12 {
        let placement = SE3::exp(&lie::Twist::new(
            rng.unit_vector() * rng.range(0.0, 80.0),
            rng.unit_vector() * rng.range(0.0, 3.0),
        ));
        let face = if case % 2 == 0 {
            let (u0, v0) = (rng.range(-30.0, 10.0), rng.range(-30.0, 10.0));
            Face::new("p", AnySurface::Plane(Plane), placement)
                .trimmed(
                    Interval::new(u0, u0 + rng.range(5.0, 60.0)),
                    Interval::new(v0, v0 + rng.range(5.0, 60.0)),
                )
                .unwrap()
        } else {
            // Arcs from a sliver to most of the circle, anywhere in [0, 2π].
            let len = rng.range(0.2, 6.0);
            let a0 = rng.range(0.0, std::f64::consts::TAU - len);
            let z0 = rng.range(-20.0, 20.0);
            Face::new(
                "c",
                AnySurface::Cylinder(Cylinder::new(rng.range(2.0, 30.0)).unwrap()),
                placement,
            )
            .trimmed(
                Interval::new(a0, a0 + len),
                Interval::new(z0, z0 + rng.range(2.0, 50.0)),
            )
            .unwrap()
        };
        let solver = HomeSurface::new(&face);
        let d = face.domain();
        for _ in 0..60 {
            // A point of the patch's parameter box widened by half its size, lifted off it.
            let (u, v) = (
                rng.range(d.u.min - 0.5 * d.u.length(), d.u.max + 0.5 * d.u.length()),
                rng.range(d.v.min - 0.5 * d.v.length(), d.v.max + 0.5 * d.v.length()),
            );
            let q = face.point(u, v) + rng.unit_vector() * rng.range(0.0, 25.0);
            let f = solver.foot_point(&q, None).unwrap();
            let want = brute(&face, &q);
            let got = f.signed_distance.abs();
            assert!(
                (got - want).abs() <= 1e-9 * (1.0 + want),
                "case {case}: foot at {got}, the patch's nearest point at {want} (q = {q:?}, {f:?})"
            );
            assert!(((f.point - q).norm() - got).abs() < 1e-9, "{f:?}");
            checked += 1;
        }
    }
    assert_eq!(checked, 720);
}
