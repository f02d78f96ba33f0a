//! Foot-point benchmarks (figures in the crate README): analytic closed forms, a bicubic B-spline
//! patch cold (k-d tree seeding) and warm-started, and a batch of 10⁶ points on the bracket.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use homing::{HomeSurface, ModelHoming};
use lie::SE3;
use nalgebra::Vector3;
use std::hint::black_box;
use surfaces::analytic::{Cylinder, Paraboloid, Sphere};
use surfaces::nurbs::interpolate_grid;
use surfaces::{AnySurface, Face, Interval, Model};

fn queries(n: usize, f: impl Fn(f64, f64) -> Vector3<f64>) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.618_033_988_75;
            f(t.fract(), (t * 1.7).fract())
        })
        .collect()
}

fn bench_analytic(c: &mut Criterion) {
    let g = SE3::from_axis_angle(
        &Vector3::new(1.0, 2.0, 3.0),
        0.7,
        Vector3::new(10.0, -5.0, 3.0),
    )
    .unwrap();
    let cases = vec![
        (
            "plane",
            Face::new("f", AnySurface::Plane(surfaces::analytic::Plane), g)
                .trimmed(Interval::new(-50.0, 50.0), Interval::new(-50.0, 50.0))
                .unwrap(),
        ),
        (
            "sphere",
            Face::new("f", AnySurface::Sphere(Sphere::new(20.0).unwrap()), g),
        ),
        (
            "cylinder",
            Face::new("f", AnySurface::Cylinder(Cylinder::new(8.0).unwrap()), g),
        ),
        (
            "paraboloid",
            Face::new(
                "f",
                AnySurface::Paraboloid(Paraboloid::new(1000.0).unwrap()),
                g,
            ),
        ),
    ];
    let mut grp = c.benchmark_group("analytic_foot_point");
    for (name, face) in cases {
        let solver = HomeSurface::new(&face);
        let qs = queries(1024, |a, b| {
            g.act_point(&Vector3::new(
                60.0 * a - 30.0,
                60.0 * b - 30.0,
                25.0 * a * b,
            ))
        });
        let mut i = 0;
        grp.bench_function(name, |bch| {
            bch.iter(|| {
                i = (i + 1) & 1023;
                solver.foot_point(black_box(&qs[i]), None).unwrap()
            })
        });
    }
    grp.finish();
}

fn bicubic() -> Face {
    let grid: Vec<Vec<Vector3<f64>>> = (0..8)
        .map(|i| {
            (0..8)
                .map(|j| {
                    let (x, y) = (10.0 * i as f64, 10.0 * j as f64);
                    Vector3::new(x, y, 6.0 * (x / 20.0).sin() * (y / 25.0).cos())
                })
                .collect()
        })
        .collect();
    Face::new(
        "nurbs",
        AnySurface::Nurbs(interpolate_grid(&grid, 3, 3).unwrap()),
        SE3::identity(),
    )
}

fn bench_nurbs(c: &mut Criterion) {
    let face = bicubic();
    let solver = HomeSurface::new(&face);
    let d = face.domain();
    let params: Vec<(f64, f64)> = queries(1024, |a, b| Vector3::new(a, b, 0.0))
        .iter()
        .map(|p| (d.u.min + p.x * d.u.length(), d.v.min + p.y * d.v.length()))
        .collect();
    let qs: Vec<Vector3<f64>> = params
        .iter()
        .enumerate()
        .map(|(k, (u, v))| {
            let dd = face.derivatives(*u, *v);
            dd.point + dd.du.cross(&dd.dv).normalize() * (((k % 7) as f64) - 3.0)
        })
        .collect();
    // Warm starts as localization gives them: the previous iteration's parameters, a small
    // distance away from the answer.
    let warm: Vec<(f64, f64)> = params.iter().map(|(u, v)| (u + 2e-3, v - 2e-3)).collect();
    let mut grp = c.benchmark_group("bicubic_nurbs_foot_point");
    let mut k = 0;
    grp.bench_function("derivatives (one evaluation)", |bch| {
        bch.iter(|| {
            k = (k + 1) & 1023;
            surfaces::Surface::derivatives(
                face.surface(),
                black_box(params[k].0),
                black_box(params[k].1),
            )
        })
    });
    let mut i = 0;
    grp.bench_function("cold", |bch| {
        bch.iter(|| {
            i = (i + 1) & 1023;
            solver.foot_point(black_box(&qs[i]), None).unwrap()
        })
    });
    grp.bench_function("warm", |bch| {
        bch.iter(|| {
            i = (i + 1) & 1023;
            solver.foot_point(black_box(&qs[i]), Some(warm[i])).unwrap()
        })
    });
    grp.finish();
}

