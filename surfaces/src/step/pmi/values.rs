//! Measures with their units: a tolerance's magnitude, a dimension's value and limits.
//!
//! A measure is a MEASURE_WITH_UNIT (value component `LENGTH_MEASURE(0.75)`, unit component
//! a unit instance), as a complex instance with LENGTH_MEASURE_WITH_UNIT and
//! MEASURE_REPRESENTATION_ITEM (its REPRESENTATION_ITEM name: `nominal value`, `upper limit`,
//! `lower limit`), or as a simple LENGTH_MEASURE_WITH_UNIT / PLANE_ANGLE_MEASURE_WITH_UNIT /
//! MEASURE_REPRESENTATION_ITEM. Lengths come out in millimetres, angles in degrees.

use super::super::part21::{Exchange, Value};
use super::super::units::{angle_unit, length_unit, units};

/// What a measure measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Quantity {
    /// A length, mm.
    Length,
    /// A plane angle, degrees.
    Angle,
    /// A number without a length or angle unit (a ratio, a count).
    Other,
}

/// A measure read: its value (mm or degrees), what it measures and its name.
#[derive(Debug, Clone)]
pub(super) struct Measure {
    pub(super) value: f64,
    pub(super) quantity: Quantity,
    pub(super) name: String,
}

/// The file's own units, for measures whose unit cannot be read.
pub(super) struct Units {
    mm: f64,
    radians: f64,
}

impl Units {
    pub(super) fn of(x: &Exchange) -> Self {
        match units(x) {
            Ok(((_, mm), radians)) => Self { mm, radians },
            Err(_) => Self {
                mm: 1.0,
                radians: 1.0,
            },
        }
    }

    /// The measure `n` in millimetres or degrees; `None` when `n` is no measure or its value
    /// is not a finite number.
    pub(super) fn measure(&self, x: &Exchange, n: u64) -> Option<Measure> {
        let i = x.instances.get(&n)?;
        let name = i
            .part("REPRESENTATION_ITEM")
            .and_then(|e| e.params.first())
            .or_else(|| {
                i.part("MEASURE_REPRESENTATION_ITEM")
                    .and_then(|e| e.params.first())
            })
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string();
        // The typed value followed by its unit, in whichever partial entity carries them.
        let (kind, value, unit) = i.parts.iter().find_map(|e| {
            e.params.windows(2).find_map(|w| match (&w[0], &w[1]) {
                (Value::Typed(k, v), u) => Some((k.as_str(), v.as_f64()?, u.as_ref_id())),
                _ => None,
            })
        })?;
        let entity = i.type_name();
        let quantity = if kind.contains("LENGTH") || entity.contains("LENGTH_MEASURE") {
            Quantity::Length
        } else if kind.contains("PLANE_ANGLE") || entity.contains("PLANE_ANGLE") {
            Quantity::Angle
        } else {
            Quantity::Other
        };
        let value = match quantity {
            Quantity::Length => {
                let mm = unit
                    .and_then(|u| length_unit(x, u, 0).ok())
                    .map_or(self.mm, |l| l.1);
                value * mm
            }
            Quantity::Angle => {
                let rad = unit
                    .and_then(|u| angle_unit(x, u, 0).ok())
                    .unwrap_or(self.radians);
                // Degrees as written stay as written (no round trip through radians).
                let deg = rad.to_degrees();
                if (deg - 1.0).abs() < 1e-12 {
                    value
                } else {
                    value * deg
                }
            }
            Quantity::Other => value,
        };
        value.is_finite().then_some(Measure {
            value,
            quantity,
            name,
        })
    }
}
