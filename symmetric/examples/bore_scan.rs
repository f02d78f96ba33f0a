//! A 10⁵-point scan of a bore localized on SE(3)/G0 by each symmetric algorithm: iterations,
//! coset distance to the true pose and where the time goes.
//!
//! `cargo run --release -p symmetric --example bore_scan`

use symmetric::features::cylinder_scan;
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (problem, truth, start) = cylinder_scan(100_000, 5)?;
    println!(
        "{} points on a bore, dim G0 = {}",
        problem.len(),
        problem.symmetry().dim()
    );
    for alg in [
        Algorithm::Sfsl,
        Algorithm::Fsl,
        Algorithm::Stsl,
        Algorithm::Tsl,
    ] {
        let r = symmetric_localize(&problem, alg, &start, &SymmetricOptions::default(), None)?;
        let d = r.distance_to(&truth);
        let t = &r.run.timings;
        println!(
            "{:5} {:>14} {:4} iterations  {:.1e} rad {:.1e} mm  rms {:.5} mm  total {:7.1} ms (foot points {:7.1} ms, updates {:6.1} ms)",
            alg.as_str(),
            r.run.status.as_str(),
            r.run.iterations,
            d.rotation,
            d.translation,
            r.run.rms(),
            t.total.as_secs_f64() * 1e3,
            t.foot_points.as_secs_f64() * 1e3,
            t.updates.as_secs_f64() * 1e3
        );
    }
    Ok(())
}
