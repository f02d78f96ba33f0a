//! `cas`: the computer-aided setup command line (see [`machine::cli`] for the subcommands).

use std::io::IsTerminal;
use std::process::ExitCode;

fn main() -> ExitCode {
    let stdout = std::io::stdout();
    let terminal = stdout.is_terminal();
    let mut out = stdout.lock();
    let mut err = std::io::stderr().lock();
    ExitCode::from(machine::cli::run_attached(
        std::env::args_os(),
        &mut out,
        &mut err,
        terminal,
    ))
}
