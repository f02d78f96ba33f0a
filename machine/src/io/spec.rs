//! GD&T specifications (`cas gdt --spec`): a JSON file of datums and controls
//! ([`tolerance::gdt::Spec`]), or the `gdt` section of a model file; every unknown or
//! misspelled field is an error naming its path.

use super::error::InputError;
use tolerance::gdt::Spec;

/// Parses a specification (`section`: the `gdt` field of a model file).
pub fn parse_spec(text: &str, path: &str, section: bool) -> Result<Spec, InputError> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| InputError::new(path, e.line(), format!("invalid JSON: {e}")))?;
    let spec = if section {
        value.get("gdt").cloned().ok_or_else(|| {
            InputError::new(
                path,
                0,
                "no \"gdt\" section; give --spec SPEC.json or add {\"gdt\": {\"datums\": …, \"controls\": […]}}",
            )
        })?
    } else {
        value
    };
    serde_path_to_error::deserialize(spec).map_err(|e| {
        InputError::new(
            path,
            0,
            format!(
                "{}{}: {}",
                if section { "gdt." } else { "" },
                e.path(),
                e.inner()
            ),
        )
    })
}
