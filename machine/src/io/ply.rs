//! PLY scans (ASCII, binary little and big endian) through the `ply-rs-bw` crate: the `vertex`
//! element's `x`, `y`, `z` (any scalar type, converted to f64) and, when present, `nx`, `ny`,
//! `nz` (read and checked; not used yet). Other elements (faces of a mesh) and properties
//! (colours, intensities) are read past. Every coordinate must be finite and within the machine
//! range; an error names the file, the vertex and the property.

use super::error::{check_coordinate, InputError};
use nalgebra::Vector3;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{Property, PropertyAccess};

/// One vertex as read (coordinates; NaN marks a property not present).
#[derive(Debug, Clone, Copy)]
struct Vertex {
    p: [f64; 3],
    n: [f64; 3],
}

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Self {
            p: [f64::NAN; 3],
            n: [f64::NAN; 3],
        }
    }
    fn set_property(&mut self, name: &str, property: Property) {
        let slot = match name {
            "x" => &mut self.p[0],
            "y" => &mut self.p[1],
            "z" => &mut self.p[2],
            "nx" => &mut self.n[0],
            "ny" => &mut self.n[1],
            "nz" => &mut self.n[2],
            _ => return,
        };
        *slot = scalar(&property).unwrap_or(f64::NAN);
    }
}

/// An element read past.
struct Skip;

impl PropertyAccess for Skip {
    fn new() -> Self {
        Skip
    }
}

/// The points of a PLY file's `vertex` element; `file` names it in errors.
pub fn parse_ply(bytes: &[u8], file: &str) -> Result<Vec<Vector3<f64>>, InputError> {
    // The crate's messages may span lines: one line each.
    let err = |m: String| {
        let m: Vec<&str> = m
            .split(['\n', '\t'])
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        InputError::new(file, 0, m.join("; "))
    };
    let mut reader = std::io::BufReader::new(bytes);
    let vp = Parser::<Vertex>::new();
    let header = vp
        .read_header(&mut reader)
        .map_err(|e| err(format!("not a PLY header: {e}")))?;
    let Some(def) = header.elements.get("vertex") else {
        return Err(err("the PLY file has no 'vertex' element".into()));
    };
    for axis in ["x", "y", "z"] {
        if !def.properties.contains_key(axis) {
            return Err(err(format!(
                "the PLY 'vertex' element has no '{axis}' property (it has: {})",
                def.properties
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        if let Some(p) = def.properties.get(axis) {
            if matches!(p.data_type, ply_rs_bw::ply::PropertyType::List(..)) {
                return Err(err(format!(
                    "the PLY vertex property '{axis}' is a list, not a number"
                )));
            }
        }
    }
    let normals = ["nx", "ny", "nz"]
        .iter()
        .all(|k| def.properties.contains_key(*k));
    let sp = Parser::<Skip>::new();
    let mut vertices = None;
    for (name, d) in &header.elements {
        if name == "vertex" {
            vertices = Some(
                vp.read_payload_for_element(&mut reader, d, &header)
                    .map_err(|e| err(format!("PLY vertex data: {e}")))?,
            );
        } else {
            sp.read_payload_for_element(&mut reader, d, &header)
                .map_err(|e| err(format!("PLY element '{name}': {e}")))?;
        }
    }
    // A header that declares fewer elements than the file holds would drop data silently.
    let mut rest = Vec::new();
    std::io::Read::read_to_end(&mut reader, &mut rest)
        .map_err(|e| err(format!("PLY data: {e}")))?;
    let ascii = matches!(header.encoding, ply_rs_bw::ply::Encoding::Ascii);
    if (ascii && rest.iter().any(|b| !b.is_ascii_whitespace())) || (!ascii && !rest.is_empty()) {
        return Err(err(format!(
            "{} bytes follow the last element the header declares ({} vertices): the header's counts do not match the data",
            rest.len(),
            def.count
        )));
    }
    let vertices = vertices.unwrap_or_default();
    let mut out = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        let at = |m: String| err(format!("vertex {i}: {m}"));
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            if !v.p[k].is_finite() {
                return Err(at(format!("{name} is not a finite number")));
            }
            check_coordinate(v.p[k]).map_err(|m| at(format!("{name}: {m}")))?;
        }
        if normals && !v.n.iter().all(|x| x.is_finite()) {
            return Err(at("its normal (nx, ny, nz) is not finite".into()));
        }
        out.push(Vector3::new(v.p[0], v.p[1], v.p[2]));
    }
    Ok(out)
}

/// A binary little-endian PLY of `points` (x, y, z as doubles): for tests and benchmarks.
pub fn write_ply(points: &[Vector3<f64>]) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nend_header\n",
        points.len()
    )
    .into_bytes();
    out.reserve(24 * points.len());
    for p in points {
        for x in p.iter() {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}
