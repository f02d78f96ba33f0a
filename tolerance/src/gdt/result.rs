//! What an evaluation reports: the datum reference frame, its datums, the motions it leaves
//! free, and a result per control.

use super::control::Worst;
use lie::{Twist, SE3};
use localize::Status;
use nalgebra::Vector3;

/// A datum of the frame and the motions it fixed.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct DatumResult {
    /// Its label.
    pub label: String,
    /// Its method.
    pub method: &'static str,
    /// The twists it fixed (model frame, (v, ω)).
    pub fixed: Vec<Twist<f64>>,
}

/// The result of one control.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct ControlResult {
    /// The control's id.
    pub id: String,
    /// Its characteristic.
    pub characteristic: &'static str,
    /// The measured value (model units; the zone's diameter for position).
    pub value: f64,
    /// The stated tolerance.
    pub tolerance: f64,
    /// The bonus tolerance from the feature's size (MMC/LMC), else 0.
    pub bonus: f64,
    /// value ≤ tolerance + bonus (and the size within its limits where a modifier applies).
    pub pass: bool,
    /// The worst point.
    pub worst: Worst,
    /// The feature's measured mating size (diameter), for features of size.
    pub size: Option<f64>,
    /// The datum shift used (model frame), when a datum is referenced at MMB.
    pub shift: Option<Vector3<f64>>,
    /// The value without the shift, when a shift was used.
    pub unshifted_value: Option<f64>,
    /// Why it failed beyond the value (a size out of its limits, a fit that did not
    /// converge), if so.
    pub note: Option<String>,
    /// How the feature's fit ended (`converged` for values without an iterative fit); a
    /// control whose fit did not converge does not pass. Serialized as its name
    /// ([`Status::as_str`]).
    #[cfg_attr(feature = "serde", serde(serialize_with = "status_name"))]
    pub status: Status,
}

#[cfg(feature = "serde")]
fn status_name<S: serde::Serializer>(s: &Status, out: S) -> core::result::Result<S::Ok, S::Error> {
    out.serialize_str(s.as_str())
}

/// The result of a specification.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GdtResult {
    /// The datum reference frame of the controls with the most datums: model → machine.
    pub transform: SE3<f64>,
    /// Its datums in order of precedence.
    pub datums: Vec<DatumResult>,
    /// The motions that frame leaves free (model frame).
    pub free: Vec<Twist<f64>>,
    /// Every control, in the specification's order.
    pub controls: Vec<ControlResult>,
    /// Every size check, in the specification's order.
    pub sizes: Vec<super::size::SizeResult>,
}
