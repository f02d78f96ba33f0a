//! STEP exchange files (ISO 10303-21, "Part 21") as the faces of a [`crate::Model`].
//!
//! The reader flows one way, each layer using only those below it:
//!
//! 1. syntax: [`part21`] parses the text (its lexer turns it into tokens) into an
//!    [`Exchange`] of instances;
//! 2. instances: a reader gives typed access to their parameters (references, numbers,
//!    points in millimetres, unit directions, placements), the file's units are read;
//! 3. geometry: the curves of edges, the surfaces of faces (sweeps and offsets too), the
//!    pcurves, the parameters of a point of a surface;
//! 4. topology: edges, loops (closed, as polygons in the surface's parameters) and faces
//!    (bounded, with their areas);
//! 5. model: the faces of every solid and shell as a [`crate::Model`] ([`import`]), with their
//!    ids, types and areas ([`Imported`]);
//! 6. PMI: the drawing's semantic GD&T (datums, tolerances, dimensions) on those faces
//!    ([`pmi`], [`Imported::pmi`]).
//!
//! Every layer returns the one error type, [`ImportError`], defined at the bottom.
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
//! This module reads that syntax exactly: a lexer turns the text into tokens (strings with
//! `''` escapes, enumerations `.T.`, entity references `#12`, integers, reals such as `1.` and
//! `-2.5E-3`, binaries, `$` for an unset and `*` for a derived value, comments), and [`part21`]
//! parses the instances, simple (`#n = NAME(params);`) and complex (`#n = (A(..) B(..));`), into
//! an [`part21::Exchange`]: instance number → entity, with the line of each for messages. Every
//! error names the line and the instance; no input makes it panic (fuzzed in the tests).
//!
//! [`import`] reads the boundary representation on top of it into the faces of a
//! [`crate::Model`], bounded by their loops.

mod assembly;
mod error;
mod geometry;
mod lexer;
mod model;
pub mod part21;
pub mod pmi;
mod reader;
mod topology;
mod units;

pub use error::ImportError;
pub use model::{import, ImportOptions, Imported, Solid};
pub use part21::{parse, Entity, Exchange, Instance, Value};
pub use pmi::Pmi;
