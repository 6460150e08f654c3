//! The subcommands: each a thin wrapper over the core and the scenario crate.

mod bench;
mod bench_batch;
mod check;
mod plot;
mod run;
mod scenarios;
mod scheme;
mod sweep;

pub use sweep::SweepArgs;

use std::path::Path;
use std::process::ExitCode;

use crate::builtin;
use crate::cli::{Cli, Command};
use crate::error::CliError;

pub fn dispatch(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Run {
            scenario,
            out,
            quiet,
            plots,
        } => run::run(&scenario, out.as_deref(), quiet, plots),
        Command::Plot { run_dir, out } => plot::plot(&run_dir, out.as_deref()),
        Command::Check { scenario } => check::check(&scenario),
        Command::Sweep(args) => sweep::sweep(&args),
        Command::Bench { json } => bench::bench(json),
        Command::Scheme { scenario, out } => scheme::scheme(&scenario, out.as_deref()),
        Command::Scenarios { print } => scenarios::scenarios(print.as_deref()),
    }
}

/// A scenario's text and its name: a file, or else a built-in scenario.
pub struct Source {
    /// Shown in messages (the path, or the built-in name).
    pub label: String,
    /// Names the output folder.
    pub name: String,
    pub text: String,
}

pub fn load(scenario: &str) -> Result<Source, CliError> {
    let path = Path::new(scenario);
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(Source {
            label: scenario.to_owned(),
            name: path
                .file_stem()
                .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned()),
            text,
        }),
        Err(source) => match builtin::get(scenario) {
            Some(text) => Ok(Source {
                label: format!("{scenario} (built-in)"),
                name: scenario.to_owned(),
                text: text.to_owned(),
            }),
            None => Err(CliError::Read {
                name: scenario.to_owned(),
                source,
                hint: format!(
                    " (nor is it a built-in scenario: {})",
                    builtin::SCENARIOS
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }),
        },
    }
}
