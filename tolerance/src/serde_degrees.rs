//! An angle held in radians and written in degrees (the `*_deg` keys of the JSON that `cas`
//! prints are pinned), for `#[serde(with = "crate::serde_degrees")]`.

use serde::{Deserialize, Deserializer, Serializer};

/// Writes the radians `x` as degrees.
pub(crate) fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(x.to_degrees())
}

/// Reads degrees as radians.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    f64::deserialize(d).map(f64::to_radians)
}
