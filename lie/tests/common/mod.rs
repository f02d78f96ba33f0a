//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub use lie::test_utils::Rng;
