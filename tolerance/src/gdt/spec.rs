//! The specification: datums and controls, as read from the pinned JSON format
//! (`{"datums": {"A": {"faces": ["f17"], "method": "minmax"}}, "controls": [...]}`; with the
//! `serde` feature every unknown field is an error).

use std::collections::BTreeMap;

/// How a datum feature is simulated.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum DatumMethod {
    /// Constrained least squares (ASME Y14.5's default in CMM software).
    #[default]
    Ls,
    /// Constrained Chebyshev on the material side (ISO 5459): a plane tangent to the material
    /// minimizing the largest gap; a hole's largest inscribed / a pin's smallest circumscribed
    /// cylinder.
    Minmax,
    /// Constrained L1: the sum of the absolute deviations (for a plane: the offset is the
    /// median once the orientation is fixed by the preceding datums; a primary plane is fitted
    /// by its least-absolute-deviation plane).
    L1,
}

impl DatumMethod {
    /// The name in the specification.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Ls => "ls",
            Self::Minmax => "minmax",
            Self::L1 => "l1",
        }
    }
}

/// Size limits of a feature of size: nominal, + and − deviations (the limits are nominal + plus
/// and nominal − minus).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Size {
    /// The nominal diameter.
    pub nominal: f64,
    /// The upper deviation (≥ 0 for the usual limits).
    #[cfg_attr(feature = "serde", serde(default))]
    pub plus: f64,
    /// The lower deviation, as a positive number.
    #[cfg_attr(feature = "serde", serde(default))]
    pub minus: f64,
}

impl Size {
    /// The limits nominal + plus and nominal − minus.
    pub fn new(nominal: f64, plus: f64, minus: f64) -> Self {
        Self {
            nominal,
            plus,
            minus,
        }
    }
}

/// A datum: its faces and method; a datum feature of size may give its size (for MMB/LMB).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DatumSpec {
    /// The model faces of the datum feature (one face, or several of one plane / one axis).
    pub faces: Vec<String>,
    /// The simulation method.
    #[cfg_attr(feature = "serde", serde(default))]
    pub method: DatumMethod,
    /// The size limits of a datum feature of size (needed for `|mmb` and `|lmb`).
    #[cfg_attr(feature = "serde", serde(default))]
    pub size: Option<Size>,
}

/// The material condition modifier of a tolerance.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Modifier {
    /// Maximum material condition: bonus tolerance as the size departs from MMC (`"mmc"`, or
    /// as drawings write it, `"MMC"`).
    #[cfg_attr(feature = "serde", serde(alias = "MMC"))]
    Mmc,
    /// Least material condition (`"lmc"` or `"LMC"`).
    #[cfg_attr(feature = "serde", serde(alias = "LMC"))]
    Lmc,
    /// Regardless of feature size, no bonus (`"rfs"` or `"RFS"`).
    #[cfg_attr(feature = "serde", serde(alias = "RFS"))]
    Rfs,
}

/// The characteristics evaluated.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Characteristic {
    /// Form: flatness of a plane (minimum zone).
    Flatness,
    /// Form: straightness of a line element (the minimum cylinder about a line).
    Straightness,
    /// Form: circularity of the cross-sections of a cylinder, cone or sphere face.
    Circularity,
    /// Form: cylindricity (minimum zone between coaxial cylinders).
    Cylindricity,
    /// Orientation to the datums: two parallel planes (plane faces) or a cylinder (axes).
    Parallelism,
    /// Orientation, perpendicular.
    Perpendicularity,
    /// Orientation, at the nominal angle.
    Angularity,
    /// Location of a hole or pin axis in a cylindrical zone about its true position.
    Position,
    /// Location of a hole or pin axis in a cylindrical zone coaxial with the datum axis (the
    /// feature nominally coaxial with it): evaluated as position to that axis.
    Coaxiality,
    /// Profile of a surface about its nominal, with or without datums.
    Profile,
    /// Circular runout about the datum axis (each cross-section).
    CircularRunout,
    /// Total runout about the datum axis (the whole face).
    TotalRunout,
}

impl Characteristic {
    /// The name in the specification.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Flatness => "flatness",
            Self::Straightness => "straightness",
            Self::Circularity => "circularity",
            Self::Cylindricity => "cylindricity",
            Self::Parallelism => "parallelism",
            Self::Perpendicularity => "perpendicularity",
            Self::Angularity => "angularity",
            Self::Position => "position",
            Self::Coaxiality => "coaxiality",
            Self::Profile => "profile",
            Self::CircularRunout => "circular_runout",
            Self::TotalRunout => "total_runout",
        }
    }
}

/// A profile zone's disposition: `outside` of the tolerance lies outside the material (the
/// rest inside). Default: equal-bilateral (`outside` = half the tolerance).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Zone {
    /// The part of the zone outside the material (0: unilateral inside; the tolerance:
    /// unilateral outside).
    pub outside: f64,
}

impl Zone {
    /// A zone with `outside` of the tolerance outside the material.
    pub fn new(outside: f64) -> Self {
        Self { outside }
    }
}

