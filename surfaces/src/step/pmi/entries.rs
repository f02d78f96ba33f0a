//! What the PMI reader gives: the datums, tolerances and dimensions with their faces, and
//! what could not be mapped; and the names it forms.

use std::collections::BTreeSet;

/// The semantic PMI of a file ([`super::read`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct Pmi {
    /// The datums, by label.
    pub datums: Vec<PmiDatum>,
    /// The geometric tolerances, in the file's order.
    pub tolerances: Vec<PmiTolerance>,
    /// The size and location dimensions, in the file's order.
    pub dimensions: Vec<PmiDimension>,
    /// What is PMI but could not be mapped, and why.
    pub unmapped: Vec<Unmapped>,
    /// What breaks the schema: a reference to an instance the file does not define, shape
    /// aspects or datum references that contain themselves, a modifier AP242 does not know.
    /// A file with any is not valid PMI.
    pub invalid: Vec<Unmapped>,
}

impl Pmi {
    /// Whether the file has no semantic PMI at all.
    pub fn is_empty(&self) -> bool {
        self.datums.is_empty()
            && self.tolerances.is_empty()
            && self.dimensions.is_empty()
            && self.unmapped.is_empty()
            && self.invalid.is_empty()
    }
}

/// A datum of the drawing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct PmiDatum {
    /// Its label (`A`).
    pub label: String,
    /// The faces of its datum features (and of the features its datum targets lie on).
    pub faces: Vec<String>,
    /// How many datum targets establish it (0: a datum feature).
    pub targets: usize,
    /// The DATUM instance.
    pub instance: u64,
}

/// A geometric tolerance (one segment of a feature control frame).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct PmiTolerance {
    /// Its id: the instance's name when non-empty and unique among the tolerances, else `t`
    /// and the instance number.
    pub id: String,
    /// The characteristic, named as in the GD&T specification (`flatness`, `straightness`,
    /// `circularity`, `cylindricity`, `profile`, `profile_line`, `position`, `coaxiality`
    /// (also for CONCENTRICITY_TOLERANCE), `symmetry`, `parallelism`, `perpendicularity`,
    /// `angularity`, `circular_runout`, `total_runout`).
    pub characteristic: &'static str,
    /// The tolerance value, mm.
    pub value: f64,
    /// The zone's form: `width` (two parallel planes or lines: no TOLERANCE_ZONE form),
    /// `diameter` (cylindrical or circular), `spherical_diameter`, or the form's own name.
    pub zone: String,
    /// The modifiers: `mmc`, `lmc` (the material requirements), `free_state`,
    /// `tangent_plane`, `statistical_tolerance`, `each_radial_element`, … (the AP242
    /// enumeration in lower case), `all_around`, `projected`, `unequally_disposed`.
    pub modifiers: Vec<String>,
    /// The datum references in order of precedence, as written: `A`, `B(M)`, `A-B`.
    pub datums: Vec<String>,
    /// The toleranced faces.
    pub faces: Vec<String>,
    /// An unequally disposed profile's displacement (mm): how much of the zone lies outside
    /// the material.
    pub displacement: Option<f64>,
    /// A projected zone's length, mm.
    pub projected_length: Option<f64>,
    /// A tolerance per unit length or area: the unit's size (mm; two for a rectangular area).
    pub per_unit: Vec<f64>,
    /// The largest tolerance a material condition may reach (WITH_MAXIMUM_TOLERANCE), mm.
    pub maximum: Option<f64>,
    /// For the lower segment of a composite frame: the id of the upper segment.
    pub composite_of: Option<String>,
    /// The STEP entity (POSITION_TOLERANCE, …).
    pub entity: String,
    /// The instance.
    pub instance: u64,
}

/// A size or location dimension.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct PmiDimension {
    /// Its id: `d` and the instance number.
    pub id: String,
    /// What it measures: a size by its name in the file (`diameter`, `radius`, `thickness`,
    /// `spherical_diameter`, …), `angular_size`, or a location (`linear_distance`,
    /// `curved_distance`, …, `angular_location`).
    pub kind: String,
    /// The nominal value (mm, or degrees for the angular kinds); `None` when the file gives
    /// the dimension no value.
    pub nominal: Option<f64>,
    /// The upper deviation (the upper limit is nominal + plus); `None` without limits.
    pub plus: Option<f64>,
    /// The lower deviation as a positive number (the lower limit is nominal − minus).
    pub minus: Option<f64>,
    /// A fit's designation (LIMITS_AND_FITS: zone variance and grade, `H7`), when the limits
    /// are given that way.
    pub fit: Option<String>,
    /// `mm` or `deg`.
    pub unit: &'static str,
    /// The faces it applies to (a location: both ends).
    pub faces: Vec<String>,
    /// The STEP entity (DIMENSIONAL_SIZE, …).
    pub entity: String,
    /// The instance.
    pub instance: u64,
}

