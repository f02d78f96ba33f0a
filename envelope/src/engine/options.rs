//! The options of the engine, validated before a run.

use crate::error::{Error, Result};
use localize::LocalizeOptions;

/// Options of the engine.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
#[non_exhaustive]
pub struct SlpOptions {
    /// Maximum iterations, accepted or rejected (default 100).
    pub max_iterations: usize,
    /// Initial trust radius of the step coordinates, in length units (default 0.05·L).
    pub trust: Option<f64>,
    /// Stop when the trust radius falls below this, or an accepted step is no longer (default
    /// 1e-12·L).
    pub min_trust: Option<f64>,
    /// Stop when an accepted step lowers the merit by at most this times (1 + |merit|)
    /// (default 1e-14).
    pub relative_decrease: f64,
}

impl Default for SlpOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            trust: None,
            min_trust: None,
            relative_decrease: 1e-14,
        }
    }
}

impl SlpOptions {
    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }
    /// With this iteration limit.
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    /// With this initial trust radius.
    pub fn with_trust(mut self, radius: f64) -> Self {
        self.trust = Some(radius);
        self
    }
    /// With this smallest trust radius.
    pub fn with_min_trust(mut self, radius: f64) -> Self {
        self.min_trust = Some(radius);
        self
    }
    /// Rejects zero iterations and non-positive or non-finite radii.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, v: f64| {
            Err(Error::BadOption {
                name,
                value: surfaces::limits::short(v),
                reason: "must be a positive number",
            })
        };
        if self.max_iterations == 0 {
            return Err(Error::BadOption {
                name: "SlpOptions::max_iterations",
                value: "0".into(),
                reason: "at least one iteration is needed",
            });
        }
        for (what, v) in [
            ("SlpOptions::trust", self.trust),
            ("SlpOptions::min_trust", self.min_trust),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return bad(what, v);
                }
            }
        }
        if !(self.relative_decrease.is_finite() && self.relative_decrease >= 0.0) {
            return Err(Error::BadOption {
                name: "SlpOptions::relative_decrease",
                value: surfaces::limits::short(self.relative_decrease),
                reason: "must be zero or a positive number",
            });
        }
        Ok(())
    }
    /// The executor's options for an engine run.
    pub(crate) fn executor(&self) -> LocalizeOptions {
        LocalizeOptions::new()
            .with_max_iterations(self.max_iterations)
            .with_relative_decrease(self.relative_decrease)
            .with_step_tolerance(0.0)
    }
}
