//! The five regular updates of thesis §2.6.

pub(crate) mod hong_tan;
mod icp;
mod menq;
pub(crate) mod tangent;
mod variational;

pub use hong_tan::HongTan;
pub use icp::Icp;
pub use menq::Menq;
pub use tangent::Tangent;
pub use variational::Variational;

use crate::strategy::{Correspondences, UpdateStrategy};
use nalgebra::{Matrix3, Vector3};

/// The strategy of a command-line name: `variational`, `tangent`, `icp`, `menq`, `hong-tan`.
pub fn by_name(name: &str) -> Option<Box<dyn UpdateStrategy>> {
    Some(match name {
        "variational" => Box::new(Variational),
        "tangent" => Box::new(Tangent),
        "icp" => Box::new(Icp),
        "menq" => Box::new(Menq::default()),
        "hong-tan" => Box::new(HongTan),
        _ => return None,
    })
}

/// The names of the regular strategies.
pub const NAMES: [&str; 5] = ["variational", "tangent", "icp", "menq", "hong-tan"];

/// Weighted centroids ȳ (machine) and x̄ (model) and W = Σ w (y − ȳ)(x − x̄)ᵀ (thesis eq. 2.9).
pub(crate) fn cross_covariance(
    c: &Correspondences<'_>,
) -> (Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
    let ybar = c.centroid(c.measured);
    let xbar = c.centroid(c.feet);
    let mut w = Matrix3::zeros();
    for ((y, x), wi) in c.measured.iter().zip(c.feet).zip(c.weights) {
        w += (y - ybar) * (x - xbar).transpose() * *wi;
    }
    (ybar, xbar, w)
}
