//! [`SimulatedMachine`]: a model clamped at a hidden pose, probed by a ball stylus with touch
//! noise, deterministic per seed.

use crate::probe::{check_request, Machine, MachineError, ProbeOutcome, ProbeRequest, Travel};
use homing::HomeSurface;
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;
use surfaces::Model;

/// A simulated machine with a workpiece clamped at a hidden true pose.
///
/// A probe move finds the first contact of the stylus sphere with the placed faces along the
/// ray, i.e. the first t with dist(c(t), faces) = r, c(t) = start + t·direction, by sphere
/// tracing: the distance to the faces is 1-Lipschitz, so advancing by dist − r never passes a
/// contact. The distance is that of the foot points (trimmed faces: their edges and corners
/// count), so a stylus can touch a face's edge. The trigger position gets noise along the
/// direction of travel, N(μ, σ²), plus a constant bias vector.
#[derive(Debug, Clone)]
pub struct SimulatedMachine {
    pose: SE3<f64>,
    solvers: Vec<HomeSurface>,
    radius: f64,
    noise_mean: f64,
    noise_sigma: f64,
    bias: Vector3<f64>,
    travel: Travel,
    rng: Rng,
    position: Vector3<f64>,
    probes: usize,
}

impl SimulatedMachine {
    /// `model` clamped at `true_pose` (model → machine), a stylus of radius `stylus_radius`,
    /// noise N(`noise_mean`, `noise_sigma`²) along the probe direction, seed `seed`. The travel is
    /// ±2000 in every axis. Errors for a negative or non-finite radius or noise, or a pose with
    /// non-finite entries.
    pub fn new(
        model: &Model,
        true_pose: SE3<f64>,
        stylus_radius: f64,
        noise_mean: f64,
        noise_sigma: f64,
        seed: u64,
    ) -> Result<Self, MachineError> {
        if !(stylus_radius >= 0.0 && stylus_radius.is_finite()) {
            return Err(MachineError::BadSetup(
                "the stylus radius must be a non-negative number",
            ));
        }
        if !(noise_mean.is_finite() && noise_sigma >= 0.0 && noise_sigma.is_finite()) {
            return Err(MachineError::BadSetup(
                "the noise mean must be finite and σ a non-negative number",
            ));
        }
        if !true_pose.to_homogeneous().iter().all(|x| x.is_finite()) {
            return Err(MachineError::BadSetup(
                "the true pose has non-finite entries",
            ));
        }
        Ok(Self {
            pose: true_pose,
            solvers: model.faces().iter().map(HomeSurface::new).collect(),
            radius: stylus_radius,
            noise_mean,
            noise_sigma,
            bias: Vector3::zeros(),
            travel: Travel {
                min: Vector3::repeat(-2000.0),
                max: Vector3::repeat(2000.0),
            },
            rng: Rng::new(seed),
            position: Vector3::zeros(),
            probes: 0,
        })
    }

    /// A constant bias added to every trigger position (machine frame), e.g. a probe
    /// calibration error.
    pub fn with_bias(mut self, bias: Vector3<f64>) -> Self {
        self.bias = bias;
        self
    }

    /// The hidden true pose (for reports and tests; real machines do not have one).
    pub fn true_pose(&self) -> &SE3<f64> {
        &self.pose
    }

    /// The number of probe moves made.
    pub fn probes(&self) -> usize {
        self.probes
    }

    /// The unsigned distance from a machine-frame point to the placed faces.
    fn distance(&self, c: &Vector3<f64>) -> f64 {
        let q = self.pose.inverse_act_point(c);
        self.solvers
            .iter()
            .filter_map(|s| s.foot_point(&q, None).ok())
            .map(|f| (f.point - q).norm())
            .fold(f64::INFINITY, f64::min)
    }
}

impl Machine for SimulatedMachine {
    fn stylus_radius(&self) -> f64 {
        self.radius
    }
    fn travel(&self) -> Travel {
        self.travel
    }
    fn move_to(&mut self, p: &Vector3<f64>) -> Result<(), MachineError> {
        if !self.travel.contains(p) {
            return Err(MachineError::OutOfTravel(p.x, p.y, p.z));
        }
        self.position = *p;
        Ok(())
    }
    fn probe(&mut self, r: &ProbeRequest) -> Result<ProbeOutcome, MachineError> {
        check_request(r)?;
        self.move_to(&r.start)?;
        self.probes += 1;
        let tol = 1e-10 * (1.0 + self.radius);
        let mut t = 0.0;
        let d0 = self.distance(&r.start) - self.radius;
        if d0 < -tol {
            return Err(MachineError::StartsInContact(r.tag));
        }
        for _ in 0..400 {
            let c = r.start + r.direction * t;
            let gap = self.distance(&c) - self.radius;
            if gap <= tol {
                let noise = self.noise_mean + self.noise_sigma * self.rng.normal();
                return Ok(ProbeOutcome::Touch(c + r.direction * noise + self.bias));
            }
            t += gap;
            if t > r.max_travel {
                return Ok(ProbeOutcome::Miss);
            }
        }
        Ok(ProbeOutcome::Miss)
    }
}
