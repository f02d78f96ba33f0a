//! [`Localizer`]: every localization algorithm of the workspace by its command-line name — the
//! regular updates of `localize` ([`localize::Regular`]) and the symmetric algorithms
//! ([`Algorithm`]). Each name is spelled once, by its own enum; this registry joins them.

use crate::update::Algorithm;
use localize::Regular;

/// A localization algorithm: a regular update or a symmetric one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Localizer {
    /// A regular update on SE(3).
    Regular(Regular),
    /// A symmetric algorithm on SE(3)/G0.
    Symmetric(Algorithm),
}

impl Localizer {
    /// Every algorithm: the regular updates, then the symmetric ones.
    pub fn all() -> impl Iterator<Item = Localizer> {
        Regular::ALL
            .into_iter()
            .map(Localizer::Regular)
            .chain(Algorithm::ALL.into_iter().map(Localizer::Symmetric))
    }

    /// Every command-line name, in the order of [`Localizer::all`].
    pub fn names() -> Vec<&'static str> {
        Self::all().map(|a| a.as_str()).collect()
    }

    /// The command-line name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Localizer::Regular(r) => r.as_str(),
            Localizer::Symmetric(a) => a.as_str(),
        }
    }
}

impl core::fmt::Display for Localizer {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::str::FromStr for Localizer {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Self::all().find(|a| a.as_str() == s).ok_or_else(|| {
            crate::Error::Localize(localize::Error::UnknownAlgorithm {
                name: s.to_string(),
                expected: Self::names().join(", "),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_back_to_its_algorithm_and_names_are_unique() {
        let names = Localizer::names();
        assert_eq!(names.len(), 9);
        for a in Localizer::all() {
            assert_eq!(a.as_str().parse::<Localizer>().unwrap(), a);
        }
        let mut sorted = names.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len());
        let e = "hongtan".parse::<Localizer>().unwrap_err().to_string();
        assert!(e.contains("hong-tan") && e.contains("sfsl"), "{e}");
    }
}
