//! The `cas` command line as a library: one module per subcommand, all output produced from
//! `Serialize` types, and [`run`] writing to any pair of streams (the binary passes stdout and
//! stderr; tests and the fuzz targets run it in-process and read what it wrote).
//!
//! - `cas demo`: the computer-aided setup on a simulated machine ([`demo`]);
//! - `cas localize`: localization of measured points ([`localize`]);
//! - `cas hybrid` and `cas inspect`: partially machined parts and zones ([`hybrid`],
//!   [`inspect`]);
//! - `cas fit`: geometric elements with free size fitted to points ([`fit`]);
//! - `cas gdt`: datum reference frames and GD&T controls ([`gdt`]);
//! - `cas report`: the inspection report of a result as a self-contained HTML page ([`report`]);
//! - `cas model`, `cas probe-plan`, `cas toolpath` ([`model`], [`probe_plan`], [`toolpath`]).
//!
//! Exit status: 0 for a result (a diverged or degenerate run is a result and says so), 2 for bad
//! input (a one-line message on stderr naming the file, line and problem), 3 when a requirement
//! was not met (after printing the result).

pub mod args;
pub mod demo;
pub mod deviations;
pub mod fit;
pub mod gdt;
pub mod hybrid;
pub mod inspect;
pub mod localize;
pub mod model;
pub mod output;
pub mod probe_plan;
pub mod report;
pub mod toolpath;

use crate::io::{parse_points, parse_pose, parse_scan_points, InputError};
use ::localize::Measurement;
use clap::{Parser, Subcommand};
use lie::SE3;
use std::ffi::OsString;
use std::io::Write;
use surfaces::{catalog, Model};

/// The command line.
#[derive(Parser)]
#[command(
    name = "cas",
    version,
    about = "Computer-aided setup: workpiece localization against exact CAD surfaces"
)]
pub struct Cli {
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

/// A failure to report: exit status and one-line message.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure(pub u8, pub String);

impl Failure {
    /// Bad input: exit status 2.
    pub fn input(message: impl Into<String>) -> Self {
        Failure(2, message.into())
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure::input(e.to_string())
    }
}

/// The streams a subcommand writes to.
pub struct Streams<'a> {
    /// Results.
    pub out: &'a mut dyn Write,
    /// Progress and messages.
    pub err: &'a mut dyn Write,
}

/// Runs `cas` with these arguments (the first is the program name); returns the exit status.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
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
            // One line: clap's first line, without its "error: " prefix.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            let _ = writeln!(err, "cas: {first} (see cas --help)");
            return 2;
        }
    };
    let mut io = Streams { out, err };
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
            let _ = writeln!(io.err, "cas: {message}");
            code
        }
    }
}

/// The text of a file, or a failure naming it.
pub(crate) fn read_file(path: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| Failure::input(format!("{path}: cannot read: {e}")))
}

/// A model file (model JSON, or STEP by its extension `.step`/`.stp` with the sidecar
/// `PART.step.json` when present), or the name of a catalog model when no such file exists.
pub(crate) fn load_model(arg: &str) -> Result<Model, Failure> {
    if !std::path::Path::new(arg).exists() && catalog::NAMES.contains(&arg) {
        return Model::catalog(arg).map_err(|e| Failure::input(format!("{arg}: {e}")));
    }
    if crate::io::step::is_step(arg) {
        return Ok(load_step(arg, &surfaces::step::ImportOptions::default())?.model);
    }
    Model::from_json_str(&read_file(arg)?).map_err(|e| Failure::input(format!("{arg}: {e}")))
}

/// A STEP file and its sidecar `PART.step.json` when present.
pub(crate) fn load_step(
    path: &str,
    options: &surfaces::step::ImportOptions,
) -> Result<surfaces::step::Imported, Failure> {
    let bytes =
        std::fs::read(path).map_err(|e| Failure::input(format!("{path}: cannot read: {e}")))?;
    let side_path = format!("{path}.json");
    let side = std::path::Path::new(&side_path)
        .exists()
        .then(|| read_file(&side_path))
        .transpose()?;
    Ok(crate::io::step::read_step(
        &bytes,
        path,
        side.as_deref().map(|t| (side_path.as_str(), t)),
        options,
    )?)
}

/// A points CSV.
pub(crate) fn load_points(path: &str) -> Result<Vec<Measurement>, Failure> {
    Ok(parse_points(&read_file(path)?, path)?)
}

/// Points that may omit their face (`cas localize`): a CSV (faces optional), or a scan in XYZ or
/// PLY (no faces).
pub(crate) fn load_scan_points(
    path: &str,
    format: Option<args::FormatArg>,
) -> Result<Vec<Measurement>, Failure> {
    let unlabelled = |pts: Vec<nalgebra::Vector3<f64>>| {
        pts.into_iter()
            .map(|p| Measurement::new(p, String::new()))
            .collect()
    };
    Ok(match args::FormatArg::of(path, format) {
        args::FormatArg::Csv => parse_scan_points(&read_file(path)?, path)?,
        args::FormatArg::Xyz => unlabelled(crate::io::parse_cloud(&read_file(path)?, path, None)?),
        args::FormatArg::Ply => {
            let bytes = std::fs::read(path)
                .map_err(|e| Failure::input(format!("{path}: cannot read: {e}")))?;
            unlabelled(crate::io::parse_ply(&bytes, path)?)
        }
    })
}

/// A pose JSON (a `transform` field).
pub(crate) fn load_pose(path: &str) -> Result<SE3<f64>, Failure> {
    Ok(parse_pose(&read_file(path)?, path)?)
}

/// Writes a value as one line of JSON.
pub(crate) fn print_json<T: serde::Serialize>(
    io: &mut Streams<'_>,
    value: &T,
) -> Result<(), Failure> {
    let text = serde_json::to_string(value)
        .map_err(|e| Failure(1, format!("cannot write the result as JSON: {e}")))?;
    writeln!(io.out, "{text}").map_err(|e| Failure(1, format!("cannot write: {e}")))
}

/// Writes text.
pub(crate) fn print(io: &mut Streams<'_>, text: &str) -> Result<(), Failure> {
    write!(io.out, "{text}").map_err(|e| Failure(1, format!("cannot write: {e}")))
}
