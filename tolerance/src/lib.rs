//! # tolerance (in progress)
#![deny(missing_docs)]
pub mod error;
pub mod quantiles;
pub mod reliability;
pub use error::{Error, Result};
pub use reliability::{reliability, Bounds, CovarianceRegion, Reliability};
