//! # `machine`: the computer-aided setup system
//!
//! This crate will hold the machine and probe abstraction, the simulated machine, probing plans,
//! stylus-radius compensation and toolpath transformation (thesis Chapter 6). It now holds the
//! file formats of the `cas` command line ([`io`]: measured points as CSV, poses as JSON) and the
//! `cas` binary itself (`cas model`, `cas localize`).
//!
//! ## Example
//! ```
//! let text = "# probed on the bracket\nx,y,z,face\n1,2,3,base-top\n4,5,6,bore\n";
//! let points = machine::io::parse_points(text, "points.csv")?;
//! assert_eq!(points.len(), 2);
//! assert_eq!(points[1].face, "bore");
//! # Ok::<(), machine::io::InputError>(())
//! ```
#![deny(missing_docs)]

pub mod io;
pub mod pipeline;
pub mod plan;
pub mod probe;
pub mod replay;
pub mod simulated;
