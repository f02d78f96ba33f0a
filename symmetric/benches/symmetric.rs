//! Benchmarks: SFSL on the paper's Section 4 paraboloid (25 points from 80°) and on a 10⁵-point
//! scan of a cylinder.
use criterion::{criterion_group, criterion_main, Criterion};
use lie::SE3;
use std::hint::black_box;
use symmetric::features::cylinder_scan;
use symmetric::paper::{section4_problem, SECTION4_DELTA};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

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
    let (scan, _, start) = cylinder_scan(100_000, 5).unwrap();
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
