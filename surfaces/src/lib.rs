#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! The localization problem is only as good as its home surface points (thesis §2.5): this
//! crate holds the exact surfaces they are computed on, and the model format that carries them.
//!
//! - [`Surface`]: a regular parametric surface ψ(u, v) in its local frame, with first and second
//!   derivatives, its natural unit normal, its parameter [`Domain`] (bounds, periodicity) and its
//!   symmetry subalgebra (thesis Fig. 4.1, from [`lie`]).
//! - Analytic surfaces ([`analytic`]): plane, sphere, cylinder, cone, torus, the paraboloid
//!   x² + y² = 2pz of `symmetric-localization-convergence.txt`, the even asphere, the helicoid;
//!   swept surfaces ([`swept`]): extrusion of a planar curve and surface of revolution.
//! - B-spline and NURBS curves and surfaces of any degree up to [`nurbs::MAX_DEGREE`]
//!   ([`nurbs`]), evaluated with the algorithms of The NURBS Book (basis functions with
//!   derivatives by A2.2 and the recurrence eq. 2.9; rational derivatives by the quotient rule,
//!   eq. 4.20), and global
//!   interpolation of point grids.
//! - [`Face`]: a surface placed in the model frame (an [`lie::SE3`] from local to model frame),
//!   with its outward-normal orientation (normals point out of the material), an optional
//!   parameter-box trim, a [`Role`] (finished/unfinished), a machining allowance δ (thesis
//!   eq. 4.13) and a profile tolerance t. [`Model`]: named faces, read and written in the JSON
//!   format of [`json`].
//! - Bounded faces ([`boundary`]): the edge loops of a trimmed face, the point-in-face test,
//!   the nearest boundary point, and face areas by Green's theorem ([`boundary::area`]).
//! - `step` (the default-on `step` feature): the STEP (ISO 10303-21) reader, from the
//!   exchange-file syntax through geometry and topology to a [`Model`] of bounded faces.
//! - [`catalog`]: the sample workpieces of the papers (the paraboloid patch of the paper's
//!   Table 1, a bracket, workpiece A, a turbine blade, and the partially machined parts of thesis
//!   Examples 4.3.1-4.3.2), embedded in the library.
//!
//! Geometry is f64: CAD data is double precision, and the foot-point tolerances (1e-10 mm) need
//! it. (The Lie group layer is generic and also runs in f32.)
//!
#![deny(missing_docs)]

pub mod analytic;
pub mod any;
pub mod boundary;
pub mod catalog;
pub mod error;
pub mod face;
pub mod json;
pub mod limits;
pub mod nurbs;
#[cfg(feature = "step")]
pub mod step;
pub mod surface;
pub mod swept;

pub use any::{AnySurface, CustomSurface};
pub use error::{Error, Result};
pub use face::{Face, Model, Role};
pub use surface::{Derivatives, Domain, Interval, Surface};