/// One feature control.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ControlSpec {
    /// The control's id (reported back).
    pub id: String,
    /// What is controlled.
    pub characteristic: Characteristic,
    /// The controlled faces.
    pub faces: Vec<String>,
    /// The tolerance (the zone's width, or its diameter for position and axis orientation).
    pub tolerance: f64,
    /// MMC / LMC / RFS (features of size only).
    #[cfg_attr(feature = "serde", serde(default))]
    pub modifier: Option<Modifier>,
    /// The datum references in order of precedence: `"A"`, or `"B|mmb"` / `"B|lmb"` for a
    /// datum feature of size at its material boundary.
    #[cfg_attr(feature = "serde", serde(default))]
    pub datums: Vec<String>,
    /// The size limits of a feature of size (needed for MMC/LMC).
    #[cfg_attr(feature = "serde", serde(default))]
    pub size: Option<Size>,
    /// A profile zone's disposition (default equal-bilateral).
    #[cfg_attr(feature = "serde", serde(default))]
    pub zone: Option<Zone>,
}

/// A size check of a feature of size (a hole, pin or sphere): its faces and drawn limits.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SizeSpec {
    /// The check's id (reported back).
    pub id: String,
    /// The faces of the feature.
    pub faces: Vec<String>,
    /// The drawn size (diameter) and its limits.
    pub size: Size,
}

impl SizeSpec {
    /// A size check of the feature on `faces`.
    pub fn new(id: &str, faces: &[&str], size: Size) -> Self {
        Self {
            id: id.into(),
            faces: faces.iter().map(|f| f.to_string()).collect(),
            size,
        }
    }
}

/// A datum reference of a control, parsed from `"B"` / `"B|mmb"`.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DatumRef {
    /// The datum label.
    pub label: String,
    /// The material boundary modifier, if any.
    pub boundary: Option<Boundary>,
}

/// A material boundary modifier of a datum reference.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Maximum material boundary: the datum feature may shift within a simulator of MMB size.
    Mmb,
    /// Least material boundary.
    Lmb,
}

impl DatumRef {
    /// Parses `"B"`, `"B|mmb"` or `"B|lmb"`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (label, m) = match text.split_once('|') {
            None => (text, None),
            Some((l, "mmb")) => (l, Some(Boundary::Mmb)),
            Some((l, "lmb")) => (l, Some(Boundary::Lmb)),
            Some((_, other)) => {
                return Err(format!(
                    "datum reference {text:?}: unknown modifier {other:?} (use mmb or lmb, as in \"B|mmb\")"
                ))
            }
        };
        if label.is_empty() {
            return Err(format!("datum reference {text:?}: no datum label"));
        }
        Ok(Self {
            label: label.to_string(),
            boundary: m,
        })
    }
}

/// A GD&T specification.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Spec {
    /// The datums by label.
    #[cfg_attr(feature = "serde", serde(default))]
    pub datums: BTreeMap<String, DatumSpec>,
    /// The controls, evaluated in order.
    #[cfg_attr(feature = "serde", serde(default))]
    pub controls: Vec<ControlSpec>,
    /// The size checks of features of size, in order.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub sizes: Vec<SizeSpec>,
}

impl Spec {
    /// The datums by label and the controls in order.
    pub fn new(datums: BTreeMap<String, DatumSpec>, controls: Vec<ControlSpec>) -> Self {
        Self {
            datums,
            controls,
            sizes: Vec::new(),
        }
    }

    /// With these size checks.
    pub fn with_sizes(mut self, sizes: Vec<SizeSpec>) -> Self {
        self.sizes = sizes;
        self
    }
}

impl ControlSpec {
    /// A control of `characteristic` on `faces` with `tolerance`, without datums or modifiers.
    pub fn new(id: &str, characteristic: Characteristic, faces: &[&str], tolerance: f64) -> Self {
        Self {
            id: id.into(),
            characteristic,
            faces: faces.iter().map(|f| f.to_string()).collect(),
            tolerance,
            modifier: None,
            datums: Vec::new(),
            size: None,
            zone: None,
        }
    }

    /// With these datum references (`"A"`, `"B|mmb"`).
    pub fn with_datums(mut self, datums: &[&str]) -> Self {
        self.datums = datums.iter().map(|d| d.to_string()).collect();
        self
    }

    /// With a material condition modifier and the feature's size limits.
    pub fn with_modifier(mut self, modifier: Modifier, size: Size) -> Self {
        self.modifier = Some(modifier);
        self.size = Some(size);
        self
    }

    /// With a disposed profile zone.
    pub fn with_zone(mut self, zone: Zone) -> Self {
        self.zone = Some(zone);
        self
    }
}

impl DatumSpec {
    /// A datum on `faces` by `method`.
    pub fn new(faces: &[&str], method: DatumMethod) -> Self {
        Self {
            faces: faces.iter().map(|f| f.to_string()).collect(),
            method,
            size: None,
        }
    }

    /// With the size limits of a datum feature of size (for MMB/LMB).
    pub fn with_size(mut self, size: Size) -> Self {
        self.size = Some(size);
        self
    }
}
