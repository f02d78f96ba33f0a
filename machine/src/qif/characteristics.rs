//! The characteristics of a document: a control or size check of the GD&T specification (or
//! a face's profile tolerance of `cas deviations`), with its QIF definition (the tolerance),
//! nominal, item and measurement (the value, bonus and verdict as `cas gdt --json` gives them).

use super::features::ids;
use super::xml::Xml;
use tolerance::gdt::{Characteristic as Kind, Modifier};

/// The ids of a characteristic's four QIF aspects.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct CharacteristicIds {
    pub definition: u64,
    pub nominal: u64,
    pub item: u64,
    pub measurement: u64,
}

/// What the drawing allows.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Limits {
    /// A geometric tolerance: the zone, the material condition (features of size), the datum
    /// reference frame (an index into the document's frames), the zone's shape, the basic
    /// angle of an angularity control (degrees), and the part of a profile zone outside the
    /// material when it is not equally disposed.
    Geometric {
        tolerance: f64,
        modifier: Option<Modifier>,
        frame: Option<usize>,
        zone: Zone,
        angle: Option<f64>,
        outside: Option<f64>,
    },
    /// A size: the nominal and its deviations (limits nominal + plus, nominal − minus).
    Size { nominal: f64, plus: f64, minus: f64 },
}

/// The shape of a tolerance zone where the QIF type asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Zone {
    /// Between two planes (or lines).
    Planar,
    /// A cylinder about an axis.
    Cylindrical,
    /// A sphere about a point.
    Spherical,
}

/// One characteristic with its result.
pub(super) struct Characteristic {
    /// The QIF type prefix (`Flatness`, `Position`, `SurfaceProfile`, `Diameter`, …).
    pub qif: &'static str,
    /// The id in the specification (the control's or size check's id, or the face's).
    pub name: String,
    /// The feature (an index into the document's features).
    pub feature: usize,
    /// The tolerance.
    pub limits: Limits,
    /// The measured value.
    pub value: f64,
    /// The smallest and largest value (a size's two envelopes).
    pub range: Option<(f64, f64)>,
    /// The bonus tolerance (MMC/LMC), when a modifier applies.
    pub bonus: Option<f64>,
    /// Further values of the result, written as attributes named `cas.<name>`.
    pub values: Vec<(&'static str, f64)>,
    /// Texts of the result (a note), attributes `cas.<name>`.
    pub texts: Vec<(&'static str, String)>,
    /// The verdict.
    pub pass: bool,
    /// The ids.
    pub ids: CharacteristicIds,
}

/// The QIF type prefix of a characteristic.
pub(super) fn qif_name(k: Kind) -> &'static str {
    match k {
        Kind::Flatness => "Flatness",
        Kind::Straightness => "Straightness",
        Kind::Circularity => "Circularity",
        Kind::Cylindricity => "Cylindricity",
        Kind::Parallelism => "Parallelism",
        Kind::Perpendicularity => "Perpendicularity",
        Kind::Angularity => "Angularity",
        Kind::Position => "Position",
        Kind::Coaxiality => "Coaxiality",
        Kind::Profile => "SurfaceProfile",
        Kind::CircularRunout => "CircularRunout",
        Kind::TotalRunout => "TotalRunout",
        _ => "UserDefinedAttribute",
    }
}

/// QIF's material condition.
pub(super) fn material(m: Option<Modifier>) -> &'static str {
    match m {
        Some(Modifier::Mmc) => "MAXIMUM",
        Some(Modifier::Lmc) => "LEAST",
        Some(Modifier::Rfs) => "REGARDLESS",
        _ => "NONE",
    }
}

/// Whether the QIF type carries a material condition and a zone shape (orientation and
/// location); `required` when the schema demands the material condition.
fn orientation_or_location(qif: &str) -> bool {
    matches!(
        qif,
        "Parallelism" | "Perpendicularity" | "Angularity" | "Position"
    )
}

/// Whether the QIF measurement type has a `Bonus`.
fn has_bonus(qif: &str) -> bool {
    matches!(
        qif,
        "Flatness"
            | "Straightness"
            | "Parallelism"
            | "Perpendicularity"
            | "Angularity"
            | "Position"
    )
}

