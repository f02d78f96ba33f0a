//! The error of every reader of `cas`: the file, the line and what is wrong; and the range of
//! coordinates a file may hold.

/// The largest coordinate accepted from a file, in model units (10⁹: a kilometre in mm, beyond
/// every machine tool and CMM).
pub const MAX_COORDINATE: f64 = 1e9;

/// A coordinate within ±[`MAX_COORDINATE`], or the reason it is not.
pub fn check_coordinate(v: f64) -> Result<f64, String> {
    if v.abs() <= MAX_COORDINATE {
        Ok(v)
    } else {
        Err(format!(
            "{v} is beyond any machine's range (|coordinate| ≤ {MAX_COORDINATE:e} model units); the file is corrupted or in other units"
        ))
    }
}

/// A problem with an input file: which file, which line (1-based, 0 for the whole file), what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", if *.line > 0 { format!(":{}", .line) } else { String::new() })]
#[non_exhaustive]
pub struct InputError {
    /// The file name as given.
    pub file: String,
    /// The line number (1-based), or 0.
    pub line: usize,
    /// What is wrong (with the column when it is one value).
    pub message: String,
}

impl InputError {
    /// An error of `file` at `line` (0: the whole file).
    pub fn new(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }
}

pub(crate) fn err(file: &str, line: usize, message: impl Into<String>) -> InputError {
    InputError::new(file, line, message)
}
