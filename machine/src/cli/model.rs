//! `cas model --list` lists the catalog models; `cas model NAME` prints one as JSON.

use super::{print, Failure, Streams};
use surfaces::catalog;

/// The arguments of `cas model`.
#[derive(clap::Args)]
pub struct Args {
    /// The catalog model to print.
    name: Option<String>,
    /// List the catalog models.
    #[arg(long)]
    list: bool,
}

/// Runs `cas model`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    if a.list {
        let mut s = String::new();
        for n in catalog::NAMES {
            s.push_str(n);
            s.push('\n');
        }
        print(io, &s)?;
        return Ok(0);
    }
    let Some(name) = a.name else {
        return Err(Failure::input("cas model: give a model name or --list"));
    };
    let json = catalog::json(&name).map_err(|e| Failure::input(e.to_string()))?;
    print(io, &format!("{json}\n"))?;
    Ok(0)
}
