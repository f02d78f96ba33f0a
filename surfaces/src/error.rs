//! Errors of the `surfaces` crate.

/// What was wrong with a surface, face or model, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A geometric parameter is invalid.
    #[error("{what}: {message}")]
    Invalid {
        /// Which parameter.
        what: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A face of a model is invalid; names the face and the field.
    #[error("face '{face}', field '{field}': {message}")]
    Face {
        /// The face id (or its index when it has none).
        face: String,
        /// The JSON field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The model document does not have the structure of the format: an unknown or misspelled
    /// field, a missing field, a value of the wrong type. Names the path, the face and, when the
    /// text is known, the line and column.
    #[error("{}{}{}: {message}", face.as_ref().map_or(String::new(), |(id, field)| format!("face '{id}', field '{field}' (")), path, match (face, position) {
        (Some(_), Some((l, c))) => format!(", line {l}, column {c})"),
        (Some(_), None) => ")".to_string(),
        (None, Some((l, c))) => format!(" (line {l}, column {c})"),
        (None, None) => String::new(),
    })]
    Json {
        /// The path of the offending value, e.g. `faces[3].tolerence`.
        path: String,
        /// The face's id (or `#i`) and the field within it, when the path is inside a face.
        face: Option<(String, String)>,
        /// Line and column (1-based) in the text, when parsed from text.
        position: Option<(usize, usize)>,
        /// What is wrong (serde's message: the unknown field and the ones expected, the type).
        message: String,
    },
    /// The model as a whole is invalid (bad JSON, duplicate ids, no faces).
    #[error("model: {0}")]
    Model(String),
    /// No catalog model has this name.
    #[error("no catalog model named '{name}'; available: {available}")]
    UnknownCatalogModel {
        /// The name asked for.
        name: String,
        /// The names that exist.
        available: String,
    },
    /// A face id that the model does not have.
    #[error("model has no face '{0}'")]
    UnknownFace(String),
    /// An error from the Lie group layer.
    #[error(transparent)]
    Lie(#[from] lie::Error),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
