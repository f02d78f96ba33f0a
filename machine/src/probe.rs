//! The machine abstraction: what setup software needs from a machine tool or CMM with a touch
//! probe (thesis §6.4.2, Fig. 6.8).

use nalgebra::Vector3;

/// A probe move: from `start` along the unit `direction` for at most `max_travel`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ProbeRequest {
    /// Where the stylus center starts (machine frame), outside the material.
    pub start: Vector3<f64>,
    /// The unit direction of travel (machine frame).
    pub direction: Vector3<f64>,
    /// The largest travel before the move counts as a miss.
    pub max_travel: f64,
    /// The planned point's index in its plan.
    pub tag: usize,
    /// The index of the face the point is planned on, when known (a replayed log answers with a
    /// point of that face).
    pub face: Option<usize>,
}

/// The outcome of a probe move.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ProbeOutcome {
    /// The stylus touched: its center at the trigger (machine frame), not compensated for the
    /// stylus radius.
    Touch(Vector3<f64>),
    /// Nothing within the travel.
    Miss,
}

/// The axis travel limits of a machine (machine frame, a box).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Travel {
    /// Lower corner.
    pub min: Vector3<f64>,
    /// Upper corner.
    pub max: Vector3<f64>,
}

impl Travel {
    /// True when `p` is inside the box.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }
}

/// Errors of a machine.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MachineError {
    /// A move outside the travel limits.
    #[error("move to ({0:.3}, {1:.3}, {2:.3}) leaves the machine's travel: plan the probe points inside the working volume")]
    OutOfTravel(f64, f64, f64),
    /// The stylus already touches at the start of a probe move.
    #[error(
        "the stylus is already in contact at the start of probe move {0}: increase the clearance"
    )]
    StartsInContact(usize),
    /// An invalid machine setup.
    #[error("invalid machine setup: {0}")]
    BadSetup(&'static str),
    /// An invalid request (non-finite numbers, zero direction, non-positive travel).
    #[error("invalid probe request {0}: {1}")]
    BadRequest(usize, &'static str),
}

/// What the setup pipeline needs from a machine.
pub trait Machine {
    /// The stylus (ball) radius.
    fn stylus_radius(&self) -> f64;
    /// The axis travel limits.
    fn travel(&self) -> Travel;
    /// A rapid move of the stylus center to `p` (machine frame).
    fn move_to(&mut self, p: &Vector3<f64>) -> Result<(), MachineError>;
    /// A probe move; the stylus retracts to the start afterwards.
    fn probe(&mut self, request: &ProbeRequest) -> Result<ProbeOutcome, MachineError>;
}

/// Checks a request's numbers.
pub(crate) fn check_request(r: &ProbeRequest) -> Result<(), MachineError> {
    if !(r.start.iter().all(|x| x.is_finite()) && r.direction.iter().all(|x| x.is_finite())) {
        return Err(MachineError::BadRequest(r.tag, "non-finite coordinates"));
    }
    if (r.direction.norm() - 1.0).abs() > 1e-9 {
        return Err(MachineError::BadRequest(
            r.tag,
            "the direction must be a unit vector",
        ));
    }
    if !(r.max_travel > 0.0 && r.max_travel.is_finite()) {
        return Err(MachineError::BadRequest(
            r.tag,
            "the travel must be positive",
        ));
    }
    Ok(())
}
