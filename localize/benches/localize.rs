//! Localization benchmarks (figures in the crate README): Hong-Tan on the turbine blade with 70
//! points from a 20° error, every update on the same problem, and one iteration of the driver on
//! 10⁶ points of the bracket.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lie::test_utils::Rng;
use lie::{Twist, SE3};
use localize::simulate::sample;
use localize::{localize, LocalizeOptions, Problem};
use nalgebra::Vector3;
use std::hint::black_box;
use surfaces::Model;

fn bench_blade(c: &mut Criterion) {
    let model = Model::catalog("turbine-blade").unwrap();
    let mut rng = Rng::new(9);
    let truth = SE3::from_parts(rng.rotation(), Vector3::new(120.0, -40.0, 300.0));
    let problem = Problem::new(
        model,
        &sample(
            &Model::catalog("turbine-blade").unwrap(),
            &truth,
            70,
            &mut rng,
            0.0,
            0.0,
        ),
    )
    .unwrap();
    let start = truth
        * SE3::exp(&Twist::new(
            Vector3::new(2.0, -1.0, 3.0),
            Vector3::new(1.0, 2.0, -1.0).normalize() * 20f64.to_radians(),
        ));
    let mut g = c.benchmark_group("turbine_blade_70_points_from_20deg");
    for name in localize::Regular::ALL.map(|r| r.as_str()) {
        let mut s = name
            .parse::<localize::Regular>()
            .ok()
            .map(|r| r.strategy())
            .unwrap();
        let opts = LocalizeOptions::new().with_max_iterations(2000);
        g.bench_function(name, |b| {
            b.iter(|| {
                localize(black_box(&problem), s.as_mut(), &start, &opts, None)
                    .unwrap()
                    .iterations
            })
        });
    }
    g.finish();
}

fn bench_iteration(c: &mut Criterion) {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(10);
    let truth = SE3::from_axis_angle(
        &Vector3::new(0.3, 1.0, 0.2),
        0.4,
        Vector3::new(200.0, 50.0, 10.0),
    )
    .unwrap();
    let n = 1_000_000;
    let problem = Problem::new(
        model.clone(),
        &sample(&model, &truth, n, &mut rng, 0.0, 0.0),
    )
    .unwrap();
    let start = truth
        * SE3::exp(&Twist::new(
            Vector3::new(0.05, -0.02, 0.03),
            Vector3::new(1e-3, -2e-3, 5e-4),
        ));
    // One iteration = the initial foot points, one update, the foot points of the new pose.
    let opts = LocalizeOptions::new().with_max_iterations(1);
    let mut g = c.benchmark_group("bracket_1e6_points_one_iteration");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for name in ["hong-tan", "variational"] {
        let mut s = name
            .parse::<localize::Regular>()
            .ok()
            .map(|r| r.strategy())
            .unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                localize(black_box(&problem), s.as_mut(), &start, &opts, None)
                    .unwrap()
                    .iterations
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_blade, bench_iteration);
criterion_main!(benches);
