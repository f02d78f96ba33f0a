//! `cas demo [--workpiece NAME] [--seed S] [--noise SIGMA] [--stylus-radius R] [--out DIR]
//! [--json]`: the computer-aided setup on a simulated machine, with its report and plots.

use super::streams::{print, print_json, Failure, Streams};
use crate::demo::{report_json, report_text, run_demo, write_outputs, DemoOptions};
use crate::pipeline::{Stage, StageObserver};
use std::fmt::Write as _;

/// The arguments of `cas demo`.
#[derive(clap::Args)]
pub struct Args {
    /// The catalog workpiece.
    #[arg(long, default_value = "turbine-blade")]
    workpiece: String,
    /// The seed of the hidden pose, the operator's guess and the noise.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Probe noise σ (mm).
    #[arg(long, default_value_t = 0.002)]
    noise: f64,
    /// Stylus ball radius (mm).
    #[arg(long, default_value_t = 1.0)]
    stylus_radius: f64,
    /// Directory for report.json, deviations.svg, convergence.svg and the toolpath.
    #[arg(long, default_value = "cas-demo-out")]
    out: String,
    /// Print report.json on stdout instead of the readable report.
    #[arg(long)]
    json: bool,
}

/// Progress on stderr, a line per stage.
struct Progress<'a, 'b>(&'a mut Streams<'b>);

impl StageObserver for Progress<'_, '_> {
    fn stage(&mut self, s: &Stage) {
        let _ = std::io::Write::write_fmt(
            self.0.err,
            format_args!(
                "cas demo: {:<12} done: {} points, {:.1} ms\n",
                s.name,
                s.points,
                s.seconds * 1e3
            ),
        );
    }
}

/// Runs `cas demo`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let options = DemoOptions {
        workpiece: a.workpiece,
        seed: a.seed,
        noise: a.noise,
        stylus_radius: a.stylus_radius,
        ..DemoOptions::default()
    };
    let run = run_demo(&options, Some(&mut Progress(io))).map_err(|e| match e {
        crate::pipeline::SetupError::BadOption(option, reason) => Failure::input(format!(
            "--{} {}: {reason}",
            option.replace(' ', "-"),
            match option {
                "noise" => surfaces::limits::short(options.noise),
                "stylus radius" => surfaces::limits::short(options.stylus_radius),
                _ => options.workpiece.clone(),
            }
        )),
        other => Failure::input(other.to_string()),
    })?;
    let files = write_outputs(&run, &options, std::path::Path::new(&a.out))
        .map_err(|e| Failure::input(format!("{}: cannot write: {e}", a.out)))?;
    if a.json {
        print_json(io, &report_json(&run, &options))?;
    } else {
        let mut s = report_text(&run, &options);
        for f in files {
            let _ = writeln!(s, "  wrote {}", f.display());
        }
        print(io, &s)?;
    }
    Ok(0)
}
