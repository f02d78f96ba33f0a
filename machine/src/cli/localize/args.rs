//! The arguments of `cas localize`.

use crate::cli::args::{AlgorithmArg, SymmetryArg};

/// The frame of a DOF lock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum LockFrameArg {
    /// The model frame.
    Model,
    /// The machine frame.
    Machine,
}

/// The arguments of `cas localize`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub(super) input: crate::cli::args::Inputs,
    /// The update strategy.
    #[arg(long, default_value = "hong-tan")]
    pub(super) algorithm: AlgorithmArg,
    /// Symmetric localization (tsl, fsl, stsl, sfsl): the ball radius α of the
    /// ball-constrained step, in model units (the largest RMS displacement of the points per
    /// iteration); with fsl it gives FSL with bound constraints. Default for sfsl: half the
    /// RMS distance of the points from their centroid.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) ball_radius: Option<f64>,
    /// Symmetric localization: `auto` derives G0 from the measured faces; `none` localizes on
    /// all of SE(3) and reports the symmetric motions as degenerate.
    #[arg(long, value_enum, default_value = "auto")]
    pub(super) symmetry: SymmetryArg,
    /// Report the reliability of the result at this confidence (0 < C < 1, e.g. 0.99): the
    /// thesis's F-test bounds and the covariance bounds of the translation and rotation
    /// errors, and the least-squares tolerance zones of the finished faces.
    #[arg(long)]
    pub(super) confidence: Option<f64>,
    /// Exit with status 3 (after printing the result) when a translation bound exceeds this
    /// (model units); implies --confidence 0.99 unless given.
    #[arg(long)]
    pub(super) require_translation: Option<f64>,
    /// Exit with status 3 (after printing the result) when a rotation bound exceeds this
    /// (degrees); implies --confidence 0.99 unless given.
    #[arg(long)]
    pub(super) require_rotation_deg: Option<f64>,
    /// Initial pose: a JSON object with a `transform` field (4×4 rows).
    #[arg(long)]
    pub(super) init: Option<String>,
    /// Global localization from the starts of thesis Table 2.1 and an SO(3) cover.
    #[arg(long)]
    pub(super) global: bool,
    /// Maximum number of iterations.
    #[arg(long)]
    pub(super) max_iterations: Option<usize>,
    /// δ1: stop when the relative decrease of the objective falls below it.
    #[arg(long)]
    pub(super) tolerance: Option<f64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub(super) json: bool,
    /// 2.5D localization (thesis Chapter 5): the plane face resting on the table; the
    /// algorithm must then be variational, tangent or hong-tan.
    #[arg(long)]
    pub(super) contact_face: Option<String>,
    /// The machine z of the table surface, for 2.5D localization.
    #[arg(long, default_value_t = 0.0)]
    pub(super) table_height: f64,
    /// Also write the inspection report of the result to this HTML file (as `cas report`).
    #[arg(long)]
    pub(super) report: Option<String>,
    /// Also write the result as a QIF 3.0 document (a feature per face with its points and
    /// residuals, the pose as the actual transform, the status and bounds as attributes).
    #[arg(long, value_name = "FILE")]
    pub(super) qif: Option<String>,
    /// Robust estimation by iteratively reweighted least squares with this M-estimator,
    /// `KERNEL[:SCALE]`: huber, cauchy, tukey or geman-mcclure, with the scale s in model units
    /// (default: the MAD of the residuals at each level; a given scale is reached by annealing from
    /// the residuals' spread), e.g. `tukey:0.01`. Every algorithm takes it.
    #[arg(long)]
    pub(super) robust: Option<String>,
    /// The kernel's tuning constant c (default: 1.345, 2.3849, 4.6851, 2.0).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) robust_constant: Option<f64>,
    /// Keep this fraction (0 < f ≤ 1) of the points with the smallest distances (partial
    /// overlap).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) trim: Option<f64>,
    /// Exclude the points farther than this from their faces (a distance gate).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) max_distance: Option<f64>,
    /// Constrained best fit (a DOF lock): keep these motions fixed, a comma-separated list of
    /// x, y, z (translations) and rx, ry, rz (rotations about the axes) of --lock-frame, e.g.
    /// `--lock z,rx,ry` for a part resting on a table. The locked motions are reported as
    /// fixed (`lock`), and the bounds are formed in the free ones.
    #[arg(long, value_delimiter = ',')]
    pub(super) lock: Vec<String>,
    /// The frame of --lock: `model` (the motions of the part about its own axes and origin) or
    /// `machine` (along and about the machine axes through the machine origin).
    #[arg(long, value_enum, default_value = "model")]
    pub(super) lock_frame: LockFrameArg,
    /// Stop the fit after this many seconds with status `time_limit` (the last accepted pose is
    /// reported).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) time_limit: Option<f64>,
    /// Progress lines on stderr (iteration, objective, weighting level, elapsed): `auto`
    /// once a run has taken a second, then once a second (silent for --json to a pipe);
    /// `always` every iteration; `never`.
    #[arg(long, value_enum, default_value = "auto")]
    pub(super) progress: crate::cli::progress::ProgressArg,
    /// Keep a plain least-squares fit whose residuals look like outliers (a face with real form
    /// error among exact ones): no warning and no exit status 4 for it (the units check stays).
    #[arg(long)]
    pub(super) accept_outliers: bool,
    /// No progress lines and no warnings on stderr (the JSON keeps its `warnings`; the exit
    /// status is unchanged).
    #[arg(long)]
    pub(super) quiet: bool,
    /// The points file's format (default: from its extension; .ply and .xyz/.asc scans have no
    /// faces, and each point is assigned to its nearest face).
    #[arg(long, value_enum)]
    pub(super) format: Option<crate::cli::args::FormatArg>,
}
