//! GD&T specifications (`cas gdt --spec`): a JSON file of datums and controls
//! ([`tolerance::gdt::Spec`]), or the `gdt` section of a model file; every unknown or
//! misspelled field is an error naming its path and line. The text is read once, straight
//! into the specification (memory in proportion to it, no value tree of the document).

use super::error::InputError;
use super::table::strip_bom;
use serde::Deserialize;
use tolerance::gdt::Spec;

/// A model file as far as `cas gdt` reads it: its `gdt` section (the geometry is read
/// elsewhere, so the other fields are passed over here).
#[derive(Deserialize)]
struct Section {
    #[serde(default)]
    gdt: Option<Spec>,
}

/// Parses a specification (`section`: the `gdt` field of a model file).
pub fn parse_spec(text: &str, path: &str, section: bool) -> Result<Spec, InputError> {
    let text = strip_bom(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let fail = |e: serde_path_to_error::Error<serde_json::Error>| {
        let at = e.path().to_string();
        let inner = e.into_inner();
        let line = inner.line();
        let message = inner.to_string();
        let message = message
            .rfind(" at line ")
            .map_or(message.as_str(), |k| &message[..k])
            .to_string();
        match inner.classify() {
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
                InputError::new(path, line, format!("invalid JSON: {message}"))
            }
            _ => InputError::new(path, line, format!("{at}: {message}")),
        }
    };
    let spec = if section {
        let s: Section = serde_path_to_error::deserialize(&mut de).map_err(fail)?;
        s.gdt.ok_or_else(|| {
            InputError::new(
                path,
                0,
                "no \"gdt\" section; give --spec SPEC.json or add {\"gdt\": {\"datums\": …, \"controls\": […]}}",
            )
        })?
    } else {
        serde_path_to_error::deserialize(&mut de).map_err(fail)?
    };
    de.end()
        .map_err(|e| InputError::new(path, e.line(), format!("invalid JSON: {e}")))?;
    Ok(spec)
}
