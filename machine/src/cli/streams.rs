//! What a subcommand writes to (its two streams) and how it fails (an exit status and a
//! one-line message).

use crate::io::InputError;
use std::io::Write;

/// A failure to report: exit status and one-line message.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure(pub u8, pub String);

impl Failure {
    /// Bad input: exit status 2.
    pub fn input(message: impl Into<String>) -> Self {
        Failure(2, message.into())
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure::input(e.to_string())
    }
}

/// The streams a subcommand writes to.
pub struct Streams<'a> {
    /// Results.
    pub out: &'a mut dyn Write,
    /// Progress and messages.
    pub err: &'a mut dyn Write,
    /// `out` is a terminal (a person reads it), not a pipe or a file.
    pub out_is_terminal: bool,
}

/// Writes a value as one line of JSON.
pub(crate) fn print_json<T: serde::Serialize>(
    io: &mut Streams<'_>,
    value: &T,
) -> Result<(), Failure> {
    let text = serde_json::to_string(value)
        .map_err(|e| Failure(1, format!("cannot write the result as JSON: {e}")))?;
    writeln!(io.out, "{text}").map_err(write_failure)
}

/// A failed write of the results: the reader gone (a closed pipe, as `cas … | head` closes it)
/// ends the run quietly with status 0, as the reader asked for no more; anything else is an
/// error (status 1).
fn write_failure(e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure(0, String::new())
    } else {
        Failure(1, format!("cannot write: {e}"))
    }
}

/// Writes text.
pub(crate) fn print(io: &mut Streams<'_>, text: &str) -> Result<(), Failure> {
    write!(io.out, "{text}").map_err(write_failure)
}
