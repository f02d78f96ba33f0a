//! [`ReplayMachine`]: answers probe requests from a recorded log, so that logged data (a CMM or
//! machine-tool probe log) goes through the same pipeline as a live machine.

use crate::probe::{check_request, Machine, MachineError, ProbeOutcome, ProbeRequest, Travel};
use localize::Measurement;
use nalgebra::Vector3;

/// A machine that replays recorded probe points.
///
/// Each request is answered with the unused recorded point nearest to the request's line (the
/// approach ray extended both ways) among the records of the request's face (all records when
/// the request names none), or a miss when none is within `capture` of it. A log of
/// surface points (already compensated, as most CMM software writes them) replays with stylus
/// radius 0; a log of stylus centers with the stylus radius used.
#[derive(Debug, Clone)]
pub struct ReplayMachine {
    records: Vec<Measurement>,
    faces: Vec<Option<usize>>,
    used: Vec<bool>,
    radius: f64,
    capture: f64,
}

impl ReplayMachine {
    /// A replay of `records` (their face ids resolved in `model`) for a stylus of radius
    /// `stylus_radius`; requests farther than `capture` from every unused record miss.
    pub fn new(
        records: Vec<Measurement>,
        model: &surfaces::Model,
        stylus_radius: f64,
        capture: f64,
    ) -> Self {
        let used = vec![false; records.len()];
        let faces = records.iter().map(|m| model.face_index(&m.face)).collect();
        Self {
            records,
            faces,
            used,
            radius: stylus_radius.max(0.0),
            capture: capture.abs(),
        }
    }

    /// The recorded points.
    pub fn records(&self) -> &[Measurement] {
        &self.records
    }

    /// How many records have been used.
    pub fn used(&self) -> usize {
        self.used.iter().filter(|u| **u).count()
    }
}

impl Machine for ReplayMachine {
    fn stylus_radius(&self) -> f64 {
        self.radius
    }
    fn travel(&self) -> Travel {
        Travel {
            min: Vector3::repeat(f64::NEG_INFINITY),
            max: Vector3::repeat(f64::INFINITY),
        }
    }
    fn move_to(&mut self, _p: &Vector3<f64>) -> Result<(), MachineError> {
        Ok(())
    }
    fn probe(&mut self, r: &ProbeRequest) -> Result<ProbeOutcome, MachineError> {
        check_request(r)?;
        let line_distance = |p: &Vector3<f64>| {
            let w = p - r.start;
            (w - r.direction * w.dot(&r.direction)).norm()
        };
        let best = self
            .records
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.used[*i])
            .filter(|(i, _)| r.face.is_none() || self.faces[*i] == r.face)
            .map(|(i, m)| (i, line_distance(&m.point)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((i, d)) if d <= self.capture => {
                self.used[i] = true;
                Ok(ProbeOutcome::Touch(self.records[i].point))
            }
            _ => Ok(ProbeOutcome::Miss),
        }
    }
}
