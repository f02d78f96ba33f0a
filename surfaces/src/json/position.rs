//! Where an error is: the path in the document (`faces[3].tolerence`), the face's id, and the
//! line and column in the whole text (also for errors inside a surface object read on its own).

use crate::error::{Error, Result};
use serde_json::Value;

/// The text being read: for line and column numbers, and the face ids of the messages.
pub(super) struct Source<'t> {
    pub(super) text: &'t str,
    pub(super) positions: bool,
}

impl Source<'_> {
    /// The line and column in the whole text of (line, column) inside its sub-slice `part`.
    pub(super) fn absolute(
        &self,
        part: &str,
        line: usize,
        column: usize,
    ) -> Option<(usize, usize)> {
        if !self.positions {
            return None;
        }
        let start = (part.as_ptr() as usize).checked_sub(self.text.as_ptr() as usize)?;
        let before = self.text.get(..start)?;
        let base_line = before.matches('\n').count() + 1;
        let base_column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
        Some(if line <= 1 {
            (base_line, base_column + column.saturating_sub(1))
        } else {
            (base_line + line - 1, column)
        })
    }
}

/// One part of the document (a surface object) as `T`, its errors placed under
/// `faces[i].surface`.
pub(super) fn part<T: serde::de::DeserializeOwned>(
    src: &Source<'_>,
    i: usize,
    t: &str,
) -> Result<T> {
    let mut de = serde_json::Deserializer::from_str(t);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let inner_path = e.path().to_string();
        let inner = e.into_inner();
        let path = if inner_path.is_empty() || inner_path == "." {
            format!("faces[{i}].surface")
        } else {
            format!("faces[{i}].surface.{inner_path}")
        };
        let position = src.absolute(t, inner.line(), inner.column());
        structural(path, inner.to_string(), src.text, position)
    })
}

/// The `faces[i]` index at the start of a serde path, and the rest of the path.
fn split_face_path(path: &str) -> Option<(usize, &str)> {
    let rest = path.strip_prefix("faces[")?;
    let (i, rest) = rest.split_once(']')?;
    Some((i.parse().ok()?, rest.strip_prefix('.').unwrap_or(rest)))
}

/// A structural error at `path` (e.g. `faces[3].tolerence`): names the face by its id when the
/// document gives one, and the line and column when the text is known.
pub(super) fn structural(
    path: String,
    message: String,
    text: &str,
    position: Option<(usize, usize)>,
) -> Error {
    // Only on an error: the document as a value, for the id of the face the path names.
    let ids: Value = serde_json::from_str(text).unwrap_or(Value::Null);
    let face = split_face_path(&path).map(|(i, field)| {
        let id = ids
            .get("faces")
            .and_then(|f| f.get(i))
            .and_then(|f| f.get("id"))
            .and_then(Value::as_str)
            .map_or_else(|| format!("#{i}"), str::to_string);
        (id, field.to_string())
    });
    // serde_json appends its own position (relative to the part read) to the message; the
    // position reported is the one in the whole text.
    let message = strip_position(&message).to_string();
    Error::Json {
        path,
        face,
        position,
        message,
    }
}

/// serde_json's message without its trailing " at line L column C".
pub(super) fn strip_position(m: &str) -> &str {
    m.rfind(" at line ").map_or(m, |k| &m[..k])
}
