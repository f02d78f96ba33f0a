//! `cas`: the computer-aided setup command line (see [`machine::cli`] for the subcommands).

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut out = std::io::stdout().lock();
    let mut err = std::io::stderr().lock();
    ExitCode::from(machine::cli::run(std::env::args_os(), &mut out, &mut err))
}
