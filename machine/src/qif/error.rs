//! The error of reading or writing a QIF document.

/// Why a QIF document could not be written or read: the file's line (1-based, 0 when not
/// known), the element and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct QifError {
    /// The line in the document (0 when the error is not at a place in a file).
    pub line: u32,
    /// The element (or value) concerned.
    pub element: String,
    /// What is wrong and what to do.
    pub message: String,
}

impl QifError {
    pub(crate) fn new(line: u32, element: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            line,
            element: element.into(),
            message: message.into(),
        }
    }
}

impl std::fmt::Display for QifError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "line {}: <{}>: {}",
                self.line, self.element, self.message
            )
        } else {
            write!(f, "{}: {}", self.element, self.message)
        }
    }
}

impl std::error::Error for QifError {}
