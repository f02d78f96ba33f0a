//! The most complete end-to-end run available until `cas demo` exists: a turbine blade clamped at
//! a hidden pose in any orientation, 70 probed points with noise N(0.002, 0.01²) mm, global
//! localization (thesis Algorithm 7) with the Hong-Tan update, then each regular update started
//! from the global result, and the errors E_R, E_p of thesis §2.8.
//!
//! `cargo run --release -p machine --example setup [-- SEED]`

use lie::test_utils::Rng;
use lie::SE3;
use localize::global::{global_localize, GlobalOptions};
use localize::{localize, LocalizeOptions, Measurement, Problem};
use std::time::Instant;
use surfaces::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2026);
    let mut rng = Rng::new(seed);
    let model = Model::catalog("turbine-blade")?;
    let truth = SE3::from_parts(rng.rotation(), rng.unit_vector() * 250.0);
    // 70 points, 5 on each face, noise along the outward normal.
    let mut points = Vec::new();
    for face in model.faces() {
        let d = face.domain();
        for _ in 0..(70 / model.faces().len()).max(5) {
            let (u, v) = (
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            );
            let n = face
                .outward_normal(u, v)
                .unwrap_or_else(nalgebra::Vector3::z);
            let x = face.point(u, v) + n * (0.002 + 0.01 * rng.normal());
            points.push(Measurement::new(truth.act_point(&x), face.id()));
        }
    }
    let problem = Problem::new(model, &points)?;
    println!(
        "turbine blade, {} probed points, noise N(0.002, 0.01²) mm, hidden pose seed {seed}",
        problem.len()
    );
    let t = Instant::now();
    let g = global_localize(&problem, &mut localize::HongTan, &{
        let mut o = GlobalOptions::default();
        o.acceptance_rms = Some(0.05);
        o
    })?;
    let e = truth.error_to(&g.best.pose);
    println!(
        "global (Hong-Tan): {:?} won after {} local runs, {} iterations, rms {:.4} mm, {:.1} ms",
        g.start,
        g.tried,
        g.best.iterations,
        g.best.rms(),
        t.elapsed().as_secs_f64() * 1e3
    );
    println!(
        "  E_R = {:.5}°   E_p = {:.5} mm",
        e.rotation.to_degrees(),
        e.translation
    );
    println!("from the global result, each update (thesis §2.6):");
    for name in localize::Regular::ALL.map(|r| r.as_str()) {
        let mut s = name
            .parse::<localize::Regular>()
            .ok()
            .map(|r| r.strategy())
            .ok_or("strategy")?;
        let t = Instant::now();
        let r = localize(
            &problem,
            s.as_mut(),
            &g.best.pose,
            &LocalizeOptions::default(),
            None,
        )?;
        let e = truth.error_to(&r.pose);
        println!(
            "  {name:<12} {:<11} {:>4} iterations  rms {:.4} mm  E_R {:.5}°  E_p {:.5} mm  {:.2} ms",
            r.status.as_str(),
            r.iterations,
            r.rms(),
            e.rotation.to_degrees(),
            e.translation,
            t.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}
