//! Progress of a long run on stderr: an observer of the executor that writes one line
//! (iteration, objective, the weighting level and scale, points reassigned, elapsed) once a run
//! has taken a second, then at most once a second; every iteration with `--progress always`;
//! nothing with `--progress never` or `--quiet`, nor in `auto` when the result goes to a pipe
//! as JSON (a program reads it; a person is not watching).

use localize::{Iteration, Observer};
use std::io::Write;
use std::ops::ControlFlow;
use std::time::Duration;

/// When progress lines are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ProgressArg {
    /// After the first second, once a second; silent for `--json` to a pipe.
    Auto,
    /// Every iteration, from the first.
    Always,
    /// Never.
    Never,
}

/// The progress observer of one run.
pub(crate) struct Progress<'a> {
    err: &'a mut dyn Write,
    command: &'static str,
    /// The first line once this much has elapsed; then lines this far apart.
    period: Duration,
    last: Option<Duration>,
    on: bool,
}

impl<'a> Progress<'a> {
    /// The observer for `command` (e.g. "localize") writing to `err`: `mode` as given,
    /// `quiet` silences it, `json_to_pipe` silences `auto`.
    pub(crate) fn new(
        err: &'a mut dyn Write,
        command: &'static str,
        mode: ProgressArg,
        quiet: bool,
        json_to_pipe: bool,
    ) -> Self {
        let (on, period) = match mode {
            _ if quiet => (false, Duration::ZERO),
            ProgressArg::Never => (false, Duration::ZERO),
            ProgressArg::Always => (true, Duration::ZERO),
            ProgressArg::Auto => (!json_to_pipe, Duration::from_secs(1)),
        };
        Self {
            err,
            command,
            period,
            last: None,
            on,
        }
    }
}

impl Observer for Progress<'_> {
    fn observe(&mut self, it: &Iteration) -> ControlFlow<()> {
        if !self.on {
            return ControlFlow::Continue(());
        }
        let due = match self.last {
            None => it.elapsed >= self.period,
            Some(t) => it.elapsed >= t + self.period,
        };
        if due {
            self.last = Some(it.elapsed);
            let mut line = format!(
                "cas {}: iteration {}  objective {:.6e}",
                self.command, it.k, it.objective
            );
            if let Some(s) = it.scale {
                line += &format!("  level {} (scale {s:.6})", it.level);
            }
            if it.reassigned > 0 {
                line += &format!("  {} points reassigned", it.reassigned);
            }
            if !it.accepted {
                line += "  step rejected";
            }
            line += &format!("  {:.1} s", it.elapsed.as_secs_f64());
            // A closed stderr must not stop the run: the line is lost, the result is not.
            let _ = writeln!(self.err, "{line}");
        }
        ControlFlow::Continue(())
    }
}
