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

/// The registry of the regular updates: their command-line names (the one place they are
/// spelled) and their strategies. `symmetric::Localizer` extends it with the symmetric
/// algorithms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum Regular {
    /// [`Variational`].
    Variational,
    /// [`Tangent`].
    Tangent,
    /// [`Icp`].
    Icp,
    /// [`Menq`] as printed.
    Menq,
    /// [`HongTan`].
    HongTan,
}

impl Regular {
    /// Every regular update, in the thesis's order (§2.6).
    pub const ALL: [Regular; 5] = [
        Regular::Variational,
        Regular::Tangent,
        Regular::Icp,
        Regular::Menq,
        Regular::HongTan,
    ];

    /// The command-line name.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Regular::Variational => "variational",
            Regular::Tangent => "tangent",
            Regular::Icp => "icp",
            Regular::Menq => "menq",
            Regular::HongTan => "hong-tan",
        }
    }

    /// A fresh strategy.
    pub fn strategy(&self) -> Box<dyn UpdateStrategy> {
        match self {
            Regular::Variational => Box::new(Variational),
            Regular::Tangent => Box::new(Tangent),
            Regular::Icp => Box::new(Icp),
            Regular::Menq => Box::new(Menq::default()),
            Regular::HongTan => Box::new(HongTan),
        }
    }
}

impl core::fmt::Display for Regular {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::str::FromStr for Regular {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Regular::ALL
            .into_iter()
            .find(|r| r.as_str() == s)
            .ok_or_else(|| crate::Error::UnknownAlgorithm {
                name: s.to_string(),
                expected: NAMES.join(", "),
            })
    }
}

/// The strategy of a command-line name: `variational`, `tangent`, `icp`, `menq`, `hong-tan`.
pub fn by_name(name: &str) -> Option<Box<dyn UpdateStrategy>> {
    name.parse::<Regular>().ok().map(|r| r.strategy())
}

/// The names of the regular strategies (from [`Regular::as_str`]).
pub const NAMES: [&str; 5] = {
    let mut names = [""; 5];
    let mut i = 0;
    while i < 5 {
        names[i] = Regular::ALL[i].as_str();
        i += 1;
    }
    names
};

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
