//! STEP exchange files (ISO 10303-21, "Part 21"): the first layer of STEP import.
//!
//! A Part 21 file is a header section and one or more data sections of *instances*:
//!
//! ```text
//! ISO-10303-21;
//! HEADER; FILE_NAME('part.stp', ...); ENDSEC;
//! DATA;
//! #10 = CARTESIAN_POINT('', (0., 0., 1.5E1));
//! #11 = DIRECTION('axis', (0., 0., 1.));
//! #20 = (BOUNDED_SURFACE() B_SPLINE_SURFACE(...) RATIONAL_B_SPLINE_SURFACE(...) ...);
//! ENDSEC;
//! END-ISO-10303-21;
//! ```
//!
//! This module reads that syntax exactly: [`lexer`] turns the text into tokens (strings with
//! `''` escapes, enumerations `.T.`, entity references `#12`, integers, reals such as `1.` and
//! `-2.5E-3`, binaries, `$` for an unset and `*` for a derived value, comments), and [`part21`]
//! parses the instances, simple (`#n = NAME(params);`) and complex (`#n = (A(..) B(..));`), into
//! an [`part21::Exchange`]: instance number → entity, with the line of each for messages. Every
//! error names the line and the instance; no input makes it panic (fuzzed in the tests).
//!
//! [`brep`] reads the boundary representation on top of it into the faces of a
//! [`crate::Model`], bounded by their loops.

pub mod brep;
mod geometry;
pub mod lexer;
pub mod part21;
mod pcurve;
mod reader;
mod sweeps;

pub use brep::{import, ImportError, ImportOptions, Imported};
pub use part21::{parse, Entity, Exchange, Instance, Value};
