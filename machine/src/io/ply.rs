//! PLY scans (ASCII, binary little and big endian, format 1.0): the `vertex` element's `x`, `y`,
//! `z` (any scalar type, converted to f64) and, when present, `nx`, `ny`, `nz` (read and
//! checked; not used yet). Other elements (faces of a mesh) and properties (colours,
//! intensities) are read past.
//!
//! The header is checked before any data is read: the magic line, the format and its version,
//! every element's count and properties (known types, no property named twice, no element of
//! items without properties), and, for binary files, that the data can hold what the header
//! declares. ASCII data is read line by line: each item one line with exactly its properties'
//! numbers. Every coordinate must be finite and within the machine range. An error names the
//! file, the line (of the file, for ASCII data and the header) or the byte offset (binary
//! data), the element, the item and the property.

use super::error::{check_coordinate, InputError};
use nalgebra::Vector3;

/// A scalar type of the format.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn integral(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }

    /// The value at the start of `b` (at least `size` bytes).
    fn read(self, b: &[u8], little: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                (if little {
                    <$t>::from_le_bytes(a)
                } else {
                    <$t>::from_be_bytes(a)
                }) as f64
            }};
        }
        match self {
            Self::I8 => b[0] as i8 as f64,
            Self::U8 => b[0] as f64,
            Self::I16 => get!(i16, 2),
            Self::U16 => get!(u16, 2),
            Self::I32 => get!(i32, 4),
            Self::U32 => get!(u32, 4),
            Self::F32 => get!(f32, 4),
            Self::F64 => get!(f64, 8),
        }
    }
}

/// A property of an element: a scalar, or a list (count type, item type).
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<(String, Kind)>,
    /// The header line that declares it.
    line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Binary { little: bool },
}

/// The header: the encoding, the elements, and where the data starts (byte offset, and the
/// file line of the first data line).
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    data: usize,
    data_line: usize,
}

/// The largest count an element may declare (a scan of 10⁹ points is 24 GB of doubles).
const MAX_ITEMS: u64 = 1 << 32;

fn header(bytes: &[u8], file: &str) -> Result<Header, InputError> {
    let at = |line: usize, m: String| InputError::new(file, line, m);
    let mut pos = 0;
    let mut line = 0;
    let next_line = |pos: &mut usize| -> Option<String> {
        if *pos >= bytes.len() {
            return None;
        }
        let end = bytes[*pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |k| *pos + k);
        let text = String::from_utf8_lossy(&bytes[*pos..end])
            .trim_end_matches('\r')
            .to_string();
        *pos = (end + 1).min(bytes.len());
        Some(text)
    };
    let magic = next_line(&mut pos);
    line += 1;
    if magic.as_deref().map(str::trim) != Some("ply") {
        return Err(at(
            1,
            "not a PLY file: the first line must be 'ply' (convert the scan to PLY, or give --format xyz or csv)"
                .into(),
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(text) = next_line(&mut pos) else {
            return Err(at(line, "the PLY header has no 'end_header' line".into()));
        };
        line += 1;
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.as_slice() {
            [] => continue,
            ["comment", ..] | ["obj_info", ..] => continue,
            ["end_header"] => break,
            ["format", f, v] => {
                if *v != "1.0" {
                    return Err(at(
                        line,
                        format!("PLY format version {v} is not supported (only 1.0)"),
                    ));
                }
                encoding = Some(match *f {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Binary { little: true },
                    "binary_big_endian" => Encoding::Binary { little: false },
                    other => {
                        return Err(at(
                            line,
                            format!(
                                "PLY format '{}' is not one of ascii, binary_little_endian, binary_big_endian",
                                super::table::show(other)
                            ),
                        ))
                    }
                });
            }
            ["element", name, count] => {
                let count: u64 = count.parse().map_err(|_| {
                    at(
                        line,
                        format!(
                            "element '{}': the count '{}' is not a whole number",
                            super::table::show(name),
                            super::table::show(count)
                        ),
                    )
                })?;
                if count > MAX_ITEMS {
                    return Err(at(
                        line,
                        format!(
                            "element '{}' declares {count} items, more than the {MAX_ITEMS} a scan may hold",
                            super::table::show(name)
                        ),
                    ));
                }
                if elements.iter().any(|e| e.name == *name) {
                    return Err(at(
                        line,
                        format!("element '{}' is declared twice", super::table::show(name)),
                    ));
                }
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                    line,
                });
            }
            ["property", rest @ ..] => {
                let Some(e) = elements.last_mut() else {
                    return Err(at(line, "a property before any element".into()));
                };
                let (kind, name) = match rest {
                    ["list", c, t, name] => {
                        let (Some(c), Some(t)) = (Scalar::parse(c), Scalar::parse(t)) else {
                            return Err(at(
                                line,
                                format!("property list '{}': unknown type", super::table::show(name)),
                            ));
                        };
                        if !c.integral() {
                            return Err(at(
                                line,
                                format!(
                                    "property list '{}': the count type must be an integer type",
                                    super::table::show(name)
                                ),
                            ));
                        }
                        (Kind::List(c, t), *name)
                    }
                    [t, name] => {
                        let Some(t) = Scalar::parse(t) else {
                            return Err(at(
                                line,
                                format!(
                                    "property '{}': unknown type '{}' (char, uchar, short, ushort, int, uint, float, double)",
                                    super::table::show(name),
                                    super::table::show(t)
                                ),
                            ));
                        };
                        (Kind::Scalar(t), *name)
                    }
                    _ => {
                        return Err(at(
                            line,
                            format!("a property line is 'property TYPE NAME' or 'property list COUNT ITEM NAME', not '{}'", super::table::show(&text)),
                        ))
                    }
                };
                if e.properties.iter().any(|(n, _)| n == name) {
                    return Err(at(
                        line,
                        format!(
                            "element '{}' has the property '{}' twice",
                            e.name,
                            super::table::show(name)
                        ),
                    ));
                }
                e.properties.push((name.to_string(), kind));
            }
            _ => {
                return Err(at(
                    line,
                    format!("'{}' is not a PLY header line", super::table::show(&text)),
                ))
            }
        }
    }
    let Some(encoding) = encoding else {
        return Err(at(line, "the PLY header has no 'format' line".into()));
    };
    if let Some(e) = elements
        .iter()
        .find(|e| e.properties.is_empty() && e.count > 0)
    {
        return Err(at(
            e.line,
            format!(
                "element '{}' declares {} items but no properties: its data is empty",
                e.name, e.count
            ),
        ));
    }
    Ok(Header {
        encoding,
        elements,
        data: pos,
        data_line: line + 1,
    })
}

