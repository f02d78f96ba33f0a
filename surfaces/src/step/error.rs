//! The error of STEP import, at the bottom of the reader: every layer above (instances,
//! geometry, topology, model) returns it.

/// What went wrong in a file: the instance (number, type, line), the face that needed it, and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
#[error("{}{}{message}", instance.as_ref().map_or(String::new(), |(n, t, l)| format!("line {l}, #{n} ({t}): ")), face.map_or(String::new(), |f| format!("in face #{f}: ")))]
pub struct ImportError {
    /// (number, type, line) of the instance.
    pub instance: Option<(u64, String, usize)>,
    /// The face being read.
    pub face: Option<u64>,
    /// What is wrong, and what to do.
    pub message: String,
}

impl ImportError {
    /// An error of the file as a whole (no instance, no face).
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            instance: None,
            face: None,
            message: message.into(),
        }
    }
}
