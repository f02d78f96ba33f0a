#![doc = include_str!("../README.md")]
//!
//! # The mathematics
//!
//! Localization alternates between a rigid update and the computation of the *home surface
//! points* x_i: the nearest points of the CAD faces to the transformed measurements (thesis
//! §2.5, eq. 2.20-2.22, Fig. 2.3-2.5). This crate computes them, exactly and fast.
//!
//! For a query q and a face ψ(u, v), the foot point minimizes ‖ψ(u, v) − q‖ over the face's
//! parameter box; at an interior minimum (ψ − q)·ψ_u = (ψ − q)·ψ_v = 0 (eq. 2.20).
//!
//! - Closed forms for plane, sphere, cylinder, cone, torus and paraboloid (a cubic in the
//!   meridian plane); queries on an axis or at a center, where every direction
//!   is a foot, get a valid foot and [`Status::NonUnique`], never NaN.
//! - Box-trimmed planes and cylinder patches beyond their edges: the squared distance
//!   separates into a term of u and one of v, so the nearest point of the box is the clamped
//!   parameters (for the cylinder's angle, the nearer end of its arc), also in closed form.
//! - Everything else (NURBS, extrusions, surfaces of revolution, helicoids, aspheres, and
//!   the other closed forms that land outside a trim): Newton's method with step control, an active set
//!   for the domain bounds (edges and corners), wrap-around on closed and periodic surfaces,
//!   seeded from the nearest reference points of a sampled grid found with a k-d tree
//!   ([`HomeSurface`]). Convergence is measured as the tangential residual
//!   |(ψ − q)·ψ_u| / ‖ψ_u‖ in length units.
//! - Warm starts from the previous parameters (localization calls this every iteration with
//!   nearly the same points), and a batch API over a model, parallel above a size threshold
//!   ([`ModelHoming`]).
//!
#![deny(missing_docs)]

mod batch;
pub mod bvh;
mod closed_form;
pub mod error;
pub mod foot;
mod home_surface;
mod kdtree;
mod refine;

pub use batch::ModelHoming;
pub use error::{Error, Result};
pub use foot::{FootPoint, Location, Side, Status};
pub use home_surface::HomeSurface;
