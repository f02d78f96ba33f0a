//! The five regular updates of thesis §2.6.

pub(crate) mod covariance;
pub(crate) mod hong_tan;
mod icp;
mod menq;
mod registry;
pub(crate) mod tangent;
mod variational;

pub use hong_tan::HongTan;
pub use icp::Icp;
pub use menq::Menq;
pub use registry::Regular;
pub use tangent::Tangent;
pub use variational::Variational;
