//! The file formats of the `cas` command line.
//!
//! - Points CSV ([`parse_points`]): a header with the columns `x,y,z,face` and optionally
//!   `weight` (any order, case-insensitive); coordinates in the machine frame. Read by the `csv`
//!   crate: a byte-order mark, CRLF, quoted fields, `#` comment lines, blank
//!   lines and spaces around fields are accepted; anything else is an error naming the line and
//!   the column.
//! - Points without faces ([`parse_cloud`], for `cas fit`): the same CSV with `face`
//!   optional, or plain XYZ text (the NIST ATS `.ds` files).
//! - Pose JSON ([`parse_pose`], [`pose`]): any JSON object with a `transform` field, the 4×4 homogeneous
//!   matrix (rows) of the pose y = R x + p (the output of `cas localize --json` is such an
//!   object).
//!
//! A points file whose points would not fit in the memory available is refused before it is
//! read ([`budget`]).
//!
//! Coordinates beyond [`MAX_COORDINATE`] in magnitude are refused: no machine measures there, and
//! such values only come from corrupted files.

pub mod budget;
pub mod cloud;
mod error;
pub mod files;
pub mod ply;
mod points;
pub mod pose;
pub mod spec;
pub mod step;
mod table;

pub use cloud::parse_cloud;
pub use error::{check_coordinate, InputError, MAX_COORDINATE};
pub use files::PointFormat;
pub use ply::{parse_ply, write_ply};
pub use points::{parse_points, parse_scan_points};
pub use pose::{parse_pose, pose_json};
pub use spec::parse_spec;