/// Where the `vertex` element keeps x, y, z and the normal (property indices).
struct Columns {
    xyz: [usize; 3],
    normal: Option<[usize; 3]>,
}

fn columns(e: &Element, line: usize, file: &str) -> Result<Columns, InputError> {
    let find = |name: &str| e.properties.iter().position(|(n, _)| n == name);
    let mut xyz = [0; 3];
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let Some(i) = find(axis) else {
            return Err(InputError::new(
                file,
                line,
                format!(
                    "the PLY 'vertex' element has no '{axis}' property (it has: {})",
                    e.properties
                        .iter()
                        .map(|(n, _)| super::table::show(n))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        if matches!(e.properties[i].1, Kind::List(..)) {
            return Err(InputError::new(
                file,
                line,
                format!("the PLY vertex property '{axis}' is a list, not a number"),
            ));
        }
        xyz[k] = i;
    }
    let normal = match (find("nx"), find("ny"), find("nz")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    Ok(Columns { xyz, normal })
}

/// Checks one vertex and keeps its point.
fn vertex(
    values: &[f64],
    cols: &Columns,
    i: u64,
    at: &dyn Fn(String) -> InputError,
    out: &mut Vec<Vector3<f64>>,
) -> Result<(), InputError> {
    let mut p = [0.0; 3];
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let v = values[cols.xyz[k]];
        if !v.is_finite() {
            return Err(at(format!("vertex {i}: {name} is not a finite number")));
        }
        p[k] = check_coordinate(v).map_err(|m| at(format!("vertex {i}: {name}: {m}")))?;
    }
    if let Some(n) = cols.normal {
        if !n.iter().all(|&k| values[k].is_finite()) {
            return Err(at(format!(
                "vertex {i}: its normal (nx, ny, nz) is not finite"
            )));
        }
    }
    out.push(Vector3::new(p[0], p[1], p[2]));
    Ok(())
}

/// The points of a PLY file's `vertex` element; `file` names it in errors.
pub fn parse_ply(bytes: &[u8], file: &str) -> Result<Vec<Vector3<f64>>, InputError> {
    let h = header(bytes, file)?;
    let Some(vi) = h.elements.iter().position(|e| e.name == "vertex") else {
        return Err(InputError::new(
            file,
            0,
            "the PLY file has no 'vertex' element",
        ));
    };
    let cols = columns(&h.elements[vi], h.elements[vi].line, file)?;
    let mut out = Vec::new();
    match h.encoding {
        Encoding::Ascii => ascii(bytes, &h, vi, &cols, file, &mut out)?,
        Encoding::Binary { little } => binary(bytes, &h, vi, &cols, little, file, &mut out)?,
    }
    Ok(out)
}

fn ascii(
    bytes: &[u8],
    h: &Header,
    vi: usize,
    cols: &Columns,
    file: &str,
    out: &mut Vec<Vector3<f64>>,
) -> Result<(), InputError> {
    let text = std::str::from_utf8(&bytes[h.data..])
        .map_err(|e| InputError::new(file, 0, format!("the ASCII PLY data is not text ({e})")))?;
    let mut lines = text.lines().enumerate().map(|(k, l)| (h.data_line + k, l));
    let mut last_line = h.data_line;
    let mut values = Vec::new();
    for (ei, e) in h.elements.iter().enumerate() {
        if ei == vi {
            out.reserve(e.count.min(1 << 24) as usize);
        }
        for i in 0..e.count {
            let (line, l) = loop {
                match lines.next() {
                    Some((n, l)) if l.trim().is_empty() => last_line = n,
                    Some(x) => break x,
                    None => {
                        return Err(InputError::new(
                            file,
                            last_line,
                            format!(
                                "the data ends at {} {i} of {} that the header declares",
                                e.name, e.count
                            ),
                        ))
                    }
                }
            };
            last_line = line;
            let at = |m: String| InputError::new(file, line, m);
            values.clear();
            let mut words = l.split_whitespace();
            for (name, kind) in &e.properties {
                let mut number = |what: &str| -> Result<f64, InputError> {
                    let w = words.next().ok_or_else(|| {
                        at(format!(
                            "{} {i}: the line ends before its property '{name}'{what}",
                            e.name
                        ))
                    })?;
                    w.parse::<f64>().map_err(|_| {
                        at(format!(
                            "{} {i}: property '{name}' is '{}', not a number",
                            e.name,
                            super::table::show(w)
                        ))
                    })
                };
                match kind {
                    Kind::Scalar(_) => values.push(number("")?),
                    Kind::List(..) => {
                        let n = number(" (its count)")?;
                        if !(n >= 0.0 && n.fract() == 0.0 && n <= 1e6) {
                            return Err(at(format!(
                                "{} {i}: the list '{name}' has the count {n}",
                                e.name
                            )));
                        }
                        for _ in 0..n as usize {
                            number(" (a list item)")?;
                        }
                        values.push(f64::NAN);
                    }
                }
            }
            if let Some(w) = words.next() {
                return Err(at(format!(
                    "{} {i}: '{}' follows its {} properties: the line has more numbers than the header declares",
                    e.name,
                    super::table::show(w),
                    e.properties.len()
                )));
            }
            if ei == vi {
                vertex(&values, cols, i, &at, out)?;
            }
        }
    }
    if let Some((line, l)) = lines.find(|(_, l)| !l.trim().is_empty()) {
        return Err(InputError::new(
            file,
            line,
            format!(
                "'{}' follows the last element the header declares: the header's counts do not match the data",
                super::table::show(l)
            ),
        ));
    }
    Ok(())
}

fn binary(
    bytes: &[u8],
    h: &Header,
    vi: usize,
    cols: &Columns,
    little: bool,
    file: &str,
    out: &mut Vec<Vector3<f64>>,
) -> Result<(), InputError> {
    // The least the data must hold (lists at their count alone), checked before reading.
    let least: u128 = h
        .elements
        .iter()
        .map(|e| {
            let per: usize = e
                .properties
                .iter()
                .map(|(_, k)| match k {
                    Kind::Scalar(s) => s.size(),
                    Kind::List(c, _) => c.size(),
                })
                .sum();
            e.count as u128 * per as u128
        })
        .sum();
    let have = (bytes.len() - h.data) as u128;
    if least > have {
        return Err(InputError::new(
            file,
            0,
            format!(
                "the header declares at least {least} bytes of data ({} vertices), but the file holds {have}: it is truncated or its header is wrong",
                h.elements[vi].count
            ),
        ));
    }
    let mut pos = h.data;
    let mut values = Vec::new();
    for (ei, e) in h.elements.iter().enumerate() {
        if ei == vi {
            out.reserve(e.count as usize);
        }
        for i in 0..e.count {
            let start = pos;
            let at = |m: String| InputError::new(file, 0, format!("byte {start}: {m}"));
            values.clear();
            for (name, kind) in &e.properties {
                let ends = || {
                    at(format!(
                        "the data ends inside {} {i} (property '{name}')",
                        e.name
                    ))
                };
                match kind {
                    Kind::Scalar(s) => {
                        values.push(take(bytes, &mut pos, *s, little).ok_or_else(ends)?)
                    }
                    Kind::List(c, t) => {
                        let n = take(bytes, &mut pos, *c, little).ok_or_else(ends)?;
                        if !(0.0..=1e6).contains(&n) {
                            return Err(at(format!(
                                "{} {i}: the list '{name}' has the count {n}",
                                e.name
                            )));
                        }
                        let skip = n as usize * t.size();
                        if pos + skip > bytes.len() {
                            return Err(ends());
                        }
                        pos += skip;
                        values.push(f64::NAN);
                    }
                }
            }
            if ei == vi {
                vertex(&values, cols, i, &at, out)?;
            }
        }
    }
    if pos != bytes.len() {
        return Err(InputError::new(
            file,
            0,
            format!(
                "{} bytes follow the last element the header declares ({} vertices): the header's counts do not match the data",
                bytes.len() - pos,
                h.elements[vi].count
            ),
        ));
    }
    Ok(())
}

/// The scalar at `pos` (advanced past it), or `None` where the data ends.
fn take(bytes: &[u8], pos: &mut usize, s: Scalar, little: bool) -> Option<f64> {
    let b = bytes.get(*pos..*pos + s.size())?;
    *pos += s.size();
    Some(s.read(b, little))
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
