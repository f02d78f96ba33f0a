//! The model JSON format (field names are an interface: other tools depend on them).
//!
//! ```json
//! {"name": "bracket", "units": "mm", "faces": [
//!   {"id": "top", "role": "finished", "tolerance": 0.03,
//!    "surface": {"type": "plane", "origin": [0,0,10], "normal": [0,0,1]}},
//!   {"id": "bore", "surface": {"type": "cylinder", "origin": [0,0,0], "axis": [0,0,1], "radius": 5}},
//!   {"id": "stock", "role": "unfinished", "allowance": 1.5, "reversed": true,
//!    "surface": {"type": "sphere", "center": [0,0,0], "radius": 30}}
//! ]}
//! ```
//!
//! Top-level fields: `name`, `units`, `faces`, and `gdt` (a GD&T specification for `cas gdt`,
//! accepted here and read by `tolerance::gdt`; it does not change the geometry).
//!
//! Face fields: `id` (required, unique), `role` (`finished`, the default, or `unfinished`),
//! `tolerance` (> 0), `allowance` (≥ 0), `reversed` (flips the outward normal), `trim`
//! (`{"u": [min, max], "v": [min, max]}` in the surface's local parameters), `boundary` (the
//! edge loops of a trimmed B-rep face, as imported from STEP: see [`boundary`]) and `surface`.
//!
//! Surface types and fields: `plane` {origin, normal}; `sphere` {center, radius}; `cylinder`
//! {origin (on the axis), axis, radius}; `cone` {apex, axis (from the apex into the cone),
//! half_angle_deg}; `torus` {center, axis, major_radius, minor_radius}; `paraboloid` {vertex,
//! axis, p} (x² + y² = 2pz with the vertex at the origin and the axis as +z); `nurbs` {degree_u,
//! degree_v, knots_u, knots_v, control_points (rows along u of columns along v of [x, y, z]),
//! weights (optional, same shape)}. Extensions: `asphere` {vertex, axis, radius, conic,
//! coefficients, semi_aperture}; `helicoid` {origin, axis, pitch}; `extrusion` {origin,
//! direction, curve}; `revolution` {origin, axis, profile}, where a curve is {degree, knots,
//! control_points ([x, y] in the plane normal to the direction; [r, z] for a profile),
//! weights}. Every axis-carrying surface accepts an optional `x_axis` fixing the local frame's
//! x direction (where u = 0); without it a deterministic default is used (and written back).
//!
//! The reader is strict where it must be and forgiving nowhere else: every object denies fields
//! it does not know, so a misspelled field (`"tolerence": 0.03`) is an error that names its path
//! (`faces[3].tolerence`), the face, the line and column, and the fields allowed there, instead
//! of a tolerance silently lost. `null` stands for an absent optional field. A custom surface
//! ([`crate::CustomSurface`]) is written as `{"type": "custom", "name": …}` and is not read back.

pub mod boundary;
mod check;
mod document;
mod position;
mod read;
mod write;

use crate::error::Result;
use crate::face::Model;
use serde_json::Value;

impl Model {
    /// Parses the model JSON format, validating every field: errors name the path
    /// (`faces[3].tolerence`), the face, the line and column, and the fields allowed there.
    pub fn from_json_str(text: &str) -> Result<Self> {
        read::parse(text.strip_prefix('\u{feff}').unwrap_or(text), true)
    }

    /// Parses an already-decoded JSON value (errors name the path and the face, without a
    /// line).
    pub fn from_json_value(v: &Value) -> Result<Self> {
        read::parse(&v.to_string(), false)
    }

    /// The model in the JSON format.
    pub fn to_json_value(&self) -> Value {
        serde_json::to_value(write::model(self)).unwrap_or(Value::Null)
    }

    /// The model as pretty-printed JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).unwrap_or_default()
    }
}
