//! Benchmarks: the hybrid algorithm on thesis Example 4.3.1 (100 points, least squares and
//! minimax) and the minimum-zone fit of a 405-point plane (NIST data set pla8).
use criterion::{criterion_group, criterion_main, Criterion};
use envelope::hybrid::{hybrid, Method};
use envelope::simulate::{measurements, Sampling};
use envelope::thesis::{exact_pose, initial_pose};
use lie::SE3;
use localize::{Measurement, Problem};
use std::hint::black_box;
use surfaces::analytic::Plane;
use surfaces::{AnySurface, Face, Model};

fn pla8() -> Problem {
    let set = symmetric::nist::plane_sets()
        .unwrap()
        .into_iter()
        .find(|s| s.name == "pla8")
        .unwrap();
    let m: Vec<Measurement> = set
        .points
        .iter()
        .map(|p| Measurement::new(*p, "p"))
        .collect();
    let model = Model::new(
        "plane",
        "mm",
        vec![Face::new("p", AnySurface::Plane(Plane), SE3::identity())],
    )
    .unwrap();
    Problem::new(model, &m).unwrap()
}

fn bench(c: &mut Criterion) {
    let model = Model::catalog("one-finished-plane").unwrap();
    let s = Sampling::new(30, 70, 0.0, 0.02, 0.01);
    let problem =
        Problem::new(model.clone(), &measurements(&model, &exact_pose(), &s, 431)).unwrap();
    let start = initial_pose().unwrap();
    c.bench_function("hybrid ls, Example 4.3.1 (100 points)", |b| {
        b.iter(|| hybrid(black_box(&problem), Method::LeastSquares, &start).unwrap())
    });
    c.bench_function("hybrid minimax, Example 4.3.1 (100 points)", |b| {
        b.iter(|| hybrid(black_box(&problem), Method::Minimax, &start).unwrap())
    });
    let plane = pla8();
    let ls = symmetric::symmetric_localize(
        &plane,
        symmetric::Algorithm::Sfsl,
        &plane.initial_pose(),
        &Default::default(),
        None,
    )
    .unwrap();
    c.bench_function("minimum zone, NIST pla8 (405 points)", |b| {
        b.iter(|| {
            envelope::zones::minimum_zone(black_box(&plane), &ls.representative, plane.symmetry())
                .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
