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

use std::process::ExitCode;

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

/// The scenario `scenario` names: a file, or else a built-in scenario.
pub fn load(scenario: &str) -> Result<quatcopter_files::Source, CliError> {
    quatcopter_files::source::load(scenario).map_err(|e| CliError::Files(e.into()))
}