impl Characteristic {
    /// `CharacteristicDefinitions` entry; `frames` gives the QIF id of a frame index.
    pub fn write_definition(&self, x: &mut Xml, frames: &dyn Fn(usize) -> u64) {
        x.open(
            &format!("{}CharacteristicDefinition", self.qif),
            &[("id", self.ids.definition.to_string())],
        );
        match &self.limits {
            Limits::Size {
                nominal: _,
                plus,
                minus,
            } => {
                x.open("Tolerance", &[]);
                x.leaf_num("MaxValue", *plus);
                x.leaf_num("MinValue", -*minus);
                x.leaf("DefinedAsLimit", "false");
                x.close();
            }
            Limits::Geometric {
                tolerance,
                modifier,
                frame,
                zone,
                outside,
                ..
            } => {
                x.leaf_num("ToleranceValue", *tolerance);
                if let Some(o) = outside.filter(|_| self.qif == "SurfaceProfile") {
                    // QIF's outer disposition: 0 inside the material … the tolerance outside.
                    x.leaf_num("OuterDisposition", o);
                }
                if let Some(f) = frame {
                    x.leaf("DatumReferenceFrameId", &frames(*f).to_string());
                }
                if self.qif == "Straightness" {
                    if modifier.is_some() {
                        x.leaf("MaterialCondition", material(*modifier));
                    }
                    x.open("ZoneShape", &[]);
                    x.empty(if *zone == Zone::Cylindrical {
                        "DiametricalZone"
                    } else {
                        "NonDiametricalZone"
                    });
                    x.close();
                } else if self.qif == "Coaxiality" {
                    x.open("ZoneShape", &[]);
                    x.empty("DiametricalZone");
                    x.close();
                } else if orientation_or_location(self.qif) {
                    x.leaf("MaterialCondition", material(*modifier));
                    x.open("ZoneShape", &[]);
                    match (self.qif, zone) {
                        ("Position", Zone::Cylindrical) => x.empty("DiametricalZone"),
                        ("Position", Zone::Spherical) => x.empty("SphericalZone"),
                        ("Position", Zone::Planar) => x.empty("NonDiametricalZone"),
                        (_, Zone::Cylindrical) => x.empty("DiametricalZone"),
                        _ => x.empty("PlanarZone"),
                    }
                    x.close();
                } else if modifier.is_some() {
                    x.leaf("MaterialCondition", material(*modifier));
                }
            }
        }
        x.close();
    }

    /// `CharacteristicNominals` entry; `feature` is the feature's nominal id.
    pub fn write_nominal(&self, x: &mut Xml, feature: u64) {
        x.open(
            &format!("{}CharacteristicNominal", self.qif),
            &[("id", self.ids.nominal.to_string())],
        );
        x.leaf(
            "CharacteristicDefinitionId",
            &self.ids.definition.to_string(),
        );
        ids(x, "FeatureNominalIds", [feature]);
        x.leaf("Name", &self.name);
        match &self.limits {
            Limits::Size { nominal, .. } => x.leaf_num("TargetValue", *nominal),
            Limits::Geometric { angle: Some(a), .. } => x.leaf_num("Angle", *a),
            _ => {}
        }
        x.close();
    }

    /// `CharacteristicItems` entry; `feature` is the feature's item id.
    pub fn write_item(&self, x: &mut Xml, feature: u64) {
        x.open(
            &format!("{}CharacteristicItem", self.qif),
            &[("id", self.ids.item.to_string())],
        );
        x.leaf("Name", &self.name);
        ids(x, "FeatureItemIds", [feature]);
        x.leaf("CharacteristicNominalId", &self.ids.nominal.to_string());
        x.close();
    }

    /// `CharacteristicMeasurements` entry; `feature` is the feature's measurement id.
    pub fn write_measurement(&self, x: &mut Xml, feature: u64) {
        x.open(
            &format!("{}CharacteristicMeasurement", self.qif),
            &[("id", self.ids.measurement.to_string())],
        );
        let n = self.values.len() + self.texts.len();
        if n > 0 {
            x.open("Attributes", &[("n", n.to_string())]);
            for (k, v) in &self.values {
                let t = x.num(*v, k);
                x.leaf_with(
                    "AttributeD1",
                    &[("name", format!("cas.{k}")), ("value", t)],
                    "",
                );
            }
            for (k, v) in &self.texts {
                x.leaf_with(
                    "AttributeStr",
                    &[("name", format!("cas.{k}")), ("value", v.clone())],
                    "",
                );
            }
            x.close();
        }
        x.open("Status", &[]);
        x.leaf(
            "CharacteristicStatusEnum",
            if self.pass { "PASS" } else { "FAIL" },
        );
        x.close();
        x.leaf("CharacteristicItemId", &self.ids.item.to_string());
        ids(x, "FeatureMeasurementIds", [feature]);
        x.leaf_num("Value", self.value);
        if let Some((lo, hi)) = self.range {
            x.leaf_num("MaxValue", hi);
            x.leaf_num("MinValue", lo);
        }
        // QIF has a bonus for the characteristics a material condition applies to.
        if let Some(b) = self.bonus.filter(|_| has_bonus(self.qif)) {
            x.leaf_num("Bonus", b);
        }
        x.close();
    }
}
