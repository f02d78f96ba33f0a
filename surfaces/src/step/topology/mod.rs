//! The topology of a B-rep: edges ([`edges`]), loops ([`loops`]) and faces ([`face`]).

pub(crate) mod edges;
pub(crate) mod face;
pub(crate) mod loops;
