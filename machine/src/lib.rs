#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! The system the algorithms exist for (thesis Chapter 6, §7.2): a workpiece clamped anywhere on
//! the table, a touch probe measures it, the pose is computed with its reliability, and the
//! toolpath is rewritten so that the part is cut as if it were fixtured exactly.
//!
//! - [`probe::Machine`], with [`simulated::SimulatedMachine`] and [`replay::ReplayMachine`];
//! - [`plan`]: probing plans; [`pipeline::run_setup`]: the setup pipeline of thesis Fig. 6.6
//!   with stylus-radius compensation ([`pipeline::compensate`]) and adaptive probing;
//! - [`toolpath`]: G-code and CL data in the machine frame;
//! - `demo` (feature `fixtures`): `cas demo`; [`io`]: the file formats of `cas`;
//! - [`report`]: the inspection report, one self-contained HTML page with a 3-D deviation map;
//! - [`qif`]: QIF 3.0 (ISO 23952) results out, a QIF document's characteristics in;
//! - [`cli`]: the `cas` command line, one module per subcommand, runnable in-process.
//!
//! Stylus compensation: a probe triggers with the stylus center c on the offset surface of the
//! part, g⁻¹c = x + r n(x) in the model frame, and the foot point of g⁻¹c on the face is the
//! contact point x itself (for a stylus radius below the radii of curvature on its side). The
//! surface point in the machine frame is therefore y = c − r R n(foot(g⁻¹c)), with the normal
//! rotated into the machine frame by the current estimate R; the thesis's printed formula
//! applies the model-frame normal to machine coordinates. The thesis alternates compensation and
//! localization until the pose stops changing (§6.4.2); here the compensation is inside the one
//! localization: each stylus center is a measurement at offset r from its face (target x + r n,
//! residual d − r), which reaches the same fixed point (at every pose c − rRn lies on the normal
//! line of the same foot point; measured on the 50-seed study to 1.5e-13 mm) with one run instead
//! of rounds of runs. Where the stylus touches a face's edge, the offset surface is the tube of
//! radius r around the edge and the contact normal the direction from the edge to the center.
//!
#![deny(missing_docs)]

#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "fixtures")]
pub mod demo;
pub mod io;
pub mod pipeline;
pub mod plan;
pub mod probe;
pub mod replay;
pub mod report;
#[cfg(feature = "fixtures")]
pub mod simulated;
// The plots of the report; public with `fixtures` for the studies of `cargo xtask`.
pub mod qif;
#[cfg(feature = "fixtures")]
pub mod svg;
#[cfg(not(feature = "fixtures"))]
mod svg;
pub mod toolpath;
