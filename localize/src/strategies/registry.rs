//! The registry of the regular updates: their names and strategies.

use super::{HongTan, Icp, Menq, Tangent, Variational};
use crate::strategy::UpdateStrategy;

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
                expected: Regular::ALL.map(|r| r.as_str()).join(", "),
            })
    }
}
