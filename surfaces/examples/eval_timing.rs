//! Timing of the parts of a bicubic NURBS evaluation (developer tool).
use std::hint::black_box;
use std::time::Instant;
use surfaces::nurbs::{
    basis_functions_with_derivatives, find_span, interpolate_grid, BasisRow, MAX_DEGREE,
};
use surfaces::Surface;

fn main() {
    let grid: Vec<Vec<nalgebra::Vector3<f64>>> = (0..8)
        .map(|i| {
            (0..8)
                .map(|j| {
                    nalgebra::Vector3::new(i as f64 * 10.0, j as f64 * 10.0, ((i * j) as f64).sin())
                })
                .collect()
        })
        .collect();
    let s = interpolate_grid(&grid, 3, 3).unwrap();
    let k = s.knots_u().to_vec();
    let n = 2_000_000;
    let t = Instant::now();
    let mut acc = 0usize;
    for i in 0..n {
        acc += find_span(8, 3, black_box((i % 1000) as f64 / 1000.0), &k);
    }
    println!(
        "find_span {:.1} ns ({acc})",
        t.elapsed().as_nanos() as f64 / n as f64
    );
    let t = Instant::now();
    let mut out: [BasisRow; 3] = [[0.0; MAX_DEGREE + 1]; 3];
    let mut sum = 0.0;
    for i in 0..n {
        let u = black_box((i % 1000) as f64 / 1000.0);
        let sp = find_span(8, 3, u, &k);
        basis_functions_with_derivatives(sp, u, 3, &k, &mut out);
        sum += out[2][1];
    }
    println!(
        "basis (N = 10) {:.1} ns ({sum})",
        t.elapsed().as_nanos() as f64 / n as f64
    );
    let t = Instant::now();
    let mut sum = 0.0;
    for i in 0..n {
        let u = black_box((i % 1000) as f64 / 1000.0);
        let d = s.derivatives(u, 1.0 - u);
        sum += d.duv.x;
    }
    println!(
        "derivatives {:.1} ns ({sum})",
        t.elapsed().as_nanos() as f64 / n as f64
    );
}
