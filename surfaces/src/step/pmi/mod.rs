//! The semantic PMI of an AP242 file: the drawing's datums, geometric tolerances and
//! dimensions, each with the model faces it applies to.
//!
//! AP242 (ISO 10303-242, with the CAx-IF recommended practices for the representation and
//! presentation of PMI) states the drawing's GD&T as instances:
//!
//! - a *shape aspect* (SHAPE_ASPECT, COMPOSITE_SHAPE_ASPECT, ALL_AROUND_SHAPE_ASPECT,
//!   DATUM_FEATURE, …) names a feature of the part; GEOMETRIC_ITEM_SPECIFIC_USAGE and
//!   ITEM_IDENTIFIED_REPRESENTATION_USAGE tie it to the B-rep items it is (ADVANCED_FACEs, or
//!   edges, points, axes), and SHAPE_ASPECT_RELATIONSHIP to its components: the faces of an
//!   aspect are its own and its components';
//! - a DATUM (its label `A`) is established by datum features or datum targets related to it;
//!   a DATUM_SYSTEM lists DATUM_REFERENCE_COMPARTMENTs in order of precedence, each a datum
//!   (or a common datum `A-B` of DATUM_REFERENCE_ELEMENTs) with its modifiers (MMB, LMB, …);
//! - a GEOMETRIC_TOLERANCE subtype (FLATNESS_TOLERANCE, POSITION_TOLERANCE, …), simple or as a
//!   complex instance with GEOMETRIC_TOLERANCE_WITH_DATUM_REFERENCE, …_WITH_MODIFIERS,
//!   …_WITH_DEFINED_UNIT, UNEQUALLY_DISPOSED_GEOMETRIC_TOLERANCE, has a magnitude (a length
//!   measure with its unit) and the shape aspect it tolerances; a TOLERANCE_ZONE gives the
//!   zone's form (cylindrical, spherical), a PROJECTED_ZONE_DEFINITION its projection, a
//!   GEOMETRIC_TOLERANCE_RELATIONSHIP `composite` the lower segment of a composite frame;
//! - a DIMENSIONAL_SIZE (of one aspect) or DIMENSIONAL_LOCATION (between two), angular ones too,
//!   has its value in a SHAPE_DIMENSION_REPRESENTATION (nominal, or upper and lower limits)
//!   reached through DIMENSIONAL_CHARACTERISTIC_REPRESENTATION, and its limits in a
//!   PLUS_MINUS_TOLERANCE.
//!
//! [`read`] turns them into a [`Pmi`]: values in millimetres (angles in degrees), whatever the
//! file's units; faces by their pinned ids. What it cannot map is listed in [`Pmi::unmapped`]
//! with the instance and the reason, never dropped; what breaks the schema (a reference to an
//! instance the file does not define, aspects or datum references containing themselves, a
//! modifier AP242 does not have) in [`Pmi::invalid`].
//!
//! NIST's CTC 01: a flatness of 0.2 on datum A's face, two positions to A|B|C.
//! ```
//! use surfaces::step::{import, parse, ImportOptions};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/pmi/nist_ctc_01_asme1_ap242-e1.stp");
//! let text = std::fs::read_to_string(path)?;
//! let imported = import(&parse(&text)?, "ctc01", &ImportOptions::default())?;
//! let pmi = &imported.pmi;
//! let flat = pmi.tolerances.iter().find(|t| t.characteristic == "flatness").unwrap();
//! let a = pmi.datums.iter().find(|d| d.label == "A").unwrap();
//! assert_eq!((flat.value, &flat.faces), (0.2, &a.faces));
//! let positions = pmi.tolerances.iter().filter(|t| t.characteristic == "position");
//! assert!(positions.clone().count() == 2 && positions.into_iter().all(|t| t.datums == ["A", "B", "C"]));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod aspects;
mod construction;
mod dimensions;
mod entries;
mod tolerances;
mod validity;
mod values;

use super::part21::Exchange;
use crate::face::Model;
use std::collections::HashMap;

pub use entries::{Pmi, PmiDatum, PmiDimension, PmiTolerance, Unmapped};

/// Reads the semantic PMI of `x` on the faces of `model`, imported from it: `instances`
/// gives each face's ADVANCED_FACE instance (as [`super::Imported::instances`]). Faces not
/// imported (another solid selected) are not named.
pub fn read(x: &Exchange, model: &Model, instances: &[u64]) -> Pmi {
    let mut faces: HashMap<u64, Vec<String>> = HashMap::new();
    for (f, n) in model.faces().iter().zip(instances) {
        faces.entry(*n).or_default().push(f.id().to_string());
    }
    let construction = construction::Construction::new(x, model, instances);
    let graph = aspects::Graph::new(x, &faces, construction);
    let mut pmi = Pmi::default();
    let units = values::Units::of(x);
    tolerances::datums(&graph, &mut pmi);
    tolerances::tolerances(&graph, &units, &mut pmi);
    dimensions::dimensions(&graph, &units, &mut pmi);
    pmi.invalid = validity::check(x);
    pmi
}
