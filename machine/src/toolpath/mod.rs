//! Toolpath transformation: a part program written for the nominal fixture (model frame) is
//! rewritten in the machine frame for the localized pose g = (R, p), so that the part is cut as
//! if it were fixtured exactly (thesis §6.1).
//!
//! - [`gcode`]: G0, G1, G2, G3, G17/G18/G19, G20/G21, G90/G91; words X Y Z I J K R F S T M;
//!   `( )` and `;` comments; line numbers. Linear moves: endpoints mapped by g (incremental
//!   moves rotated only). Arcs stay arcs when R maps the arc plane's normal to ± itself (the
//!   direction G2/G3 flips for −); otherwise they are linearized within a chordal tolerance.
//! - [`cl`]: cutter-location data as CSV (`x,y,z` and optionally the tool axis `i,j,k`).
//! - [`samples`]: sample programs for the catalog `bracket` and `turbine-blade`.

pub mod cl;
pub mod gcode;
pub mod samples;

/// What was wrong with a program, naming the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
#[non_exhaustive]
pub struct ToolpathError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong and what to do.
    pub message: String,
}

/// Options of the transformation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ToolpathOptions {
    /// Largest distance between a linearized arc and its chords (program units, default 0.001).
    pub chord_tolerance: f64,
    /// Decimals of the coordinates written (default 4).
    pub decimals: usize,
}

impl Default for ToolpathOptions {
    fn default() -> Self {
        Self {
            chord_tolerance: 0.001,
            decimals: 4,
        }
    }
}

/// The most decimals a coordinate is written with (f64 holds about 16 significant digits).
pub const MAX_DECIMALS: usize = 12;

/// An option of the transformation out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option} {value}: {reason}")]
#[non_exhaustive]
pub struct OptionError {
    /// The option (`chord_tolerance`, `decimals`).
    pub option: &'static str,
    /// Its value as given.
    pub value: String,
    /// What it must be.
    pub reason: String,
}

impl ToolpathOptions {
    /// Options with this chordal tolerance and number of decimals.
    pub fn new(chord_tolerance: f64, decimals: usize) -> Self {
        Self {
            chord_tolerance,
            decimals,
        }
    }

    /// Rejects a chordal tolerance that is not a positive finite number and more than
    /// [`MAX_DECIMALS`] decimals.
    pub fn validate(&self) -> Result<(), OptionError> {
        if !(self.chord_tolerance.is_finite() && self.chord_tolerance > 0.0) {
            return Err(OptionError {
                option: "chord_tolerance",
                value: surfaces::limits::short(self.chord_tolerance),
                reason: "must be a positive number (program units, e.g. 0.001)".into(),
            });
        }
        if self.decimals > MAX_DECIMALS {
            return Err(OptionError {
                option: "decimals",
                value: self.decimals.to_string(),
                reason: format!(
                    "at most {MAX_DECIMALS} decimals are written (a double holds about 16 digits)"
                ),
            });
        }
        Ok(())
    }
}
