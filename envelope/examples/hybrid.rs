//! Thesis Example 4.3.1: a block whose bottom is finished (its symmetry SE(2) leaves three
//! motions free) and three unfinished faces with allowances 1.8, 1.9 and 1.6 carrying 0.05 more
//! stock than that. Hybrid localization/envelopment fits the bottom, then uses the motions it
//! leaves free to keep every allowance, by least squares and by minimax.
//!
//! `cargo run --release -p envelope --example hybrid`

use envelope::hybrid::{hybrid, Method};
use envelope::simulate::{measurements, Sampling};
use envelope::thesis::{exact_pose, initial_pose};
use localize::Problem;
use surfaces::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = Model::catalog("one-finished-plane")?;
    let points = measurements(
        &model,
        &exact_pose(),
        &Sampling::new(30, 70, 0.05, 0.0, 0.002),
        1,
    );
    let problem = Problem::new(model, &points)?;
    for method in [Method::LeastSquares, Method::Minimax] {
        let r = hybrid(&problem, method, &initial_pose()?)?;
        println!(
            "{method:?}: {:?}, smallest clearance {:.4} mm, {} free motions",
            r.status,
            r.min_clearance.unwrap_or(f64::NAN),
            r.free_twists.len()
        );
        for s in &r.stages {
            println!(
                "  stage {:<28} {:<10} {:>3} iterations",
                s.stage,
                s.status.reason(),
                s.iterations
            );
        }
        for f in &r.faces {
            println!(
                "  face {:<8} {:?}  deviations [{:+.4}, {:+.4}]",
                f.id, f.role, f.min, f.max
            );
        }
    }
    Ok(())
}
