//! Benchmarks of the group operations next to nalgebra's `Isometry3`.
//! (ratios in the crate README): compose, inverse, action on 10⁶ points, exp and log.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lie::{Twist, SE3, SO3};
use nalgebra::{Isometry3, Point3, Rotation3, UnitQuaternion, Vector3};
use std::hint::black_box;

fn poses() -> (SE3<f64>, SE3<f64>) {
    let a = SE3::from_axis_angle(
        &Vector3::new(1.0, 2.0, 3.0),
        0.7,
        Vector3::new(10.0, -4.0, 2.0),
    )
    .unwrap();
    let b = SE3::from_axis_angle(
        &Vector3::new(-2.0, 0.5, 1.0),
        2.1,
        Vector3::new(-3.0, 8.0, 1.0),
    )
    .unwrap();
    (a, b)
}

fn bench_compose_inverse(c: &mut Criterion) {
    let (a, b) = poses();
    let (ia, ib): (Isometry3<f64>, Isometry3<f64>) = (a.into(), b.into());
    let mut g = c.benchmark_group("compose");
    g.bench_function("lie::SE3", |bch| bch.iter(|| black_box(a) * black_box(b)));
    g.bench_function("nalgebra::Isometry3", |bch| {
        bch.iter(|| black_box(ia) * black_box(ib))
    });
    g.finish();
    let mut g = c.benchmark_group("inverse");
    g.bench_function("lie::SE3", |bch| bch.iter(|| black_box(a).inverse()));
    g.bench_function("nalgebra::Isometry3", |bch| {
        bch.iter(|| black_box(ia).inverse())
    });
    g.finish();
}

fn bench_points(c: &mut Criterion) {
    let (a, _) = poses();
    let ia: Isometry3<f64> = a.into();
    let n = 1_000_000;
    let xs: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-3;
            Vector3::new(t.sin() * 50.0, t.cos() * 30.0, t * 0.01)
        })
        .collect();
    let ps: Vec<Point3<f64>> = xs.iter().map(|x| Point3::from(*x)).collect();
    let mut out_v: Vec<Vector3<f64>> = Vec::with_capacity(n);
    let mut out_p: Vec<Point3<f64>> = Vec::with_capacity(n);
    let mut g = c.benchmark_group("act_1e6_points");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    g.bench_function("lie::SE3", |bch| {
        bch.iter(|| {
            black_box(&a).act_points_into(black_box(&xs), &mut out_v);
            black_box(out_v.len())
        })
    });
    g.bench_function("nalgebra::Isometry3", |bch| {
        bch.iter(|| {
            out_p.clear();
            let iso = black_box(&ia);
            out_p.extend(black_box(&ps).iter().map(|p| iso * p));
            black_box(out_p.len())
        })
    });
    g.finish();
}

fn bench_exp_log(c: &mut Criterion) {
    let w = Vector3::new(0.3, -0.5, 0.8);
    let xi = Twist::new(Vector3::new(1.0, 2.0, 3.0), w);
    let r = SO3::exp(&w);
    let g = SE3::exp(&xi);
    let q = UnitQuaternion::from_scaled_axis(w);
    let rot = Rotation3::from_scaled_axis(w);
    let mut grp = c.benchmark_group("exp");
    grp.bench_function("lie::SO3::exp", |b| b.iter(|| SO3::exp(black_box(&w))));
    grp.bench_function("nalgebra::Rotation3::from_scaled_axis", |b| {
        b.iter(|| Rotation3::from_scaled_axis(black_box(w)))
    });
    grp.bench_function("nalgebra::UnitQuaternion::from_scaled_axis", |b| {
        b.iter(|| UnitQuaternion::from_scaled_axis(black_box(w)))
    });
    grp.bench_function("lie::SE3::exp", |b| b.iter(|| SE3::exp(black_box(&xi))));
    grp.finish();
    let mut grp = c.benchmark_group("log");
    grp.bench_function("lie::SO3::log", |b| b.iter(|| black_box(&r).log()));
    grp.bench_function("nalgebra::Rotation3::scaled_axis", |b| {
        b.iter(|| black_box(&rot).scaled_axis())
    });
    grp.bench_function("nalgebra::UnitQuaternion::scaled_axis", |b| {
        b.iter(|| black_box(&q).scaled_axis())
    });
    grp.bench_function("lie::SE3::log", |b| b.iter(|| black_box(&g).log()));
    grp.finish();
}

criterion_group!(benches, bench_compose_inverse, bench_points, bench_exp_log);
criterion_main!(benches);
