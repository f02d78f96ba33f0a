//! A third-party strategy through the public API alone: a Levenberg–Marquardt point-to-plane
//! update that keeps its damping λ between iterations and lets the executor's trust-region
//! acceptance decide.
//!
//! Each iteration solves (H + λ·diag H) ξ' = g for the point-to-plane rows of
//! `localize::linear::point_to_plane_equations` (thesis eq. 2.29 in centered, scaled
//! coordinates), proposes g·exp(ξ̂) with the decrease its linear model predicts, and adapts λ
//! from the executor's verdict: ÷3 after an accepted step, ×10 after a rejected one. From 60° it
//! recovers the pose of the bracket. The strategy declares the acceptance it needs
//! ([`UpdateStrategy::acceptance`]) and shows λ to observers ([`UpdateStrategy::state`]);
//! `localize/tests/custom_strategy.rs` checks that it ends
//! where the built-in Hong-Tan update ends.
//!
//! `cargo run --release -p localize --example custom_strategy`

use lie::SE3;
use localize::linear::point_to_plane_equations;
use localize::simulate::sample;
use localize::{
    localize, Acceptance, Correspondences, Feedback, IterState, LocalizeOptions, Problem, Proposal,
    UpdateStrategy,
};
use nalgebra::{Matrix6, Vector3};
use surfaces::Model;

/// Levenberg–Marquardt on the point-to-plane residuals.
#[derive(Debug, Clone)]
pub struct LevenbergMarquardt {
    /// The damping factor λ (its state between iterations).
    pub lambda: f64,
    initial: f64,
}

impl LevenbergMarquardt {
    /// Starting with damping λ0.
    pub fn new(lambda0: f64) -> Self {
        Self {
            lambda: lambda0,
            initial: lambda0,
        }
    }
}

impl UpdateStrategy for LevenbergMarquardt {
    fn name(&self) -> &'static str {
        "levenberg-marquardt"
    }

    fn init(&mut self, _c: &Correspondences<'_>) -> localize::Result<()> {
        self.lambda = self.initial;
        Ok(())
    }

    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        _state: &IterState<'_>,
    ) -> localize::Result<Proposal> {
        let ne = point_to_plane_equations(c);
        let d = Matrix6::from_diagonal(&ne.matrix().diagonal()) * self.lambda;
        let step = ne.solve_system(&d, localize::DEFAULT_RANK_TOLERANCE);
        let xi = step.twist;
        // The decrease of Σ w r² predicted by the linear model r_i − n_i·(v + ω × y_i).
        let mut predicted = 0.0;
        for (y, x, n, w) in c.planes() {
            let r = n.dot(&(y - x));
            let delta = n.dot(&(xi.v + xi.omega.cross(y)));
            predicted += w * (r * r - (r - delta) * (r - delta));
        }
        Ok(Proposal::Step {
            pose: *c.pose * SE3::exp(&xi),
            predicted_decrease: predicted,
        })
    }

    fn feedback(&mut self, outcome: Feedback) {
        self.lambda = if outcome.accepted {
            (self.lambda / 3.0).max(1e-12)
        } else {
            (self.lambda * 10.0).min(1e12)
        };
    }

    fn acceptance(&self) -> Option<Acceptance> {
        Some(Acceptance::TrustRegion)
    }

    fn state(&self) -> Vec<(&'static str, f64)> {
        vec![("lambda", self.lambda)]
    }
}

/// A problem, its true pose and a start.
pub type Setup = (Problem, SE3<f64>, SE3<f64>);

/// The bracket clamped at a hidden pose, 80 points probed on it (noise σ), and a start 60° and
/// about 7 mm off.
pub fn setup(seed: u64, sigma: f64) -> Result<Setup, Box<dyn std::error::Error>> {
    let model = Model::catalog("bracket")?;
    let mut rng = lie::random::Rng::new(seed);
    let truth = SE3::from_parts(rng.rotation(), rng.unit_vector() * 100.0);
    let measurements = sample(&model, &truth, 80, &mut rng, 0.0, sigma);
    let problem = Problem::new(model, &measurements)?;
    let start = truth
        * SE3::from_axis_angle(
            &rng.unit_vector(),
            60f64.to_radians(),
            Vector3::new(5.0, 3.0, -4.0),
        )?;
    Ok((problem, truth, start))
}

/// Runs the strategy on the executor (with the trust-region acceptance the strategy declares;
/// relative decrease 10⁻¹⁵: damped steps shrink the decrease before the pose has settled).
pub fn run(problem: &Problem, start: &SE3<f64>) -> localize::Result<localize::LocalizeResult> {
    let options = LocalizeOptions::new()
        .with_relative_decrease(1e-15)
        .with_max_iterations(300);
    localize(
        problem,
        &mut LevenbergMarquardt::new(1e-2),
        start,
        &options,
        None,
    )
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (problem, truth, start) = setup(7, 0.0)?;
    let r = run(&problem, &start)?;
    let e = truth.error_to(&r.pose);
    println!(
        "Levenberg–Marquardt from 60°: {} after {} iterations ({} rejected), error {:.2e}° and {:.2e} mm",
        r.status.as_str(),
        r.iterations,
        r.rejected,
        e.rotation.to_degrees(),
        e.translation
    );
    Ok(())
}