/// Something of the PMI that could not be mapped.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct Unmapped {
    /// Its instance.
    pub instance: u64,
    /// The instance's line in the file.
    pub line: usize,
    /// Its entity type.
    pub entity: String,
    /// Why.
    pub reason: String,
}

impl Unmapped {
    /// Instance `n`, `i`, and why.
    pub(super) fn of(n: u64, i: &crate::step::part21::Instance, reason: impl Into<String>) -> Self {
        Self {
            instance: n,
            line: i.line,
            entity: i.type_name(),
            reason: reason.into(),
        }
    }
}

/// Why a tolerance or dimension names no face: its aspect names no geometry, or only
/// construction geometry that lies on no face.
impl Pmi {
    /// A drawing read from another source than a STEP file (a QIF document's characteristics):
    /// its datums, tolerances and dimensions on the faces of a model.
    pub fn new(
        datums: Vec<PmiDatum>,
        tolerances: Vec<PmiTolerance>,
        dimensions: Vec<PmiDimension>,
    ) -> Self {
        Self {
            datums,
            tolerances,
            dimensions,
            unmapped: Vec::new(),
            invalid: Vec::new(),
        }
    }

    /// With these entries that could not be mapped.
    pub fn with_unmapped(mut self, unmapped: Vec<Unmapped>) -> Self {
        self.unmapped = unmapped;
        self
    }
}

impl PmiDatum {
    /// A datum on `faces` (no targets); `instance` is where the source defines it.
    pub fn new(label: &str, faces: Vec<String>, instance: u64) -> Self {
        Self {
            label: label.into(),
            faces,
            targets: 0,
            instance,
        }
    }
}

impl PmiTolerance {
    /// A tolerance of `characteristic` (the names of [`PmiTolerance::characteristic`]) with
    /// its value, datum references as written (`A`, `B(M)`, `A-B`) and faces; zone `width`,
    /// no modifiers. `entity` and `instance` say where the source defines it.
    pub fn new(
        id: &str,
        characteristic: &'static str,
        value: f64,
        datums: Vec<String>,
        faces: Vec<String>,
        entity: &str,
        instance: u64,
    ) -> Self {
        Self {
            id: id.into(),
            characteristic,
            value,
            zone: "width".into(),
            modifiers: Vec::new(),
            datums,
            faces,
            displacement: None,
            projected_length: None,
            per_unit: Vec::new(),
            maximum: None,
            composite_of: None,
            entity: entity.into(),
            instance,
        }
    }

    /// With this zone form (`width`, `diameter`, `spherical_diameter`).
    pub fn with_zone(mut self, zone: &str) -> Self {
        self.zone = zone.into();
        self
    }

    /// An unequally disposed profile: `outside` of the zone lies outside the material.
    pub fn with_displacement(mut self, outside: f64) -> Self {
        self.displacement = Some(outside);
        self
    }

    /// With these modifiers (`mmc`, `lmc`, `all_around`, …).
    pub fn with_modifiers(mut self, modifiers: Vec<String>) -> Self {
        self.modifiers = modifiers;
        self
    }
}

impl PmiDimension {
    /// A dimension of `kind` (`diameter`, `radius`, `linear_distance`, `angular_size`, …)
    /// with its nominal and deviations in `unit` (`mm` or `deg`) on `faces`; `entity` and
    /// `instance` say where the source defines it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        id: &str,
        kind: &str,
        (nominal, plus, minus): (Option<f64>, Option<f64>, Option<f64>),
        unit: &'static str,
        faces: Vec<String>,
        entity: &str,
        instance: u64,
    ) -> Self {
        Self {
            id: id.into(),
            kind: kind.into(),
            nominal,
            plus,
            minus,
            fit: None,
            unit,
            faces,
            entity: entity.into(),
            instance,
        }
    }
}

impl Unmapped {
    /// An entry of `entity` (at `instance`, `line` of its file) not mapped, and why.
    pub fn new(instance: u64, line: usize, entity: &str, reason: impl Into<String>) -> Self {
        Self {
            instance,
            line,
            entity: entity.into(),
            reason: reason.into(),
        }
    }
}

pub(super) fn no_face(what: &str, aspect: Option<u64>, construction: &BTreeSet<String>) -> String {
    let at = aspect.map_or(String::new(), |a| format!(" #{a}"));
    if construction.is_empty() {
        format!("{what}{at} names no face of the model (no GEOMETRIC_ITEM_SPECIFIC_USAGE of a face, an edge or the solid, in it or its components)")
    } else {
        format!(
            "{what}{at} names only construction geometry ({}) that lies on no face of the model (an axis, a thread's cylinder): the faces it stands for are not known",
            construction.iter().cloned().collect::<Vec<_>>().join(", ")
        )
    }
}

/// The snake-case form of a name in the file (`'linear distance'` → `linear_distance`).
pub(super) fn snake(s: &str) -> String {
    let mut out = String::new();
    for w in s
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
    {
        if !out.is_empty() {
            out.push('_');
        }
        out.push_str(&w.to_ascii_lowercase());
    }
    out
}
