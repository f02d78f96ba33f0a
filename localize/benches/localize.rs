//! Benchmarks (placeholder until the localize benches are written).
fn main() {}
