//! Errors of the `surfaces` crate.

/// What was wrong with a surface, face or model, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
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
