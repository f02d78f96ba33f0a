//! QIF 3.0 (ANSI/DMSC QIF 3.0, ISO 23952:2020) in and out. In: a QIF document's datums and
//! characteristics as the drawing's GD&T ([`read_drawing`], `cas gdt --spec PART.qif`); a
//! results document's values ([`read_results`]). Out: one `QIFDocument` per run of
//! `cas gdt`, `cas localize`, `cas deviations`, `cas fit` (`--qif FILE`) and `cas demo`
//! (`results.qif` beside its report), for the CMM suites, SPC systems and PLM that read QIF.
//!
//! What a document holds ([`write()`], from an [`Inspection`]):
//! - `Header` (the application and its version, the command), `FileUnits` (the model's length
//!   unit: an inch model writes inches; angles in degrees);
//! - `DatumDefinitions` and `DatumReferenceFrames` (one per distinct datum reference list of the
//!   controls, with MMB/LMB as `MaterialModifier`);
//! - `Product`: the part, its `DigitalModel` (the model file, STEP or model JSON) with one
//!   `Entity` (`EntityExternalType`) per inspected face whose `EntityId` is the model's face id
//!   (`f17`: for STEP the ADVANCED_FACE instance), and the component the results refer to;
//! - `Features`: a definition, nominal, item and measurement per inspected feature (one face,
//!   or the faces a control or datum names together): planes, cylinders, spheres and other
//!   surfaces from the model's nominal geometry; the measured actuals are least-squares fits of
//!   the feature's points (`tolerance::elements`); `cas fit` writes its element as measured;
//! - `Characteristics`: a definition, nominal and item per control and size check of the
//!   specification (or of the STEP file's PMI), and per face tolerance of `cas deviations`;
//! - `Results`: the `MeasuredFeatures`, one `MeasuredPointSet` per feature (the points in the
//!   model frame, with their signed deviations where the run computed them), the
//!   `CharacteristicMeasurements` (value, bonus, PASS/FAIL, as `cas gdt --json` gives them), the
//!   pose as an `ActualTransform` and the `InspectionStatus`.
//!
//! Conventions. Coordinates are in the model (part) frame; the `ActualTransform` is the pose g
//! (model → machine, y = R x + p) with `XDirection`, `YDirection`, `ZDirection` the columns of R
//! and `Origin` p. Numbers are written in the shortest decimal text that reads back to the same
//! `f64` ([`read_results`] gives every value to the last bit). Ids are numbered in the order the
//! document is built, so a run on the same inputs writes the same ids; the `QPId` is a hash of
//! the document (a name-based UUID), stable as well. A document `cas` writes validates against
//! the QIF 3.0 schema, key and keyref constraints included (tested with `xmllint` and PyPI's
//! `xmlschema` on every kind of run).

mod characteristics;
mod document;
mod drawing;
mod error;
mod features;
mod read;
mod xml;

pub use document::{write, Inspection};
pub use drawing::{read_drawing, FaceNames};
pub use error::QifError;
pub use read::{read_results, MeasuredCharacteristic, PointSet, QifResults};
