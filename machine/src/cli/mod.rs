//! The `cas` command line as a library: one module per subcommand, all output produced from
//! `Serialize` types, and [`run`] writing to any pair of streams (the binary passes stdout and
//! stderr; tests and the fuzz targets run it in-process and read what it wrote).
//!
//! - `cas demo`: the computer-aided setup on a simulated machine (module `demo`);
//! - `cas localize`: localization of measured points (module `localize`);
//! - `cas hybrid` and `cas inspect`: partially machined parts and zones (modules `hybrid`,
//!   `inspect`);
//! - `cas fit`: geometric elements with free size fitted to points (module `fit`);
//! - `cas gdt`: datum reference frames and GD&T controls (module `gdt`);
//! - `cas report`: the inspection report of a result as a self-contained HTML page (module `report`);
//! - `cas model`, `cas probe-plan`, `cas toolpath` (module `model`, `probe_plan`, `toolpath`).
//!
//! Exit status, the same policy for every subcommand (module `verdict`): 0 converged and within
//! tolerance, 2 bad input (a one-line message on stderr naming the file, line and problem), 3 out
//! of tolerance, 4 not converged or converged to a pose its residuals contradict (a warning on
//! stderr says why), always after printing the result.

mod args;
mod demo;
mod deviations;
mod fit;
mod gdt;
mod hybrid;
mod inspect;
mod localize;
mod model;
mod output;
mod probe_plan;
mod progress;
mod qif;
mod report;
mod streams;
mod toolpath;
mod verdict;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;

pub(crate) use streams::{Failure, Streams};

/// The text after `cas --help`: the pose convention and the exit-status policy (module
/// `verdict`; the README states the same).
const AFTER_HELP: &str = "Poses: a point x of the model is R x + p in the machine frame; the printed angles are yaw, pitch, roll about the fixed z, y and x axes, R = Rz(yaw)·Ry(pitch)·Rx(roll), in degrees; lengths in the model's unit (mm for STEP).

Exit status, every subcommand: 0 converged and within tolerance; 2 bad input (nothing computed); 3 out of tolerance (a failed GD&T control, a face zone beyond its tolerance, a required bound not met); 4 not converged (max_iterations, diverged, no_descent, time_limit, stopped) or converged to a pose its residuals contradict (outliers, units; a warning on stderr says which). 4 wins over 3.";

/// The command line.
#[derive(Parser)]
#[command(
    name = "cas",
    version,
    about = "Computer-aided setup: workpiece localization against exact CAD surfaces",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// One value per run: the size difference between the variants costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Print a catalog model as JSON, or list the catalog.
    Model(model::Args),
    /// The computer-aided setup on a simulated machine: a workpiece clamped at a hidden pose,
    /// probed, localized with stylus compensation, its bounds checked (adaptive probing), and
    /// its sample toolpath transformed.
    Demo(demo::Args),
    /// Plan probe points on a face: CSV of points, outward normals and approach starts (machine
    /// frame by --init, model frame without).
    ProbePlan(probe_plan::Args),
    /// Rewrite a part program (G-code, or CL data as .csv) in the machine frame of a result.
    Toolpath(toolpath::Args),
    /// Hybrid localization/envelopment of a partially machined part (thesis Fig. 4.3,
    /// Algorithm 12): fit the finished faces, keep every unfinished face's allowance, check
    /// tolerances.
    Hybrid(hybrid::Args),
    /// Form and profile zones of the finished faces after the matching localization
    /// (least squares or minimum zone).
    Inspect(inspect::Args),
    /// Localize measured points against a model.
    Localize(localize::Args),
    /// Fit a geometric element with free size (line, plane, circle, sphere, cylinder, cone,
    /// torus) to points: least squares, minimum zone, maximum inscribed or minimum
    /// circumscribed.
    Fit(fit::Args),
    /// Evaluate a GD&T specification: the datum reference frame and a result per control
    /// (exit 3 when one fails).
    Gdt(gdt::Args),
    /// Write the inspection report of a result: one self-contained HTML page with the 3-D
    /// deviation map, the pose, the bounds and a table per face.
    Report(report::Args),
    /// The deviation of every point from its face (foot point, outward normal, signed
    /// distance) at a pose, and a summary per face.
    Deviations(deviations::Args),
}

/// Runs `cas` with these arguments (the first is the program name); returns the exit status.
/// `out` is taken for a pipe or a file ([`run_attached`] when it is a terminal).
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    run_attached(args, out, err, false)
}

/// Runs `cas` as [`run`], told whether `out` is a terminal (progress lines of `--progress auto`
/// are then written for `--json` output too).
pub fn run_attached<I, T>(
    args: I,
    out: &mut dyn Write,
    err: &mut dyn Write,
    out_is_terminal: bool,
) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let text = e.render().to_string();
                if e.use_stderr() {
                    let _ = write!(err, "{text}");
                    return 2;
                }
                let _ = write!(out, "{text}");
                return 0;
            }
            // One line: clap's first line, without its "error: " prefix, with what it lists
            // under it (the missing arguments) and its tip ("a similar argument exists").
            let text = e.to_string();
            let mut lines = text.lines();
            let first = lines.next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            let mut listed = Vec::new();
            let mut tip = None;
            for l in lines {
                let t = l.trim();
                if t.starts_with("Usage:") || t.starts_with("For more information") {
                    break;
                }
                if let Some(rest) = t.strip_prefix("tip: ") {
                    tip = Some(rest.to_string());
                } else if !t.is_empty() {
                    listed.push(t.to_string());
                }
            }
            let mut line = first.trim_end_matches(':').to_string();
            if !listed.is_empty() {
                line = format!("{line}: {}", listed.join(", "));
            }
            if let Some(t) = tip {
                line = format!("{line}; {t}");
            }
            let _ = writeln!(err, "cas: {line} (see cas --help)");
            return 2;
        }
    };
    let mut io = Streams {
        out,
        err,
        out_is_terminal,
    };
    let result = match cli.command {
        Command::Model(a) => model::run(a, &mut io),
        Command::Demo(a) => demo::run(a, &mut io),
        Command::ProbePlan(a) => probe_plan::run(a, &mut io),
        Command::Toolpath(a) => toolpath::run(a, &mut io),
        Command::Hybrid(a) => hybrid::run(a, &mut io),
        Command::Inspect(a) => inspect::run(a, &mut io),
        Command::Localize(a) => localize::run(a, &mut io),
        Command::Fit(a) => fit::run(a, &mut io),
        Command::Report(a) => report::run(a, &mut io),
        Command::Gdt(a) => gdt::run(a, &mut io),
        Command::Deviations(a) => deviations::run(a, &mut io),
    };
    match result {
        Ok(code) => code,
        Err(Failure(code, message)) => {
            if !message.is_empty() {
                let _ = writeln!(io.err, "cas: {message}");
            }
            code
        }
    }
}
