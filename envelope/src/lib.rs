//! # envelope (in progress)
#![deny(missing_docs)]
pub mod engine;
pub mod error;
pub mod hybrid;
pub mod lp;
pub mod strategies;
pub mod zones;
pub use error::{Error, Result};
