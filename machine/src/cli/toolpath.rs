//! `cas toolpath --transform RESULT.json --in PART.nc --out PART_MACHINE.nc [--chord-tol T]
//! [--decimals D]`: a part program (G-code, or CL data as `.csv`) rewritten in the machine
//! frame of a result.

use super::streams::{Failure, Streams};
use crate::io::files::{load_pose, read_file};
use crate::toolpath::cl::transform_cl;
use crate::toolpath::gcode::transform_gcode;
use crate::toolpath::ToolpathOptions;

/// The arguments of `cas toolpath`.
#[derive(clap::Args)]
pub struct Args {
    /// A JSON object with a `transform` field (e.g. the output of cas localize --json).
    #[arg(long)]
    transform: String,
    /// The program in the model frame.
    #[arg(long = "in")]
    input: String,
    /// Where to write the program in the machine frame.
    #[arg(long)]
    out: String,
    /// Chordal tolerance of linearized arcs (program units).
    #[arg(long, default_value_t = 0.001)]
    chord_tol: f64,
    /// Decimals of the coordinates written.
    #[arg(long, default_value_t = 4)]
    decimals: usize,
}

/// Runs `cas toolpath`.
pub fn run(a: Args, _io: &mut Streams<'_>) -> Result<u8, Failure> {
    let options = ToolpathOptions::new(a.chord_tol, a.decimals);
    options.validate().map_err(|e| {
        Failure::input(format!(
            "--{} {}: {}",
            e.option.replace('_', "-").replace("tolerance", "tol"),
            e.value,
            e.reason
        ))
    })?;
    let pose = load_pose(&a.transform)?;
    let text = read_file(&a.input)?;
    let result = if a.input.to_ascii_lowercase().ends_with(".csv") {
        transform_cl(&text, &pose, &options)
    } else {
        transform_gcode(&text, &pose, &options)
    }
    .map_err(|e| Failure::input(format!("{}: {e}", a.input)))?;
    std::fs::write(&a.out, result)
        .map_err(|e| Failure::input(format!("{}: cannot write: {e}", a.out)))?;
    Ok(0)
}
