//! `cas localize --model M --points P.csv [--algorithm A] [--init POSE.json] [--global]
//! [--max-iterations N] [--tolerance δ] [--json] [--contact-face F [--table-height Z]]
//! [--ball-radius α] [--symmetry auto|none] [--confidence C] [--require-translation D]
//! [--require-rotation-deg A] [--robust KERNEL[:SCALE] [--robust-constant C]] [--trim F]
//! [--max-distance D] [--format csv|xyz|ply] [--report R.html]`: localizes measured points (in 2.5D with a contact face; on
//! SE(3)/G0 with tsl, fsl, stsl, sfsl). With `--confidence` the result gains the error bounds
//! (`reliability`) and the tolerance zones of the finished faces (`faces`); a requirement that
//! a bound exceeds makes the exit status 3. With `--robust`, `--trim` or `--max-distance` the fit is
//! robust ([`localize::robust`]): the result gains `robust` (kernel, scale, rounds, kept,
//! outliers, weights), `outliers` (indices), and the bounds are those of the kept points with
//! their robust weights. Points without a face add `assignment` (the face of every point).

mod check;
mod labelled;
mod print;
mod unlabelled;

use super::args::{AlgorithmArg, SymmetryArg};
use super::streams::{Failure, Streams};
use crate::io::files::{load_model, load_scan_points};
use check::Check;
use symmetric::Localizer;

/// The arguments of `cas localize`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: super::args::Inputs,
    /// The update strategy.
    #[arg(long, default_value = "hong-tan")]
    algorithm: AlgorithmArg,
    /// Symmetric localization (tsl, fsl, stsl, sfsl): the ball radius α of the
    /// ball-constrained step, in model units (the largest RMS displacement of the points per
    /// iteration); with fsl it gives FSL with bound constraints. Default for sfsl: half the
    /// RMS distance of the points from their centroid.
    #[arg(long, allow_hyphen_values = true)]
    ball_radius: Option<f64>,
    /// Symmetric localization: `auto` derives G0 from the measured faces; `none` localizes on
    /// all of SE(3) and reports the symmetric motions as degenerate.
    #[arg(long, value_enum, default_value = "auto")]
    symmetry: SymmetryArg,
    /// Report the reliability of the result at this confidence (0 < C < 1, e.g. 0.99): the
    /// thesis's F-test bounds and the covariance bounds of the translation and rotation
    /// errors, and the least-squares tolerance zones of the finished faces.
    #[arg(long)]
    confidence: Option<f64>,
    /// Exit with status 3 (after printing the result) when a translation bound exceeds this
    /// (model units); implies --confidence 0.99 unless given.
    #[arg(long)]
    require_translation: Option<f64>,
    /// Exit with status 3 (after printing the result) when a rotation bound exceeds this
    /// (degrees); implies --confidence 0.99 unless given.
    #[arg(long)]
    require_rotation_deg: Option<f64>,
    /// Initial pose: a JSON object with a `transform` field (4×4 rows).
    #[arg(long)]
    init: Option<String>,
    /// Global localization from the starts of thesis Table 2.1 and an SO(3) cover.
    #[arg(long)]
    global: bool,
    /// Maximum number of iterations.
    #[arg(long)]
    max_iterations: Option<usize>,
    /// δ1: stop when the relative decrease of the objective falls below it.
    #[arg(long)]
    tolerance: Option<f64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// 2.5D localization (thesis Chapter 5): the plane face resting on the table; the
    /// algorithm must then be variational, tangent or hong-tan.
    #[arg(long)]
    contact_face: Option<String>,
    /// The machine z of the table surface, for 2.5D localization.
    #[arg(long, default_value_t = 0.0)]
    table_height: f64,
    /// Also write the inspection report of the result to this HTML file (as `cas report`).
    #[arg(long)]
    report: Option<String>,
    /// Robust estimation by iteratively reweighted least squares with this M-estimator,
    /// `KERNEL[:SCALE]`: huber, cauchy, tukey or geman-mcclure, with the scale s in model units
    /// (default: the MAD of the residuals each round), e.g. `tukey:0.01` (regular algorithms).
    #[arg(long)]
    robust: Option<String>,
    /// The kernel's tuning constant c (default: 1.345, 2.3849, 4.6851, 2.0).
    #[arg(long, allow_hyphen_values = true)]
    robust_constant: Option<f64>,
    /// Keep this fraction (0 < f ≤ 1) of the points with the smallest distances (partial
    /// overlap).
    #[arg(long, allow_hyphen_values = true)]
    trim: Option<f64>,
    /// Exclude the points farther than this from their faces (a distance gate).
    #[arg(long, allow_hyphen_values = true)]
    max_distance: Option<f64>,
    /// The points file's format (default: from its extension; .ply and .xyz/.asc scans have no
    /// faces, and each point is assigned to its nearest face).
    #[arg(long, value_enum)]
    format: Option<super::args::FormatArg>,
}

/// Runs `cas localize`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let check = Check::from_args(&a)?;
    let algorithm = a.algorithm.0;
    let symmetric_algorithm = match algorithm {
        Localizer::Symmetric(s) => Some(s),
        _ => None,
    };
    if symmetric_algorithm.is_none() && a.ball_radius.is_some() {
        return Err(Failure::input(format!(
            "--ball-radius applies to the symmetric algorithms fsl and sfsl, not '{algorithm}'"
        )));
    }
    if symmetric_algorithm.is_some()
        && (a.robust.is_some() || a.trim.is_some() || a.max_distance.is_some())
    {
        return Err(Failure::input(format!(
            "--algorithm {algorithm}: robust estimation (--robust, --trim, --max-distance) runs with the regular algorithms (variational, tangent, icp, menq, hong-tan)"
        )));
    }
    if symmetric_algorithm.is_some() && (a.global || a.contact_face.is_some()) {
        return Err(Failure::input(format!(
            "--algorithm {algorithm}: symmetric localization does not take --global or --contact-face; use a regular algorithm (variational, tangent, icp, menq, hong-tan) for those"
        )));
    }
    let model = load_model(&a.input.model)?;
    let measurements = load_scan_points(&a.input.points, a.format)?;
    if measurements.iter().any(|m| m.face.is_empty()) {
        return unlabelled::run(&a, &model, &measurements, &check, io);
    }
    labelled::run(&a, model, &measurements, &check, io)
}