fn bench_batch(c: &mut Criterion) {
    let model = Model::catalog("bracket").unwrap();
    let homing = ModelHoming::new(&model);
    let mut serial = ModelHoming::new(&model);
    serial.parallel_work = usize::MAX;
    let n = 1_000_000;
    let nf = model.faces().len();
    let faces: Vec<usize> = (0..n).map(|i| i % nf).collect();
    let points: Vec<Vector3<f64>> = faces
        .iter()
        .enumerate()
        .map(|(k, &f)| {
            let face = &model.faces()[f];
            let d = face.domain();
            let t = k as f64 * 0.618_033_988_75;
            face.point(
                d.u.min + t.fract() * d.u.length(),
                d.v.min + (t * 1.7).fract() * d.v.length(),
            ) + Vector3::new(0.01, -0.02, 0.015)
        })
        .collect();
    let mut grp = c.benchmark_group("batch_1e6_bracket");
    grp.throughput(Throughput::Elements(n as u64));
    grp.sample_size(10);
    grp.bench_function("foot_points (2 threads)", |bch| {
        bch.iter(|| {
            homing
                .foot_points(black_box(&points), &faces, &[])
                .unwrap()
                .len()
        })
    });
    grp.bench_function("foot_points (1 thread)", |bch| {
        bch.iter(|| {
            serial
                .foot_points(black_box(&points), &faces, &[])
                .unwrap()
                .len()
        })
    });
    grp.finish();
}

/// STEP: importing the largest corpus part (parse + B-rep + loops + areas), and foot points on
/// its bounded top face (a plane with the bore's chamfer cut out of it): interior, beyond an
/// outer edge, and inside the hole.
/// Benchmarks the import (parse and B-rep) of the corpus part `name` and returns its model.
fn bench_import(c: &mut Criterion, name: &str, what: &str) -> surfaces::Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../surfaces/tests/step/{name}.step"));
    let text = std::fs::read_to_string(path).unwrap();
    let options = surfaces::step::ImportOptions::default();
    c.bench_function(&format!("step import {name} ({what})"), |b| {
        b.iter(|| {
            let x = surfaces::step::parse(black_box(&text)).unwrap();
            surfaces::step::import(&x, "part", &options).unwrap()
        })
    });
    surfaces::step::import(&surfaces::step::parse(&text).unwrap(), "part", &options)
        .unwrap()
        .model
}

fn bench_step(c: &mut Criterion) {
    let m = bench_import(c, "block-blends", "12 faces");
    let top = m
        .faces()
        .iter()
        .find(|f| {
            matches!(f.surface(), AnySurface::Plane(_))
                && f.outward_normal(0.0, 0.0).is_some_and(|n| n.z > 0.9)
                && f.boundary().is_some_and(|b| b.loops.len() == 2)
        })
        .expect("the top face");
    let solver = HomeSurface::new(top);
    for (what, q) in [
        ("interior", Vector3::new(10.0, 10.0, 21.0)),
        ("beyond an edge", Vector3::new(-3.0, 20.0, 21.0)),
        ("inside the hole", Vector3::new(30.5, 20.5, 21.0)),
    ] {
        c.bench_function(&format!("bounded plane (2 loops), {what}"), |b| {
            b.iter(|| solver.foot_point(black_box(&q), None).unwrap())
        });
    }
    // A B-spline face trimmed inside its box (the drilled freeform part's top: an outer loop
    // through the box, a hole; B-spline intersection edges).
    let m = bench_import(c, "freeform-holed", "9 faces, trimmed B-splines");
    let top = m
        .faces()
        .iter()
        .filter(|f| matches!(f.surface(), AnySurface::Nurbs(_)))
        .max_by(|a, b| {
            let z = |f: &surfaces::Face| f.point(0.5, 0.5).z;
            z(a).total_cmp(&z(b))
        })
        .expect("the top face");
    let solver = HomeSurface::new(top);
    for (what, q) in [
        ("interior", Vector3::new(15.0, 10.0, 24.0)),
        ("beyond an edge", Vector3::new(55.0, 35.0, 24.0)),
        ("inside the hole", Vector3::new(30.5, 20.5, 24.0)),
    ] {
        c.bench_function(&format!("trimmed B-spline (2 loops), {what}"), |b| {
            b.iter(|| solver.foot_point(black_box(&q), None).unwrap())
        });
    }
}

criterion_group!(
    benches,
    bench_analytic,
    bench_nurbs,
    bench_batch,
    bench_step
);
criterion_main!(benches);
