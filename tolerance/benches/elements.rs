//! Element-fit benchmarks (figures in the crate README): the Gaussian fit of 10³ points per
//! element, the Chebyshev fit of 10³ points, the inscribed and circumscribed cylinder of 10³,
//! and the least-squares step of a tall Jacobian by Householder QR against the normal
//! equations (Cholesky), 10³ to 10⁶ rows (with `--features faer`, faer's QR too).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lie::random::Rng;
use nalgebra::{DMatrix, DVector, Vector3};
use std::hint::black_box;
use tolerance::elements::{fit, ElementKind, FitMethod};

/// 10³ points near a whole element of `kind`, 500 mm from the origin, with Gaussian noise of
/// 2 µm (the scale of a CMM's probing error on a 20 mm feature).
fn cloud(kind: ElementKind, m: usize, rng: &mut Rng) -> Vec<Vector3<f64>> {
    let c = Vector3::new(500.0, -300.0, 200.0);
    let noise = |rng: &mut Rng| 0.002 * rng.normal();
    let mut pts = Vec::with_capacity(m);
    for i in 0..m {
        let t = i as f64 / m as f64;
        let w = t * core::f64::consts::TAU * 7.0;
        let p = match kind {
            ElementKind::Line2 => Vector3::new(c.x + 40.0 * t, c.y + 20.0 * t + noise(rng), 0.0),
            ElementKind::Line3 => {
                c + Vector3::new(1.0, 2.0, 2.0) * (20.0 * t) + rng.unit_vector() * noise(rng)
            }
            ElementKind::Plane => c + Vector3::new(40.0 * t, 30.0 * (w.sin()), noise(rng)),
            ElementKind::Circle2 => Vector3::new(
                c.x + (10.0 + noise(rng)) * w.cos(),
                c.y + (10.0 + noise(rng)) * w.sin(),
                0.0,
            ),
            ElementKind::Circle3 => {
                c + Vector3::new(
                    (10.0 + noise(rng)) * w.cos(),
                    (10.0 + noise(rng)) * w.sin(),
                    noise(rng),
                )
            }
            ElementKind::Sphere => c + rng.unit_vector() * (10.0 + noise(rng)),
            ElementKind::Cylinder => {
                c + Vector3::new(
                    (10.0 + noise(rng)) * w.cos(),
                    (10.0 + noise(rng)) * w.sin(),
                    30.0 * t,
                )
            }
            ElementKind::Cone => {
                let z = 30.0 * t;
                let r = 5.0 + z * 0.4 + noise(rng);
                c + Vector3::new(r * w.cos(), r * w.sin(), z)
            }
            ElementKind::Torus => {
                let v = t * core::f64::consts::TAU * 31.0;
                let rho = 30.0 + (6.0 + noise(rng)) * v.cos();
                c + Vector3::new(rho * w.cos(), rho * w.sin(), (6.0 + noise(rng)) * v.sin())
            }
            _ => c,
        };
        pts.push(p);
    }
    pts
}

fn bench_gaussian(c: &mut Criterion) {
    let mut g = c.benchmark_group("gaussian_1000");
    for kind in ElementKind::ALL {
        let pts = cloud(kind, 1000, &mut Rng::new(7));
        assert!(fit(kind, &pts, FitMethod::LeastSquares).is_ok());
        g.bench_function(kind.as_str(), |b| {
            b.iter(|| fit(kind, black_box(&pts), FitMethod::LeastSquares))
        });
    }
    g.finish();
}

fn bench_zones(c: &mut Criterion) {
    let mut g = c.benchmark_group("zone_1000");
    g.sample_size(10);
    let cases = [
        (ElementKind::Plane, FitMethod::Minimax),
        (ElementKind::Circle2, FitMethod::Minimax),
        (ElementKind::Sphere, FitMethod::Minimax),
        (ElementKind::Cylinder, FitMethod::Minimax),
        (ElementKind::Cone, FitMethod::Minimax),
        (ElementKind::Cylinder, FitMethod::Inscribed),
        (ElementKind::Cylinder, FitMethod::Circumscribed),
    ];
    for (kind, method) in cases {
        let pts = cloud(kind, 1000, &mut Rng::new(7));
        assert!(fit(kind, &pts, method).is_ok());
        g.bench_function(format!("{}_{}", kind.as_str(), method.as_str()), |b| {
            b.iter(|| fit(kind, black_box(&pts), method))
        });
    }
    g.finish();
}

/// The damped Gauss–Newton step of the fits: min ‖J δ + d‖ for a tall J with 7 columns (a
/// torus), by Householder QR and by the normal equations JᵀJ δ = −Jᵀd (Cholesky).
fn bench_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("lstsq_7_columns");
    g.sample_size(10);
    for rows in [1_000usize, 100_000, 1_000_000] {
        let mut rng = Rng::new(3);
        let j = DMatrix::from_fn(rows, 7, |_, _| rng.normal());
        let d = DVector::from_fn(rows, |_, _| rng.normal());
        g.bench_with_input(BenchmarkId::new("householder_qr", rows), &rows, |b, _| {
            b.iter(|| {
                let qr = black_box(&j).clone().qr();
                let mut rhs = -black_box(&d);
                qr.q_tr_mul(&mut rhs);
                qr.r().solve_upper_triangular(&rhs.rows(0, 7).into_owned())
            })
        });
        g.bench_with_input(BenchmarkId::new("normal_equations", rows), &rows, |b, _| {
            b.iter(|| {
                let jt = black_box(&j).transpose();
                let n = &jt * black_box(&j);
                let rhs = -(&jt * black_box(&d));
                n.cholesky().map(|ch| ch.solve(&rhs))
            })
        });
        #[cfg(feature = "faer")]
        {
            use faer::linalg::solvers::SolveLstsq;
            let jf = faer::Mat::<f64>::from_fn(rows, 7, |r, c| j[(r, c)]);
            let df = faer::Mat::<f64>::from_fn(rows, 1, |r, _| -d[r]);
            g.bench_with_input(BenchmarkId::new("faer_qr", rows), &rows, |b, _| {
                b.iter(|| black_box(&jf).qr().solve_lstsq(black_box(&df)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench_gaussian, bench_zones, bench_step);
criterion_main!(benches);
