//! `cas localize --model M --points P.csv [--algorithm A] [--init POSE.json] [--global]
//! [--max-iterations N] [--tolerance δ] [--json] [--contact-face F [--table-height Z]]
//! [--ball-radius α] [--symmetry auto|none] [--confidence C] [--require-translation D]
//! [--require-rotation-deg A] [--robust KERNEL[:SCALE] [--robust-constant C]] [--trim F]
//! [--max-distance D] [--lock MOTIONS [--lock-frame F]] [--time-limit S] [--format csv|xyz|ply]
//! [--report R.html]`: localizes measured points (in 2.5D with a contact face; on
//! SE(3)/G0 with tsl, fsl, stsl, sfsl). With `--confidence` the result gains the error bounds
//! (`reliability`) and the tolerance zones of the finished faces (`faces`); a requirement that
//! a bound exceeds makes the exit status 3. With `--robust`, `--trim` or `--max-distance` the fit is
//! robust (the executor's weighting stage, [`localize::weighting`]): the result gains `robust`
//! (kernel, scale, scale_path, rounds, kept, outliers, weights), `outliers` (indices), and the
//! bounds are those of the kept points with their robust weights. Points without a face add
//! `assignment` (the face of every point). `--lock z,rx,ry [--lock-frame model|machine]` keeps
//! motions fixed (`lock`); `--time-limit S` stops the fit with status `time_limit`. Every
//! algorithm takes every option: one run of the executor, one status. Progress goes to stderr
//! (`--progress`, `--quiet`); a converged fit its residuals contradict (outliers pulling a
//! least-squares fit, points in other units than the model) gains `warnings` (also on stderr)
//! and exits 4, as a run that did not converge; out of tolerance (a bound beyond a requirement,
//! a face zone beyond its tolerance) exits 3.

mod args;
mod check;
mod fit;
mod print;

use super::progress::Progress;
use super::streams::{Failure, Streams};
use super::verdict;
use crate::cli::output::RobustJson;
use crate::io::files::{import_options, load_model, load_scan_points};
pub use args::Args;
use check::Check;
use localize::{LockFrame, Problem};
use print::{page, qif, report_all, Extras};
use symmetric::Localizer;

/// Runs `cas localize`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let check = Check::from_args(&a)?;
    let algorithm = a.algorithm.0;
    if !matches!(algorithm, Localizer::Symmetric(_)) && a.ball_radius.is_some() {
        return Err(Failure::input(format!(
            "--ball-radius applies to the symmetric algorithms fsl and sfsl, not '{algorithm}'"
        )));
    }
    let options = check::run_options(&a)?;
    let model = load_model(
        &a.input.model,
        &import_options(a.input.solid.as_deref(), a.input.skip_unsupported),
    )?;
    let measurements = load_scan_points(&a.input.points, a.format)?;
    let problem = Problem::new(model, &measurements)
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let fitted = {
        let mut progress = Progress::new(
            &mut *io.err,
            "localize",
            a.progress,
            a.quiet,
            a.json && !io.out_is_terminal,
        );
        fit::fit(&a, &problem, &options, &mut progress)?
    };
    let result = &fitted.result;
    let weighted = options.weighting.is_some();
    let warnings =
        verdict::localization_warnings(&problem, result, !weighted && !a.accept_outliers);
    // The bounds are formed on the points as the fit ended: each at its face (the assignment
    // of points without one) with its final weight (the kept points of a robust fit).
    let bounds_problem = problem
        .labelled_as(&result.faces, weighted.then_some(&result.weights[..]))
        .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
    let g0 = match (&fitted.symmetric, a.symmetry) {
        (Some(_), crate::cli::args::SymmetryArg::None) => {
            lie::Subalgebra::trivial(problem.length_scale())
                .map_err(|e| Failure::input(e.to_string()))?
        }
        _ => bounds_problem.symmetry().clone(),
    };
    let extra = check.evaluate(&bounds_problem, result, &g0, options.lock.as_ref())?;
    let kept = result.weights.iter().filter(|w| **w > 0.0).count();
    let robust = options.weighting.as_ref().map(|w| RobustJson {
        kernel: w.kernel.map(|k| k.as_str()),
        scale: result.scale().unwrap_or(0.0),
        scale_path: &result.scale_path,
        rounds: result.scale_path.len(),
        kept,
        outliers: &result.outliers,
        weights: &result.weights,
        bounds_from: "the kept points with their robust weights (treated as known)",
    });
    let lock = options.lock.as_ref().map(|l| {
        let frame = match l.frame {
            LockFrame::Machine => "machine",
            _ => "model",
        };
        (a.lock.as_slice(), frame)
    });
    let unlabelled = !problem.unlabelled().is_empty();
    let extras = Extras {
        check: extra.as_ref(),
        robust,
        assignment: unlabelled.then(|| problem.model()),
        search: fitted.search.as_ref(),
        lock,
        warnings: &warnings,
    };
    report_all(io, result, a.json, fitted.symmetric.as_ref(), extras)?;
    // The text carries its warnings; beside a JSON document they go to stderr too.
    if a.json && !a.quiet {
        for w in &warnings {
            let _ = writeln!(io.err, "cas localize: warning: {w}");
        }
    }
    page(&a, &problem, result, extra.as_ref(), io)?;
    qif(&a, &problem, result, extra.as_ref())?;
    Ok(verdict::exit_status(
        verdict::settled(result.status) && warnings.is_empty(),
        check.within(extra.as_ref()),
    ))
}
