//! Command-line values from the libraries' registries (each name is spelled once, by its enum):
//! clap's `ValueEnum` for the algorithms, the hybrid methods, the envelopment objectives and the
//! symmetry switch, so that `--help` lists them and a wrong one is a one-line error.

use clap::builder::PossibleValue;
use envelope::hybrid::Method;
use envelope::strategies::EnvelopmentObjective;
use std::sync::OnceLock;
use symmetric::Localizer;
use tolerance::elements::{ElementKind, FitMethod};

/// A `ValueEnum` over a registry enum `$inner` whose values are listed by `$all` and named by
/// `as_str`.
macro_rules! value_enum {
    ($(#[$doc:meta])* $name:ident, $inner:ty, $all:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name(pub $inner);

        impl clap::ValueEnum for $name {
            fn value_variants<'a>() -> &'a [Self] {
                static ALL: OnceLock<Vec<$name>> = OnceLock::new();
                ALL.get_or_init(|| $all.into_iter().map($name).collect())
            }
            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(PossibleValue::new(self.0.as_str()))
            }
        }
    };
}

value_enum!(
    /// `--algorithm`: every localization algorithm ([`Localizer`]).
    AlgorithmArg,
    Localizer,
    Localizer::all()
);
value_enum!(
    /// `--method`: ls or minimax ([`Method`]).
    MethodArg,
    Method,
    Method::NAMES.iter().filter_map(|n| Method::from_name(n))
);
value_enum!(
    /// `--envelopment`: balanced, surface or stock ([`EnvelopmentObjective`]).
    EnvelopmentArg,
    EnvelopmentObjective,
    EnvelopmentObjective::NAMES
        .iter()
        .filter_map(|n| n.parse::<EnvelopmentObjective>().ok())
);
value_enum!(
    /// `--element`: line, line2d, plane, circle, circle2d, sphere, cylinder, cone or torus
    /// ([`ElementKind`]).
    ElementArg,
    ElementKind,
    ElementKind::ALL
);
value_enum!(
    /// `--method` of `cas fit`: ls, minimax, inscribed or circumscribed ([`FitMethod`]).
    FitMethodArg,
    FitMethod,
    FitMethod::ALL
);

/// The model and the measured points, as every fitting subcommand takes them.
#[derive(clap::Args)]
pub struct Inputs {
    /// The model: a model JSON file, a STEP file (.step/.stp; roles, allowances and
    /// tolerances from its sidecar PART.step.json when present), or the name of a catalog
    /// model (`cas model --list`).
    #[arg(long)]
    pub model: String,
    /// The measured points (machine frame): CSV with a header naming x,y,z,face and optionally
    /// weight. `cas localize` also takes points without a face (an empty or absent face column,
    /// XYZ text, PLY, or a CSV of numbers only), assigned to their nearest face.
    #[arg(long)]
    pub points: String,
    /// A STEP assembly: only these solids (a number from `cas model info`'s list, a path of
    /// placement names, or a solid's name).
    #[arg(long, value_name = "SELECTOR")]
    pub solid: Option<String>,
    /// A STEP model: skip the faces of unsupported geometry (listed on stderr) instead of
    /// failing.
    #[arg(long)]
    pub skip_unsupported: bool,
}

/// `--symmetry`: derive G0 from the measured faces, or localize on all of SE(3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SymmetryArg {
    /// G0 from the measured faces.
    Auto,
    /// G0 = {0}: symmetric motions are reported as degenerate.
    None,
}

pub use crate::io::PointFormat as FormatArg;
