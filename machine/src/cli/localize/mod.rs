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

mod args;
mod check;
mod labelled;
mod print;
mod unlabelled;

use super::streams::{Failure, Streams};
use crate::io::files::{load_model, load_scan_points};
pub use args::Args;
use check::Check;
use symmetric::Localizer;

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
