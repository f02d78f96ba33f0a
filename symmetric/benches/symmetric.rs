//! Benchmarks: SFSL on the paper's Section 4 paraboloid (25 points from 80°) and on a 10⁵-point
//! scan of a cylinder.
use criterion::{criterion_group, criterion_main, Criterion};
use lie::random::Rng;
use lie::{Twist, SE3};
use localize::{Measurement, Problem};
use nalgebra::Vector3;
use std::hint::black_box;
use surfaces::analytic::Cylinder;
use surfaces::{AnySurface, Face, Interval, Model};
use symmetric::paper::{section4_problem, SECTION4_DELTA};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

fn cylinder_scan(n: usize) -> (Problem, SE3<f64>) {
    let face = Face::new(
        "bore",
        AnySurface::Cylinder(Cylinder::new(50.0).unwrap()),
        SE3::identity(),
    )
    .trimmed(Interval::new(0.0, 6.2), Interval::new(-100.0, 100.0))
    .unwrap();
    let model = Model::new("bore", "mm", vec![face]).unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.2, 0.3, Vector3::new(120.0, -40.0, 15.0));
    let mut rng = Rng::new(5);
    let m: Vec<Measurement> = (0..n)
        .map(|_| {
            let x = model.faces()[0].point(rng.range(0.0, 6.2), rng.range(-100.0, 100.0));
            let noise = rng.unit_vector() * (0.002 * rng.normal());
            Measurement::new(truth.act_point(&x) + noise, "bore")
        })
        .collect();
    let problem = Problem::new(model, &m).unwrap();
    let start = truth
        * SE3::exp(&Twist::new(
            Vector3::new(1.5, -1.0, 0.5),
            Vector3::new(0.05, -0.04, 0.02),
        ));
    (problem, start)
}

fn bench(c: &mut Criterion) {
    let problem = section4_problem().unwrap();
    let mut o = SymmetricOptions::default();
    o.local.relative_decrease = SECTION4_DELTA;
    c.bench_function("sfsl paraboloid 25 points from 80 degrees", |b| {
        b.iter(|| {
            symmetric_localize(
                black_box(&problem),
                Algorithm::Sfsl,
                &SE3::identity(),
                &o,
                None,
            )
            .unwrap()
        })
    });
    let (scan, start) = cylinder_scan(100_000);
    let mut g = c.benchmark_group("cylinder scan");
    g.sample_size(10);
    g.bench_function("sfsl 1e5 points", |b| {
        b.iter(|| {
            symmetric_localize(
                black_box(&scan),
                Algorithm::Sfsl,
                &start,
                &SymmetricOptions::default(),
                None,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
