//! `--qif FILE`: the run's results as a QIF 3.0 document ([`crate::qif`]).

use super::streams::Failure;
use crate::qif::{write, Inspection};

/// The model face (index) of each measurement, None where the model has no such face or the
/// point has none.
pub(super) fn face_indices(
    model: &surfaces::Model,
    ms: &[localize::Measurement],
) -> Vec<Option<usize>> {
    ms.iter()
        .map(|m| {
            (!m.face.is_empty())
                .then(|| model.face_index(&m.face))
                .flatten()
        })
        .collect()
}

/// Writes the document of `inspection` to `path`.
pub(super) fn write_file(path: &str, inspection: &Inspection<'_>) -> Result<(), Failure> {
    let text =
        write(inspection).map_err(|e| Failure::input(format!("{path}: cannot write QIF: {e}")))?;
    std::fs::write(path, text).map_err(|e| Failure(1, format!("{path}: cannot write: {e}")))
}
