//! The subcommands: each a thin wrapper over the core and the scenario crate.

mod bench;
mod bench_batch;
mod bench_kernel;
mod check;
mod export;
#[cfg(feature = "mavlink")]
pub mod mavlink;
mod plot;
mod run;
mod scenarios;
mod scheme;
mod serve;
mod sweep;

pub use sweep::SweepArgs;

use std::process::ExitCode;

use crate::cli::{Cli, CliCommand};
use crate::error::CliError;

pub fn dispatch(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        CliCommand::Run {
            scenario,
            out,
            quiet,
            plots,
            format,
            limits,
        } => run::run(
            &scenario,
            out.as_deref(),
            quiet,
            plots,
            &format,
            &limits.into(),
        ),
        CliCommand::Export { run_dir, to } => export::export(&run_dir, &to),
        CliCommand::Plot { run_dir, out } => plot::plot(&run_dir, out.as_deref()),
        CliCommand::Check { scenario, limits } => check::check(&scenario, &limits.into()),
        CliCommand::Sweep(args) => sweep::sweep(&args),
        CliCommand::Bench { json, plain_kernel } => bench::bench(json, plain_kernel.as_deref()),
        CliCommand::Scheme { scenario, out } => scheme::scheme(&scenario, out.as_deref()),
        CliCommand::Scenarios { print } => scenarios::scenarios(print.as_deref()),
        CliCommand::Serve {
            scenario,
            folders,
            port,
            pacing,
            bind,
            mavlink,
        } => serve::serve(serve::ServeArgs {
            scenario,
            folders,
            port,
            pacing,
            bind,
            mavlink,
        }),
        #[cfg(feature = "mavlink")]
        CliCommand::Mavlink(args) => mavlink::mavlink(args),
        #[cfg(not(feature = "mavlink"))]
        CliCommand::Mavlink { .. } => {
            eprintln!(
                "error: this quatcopter was built without the `mavlink` feature (--no-default-features), so it has no MAVLink vehicle.\n\
                 Rebuild it with the default features: cargo build --release\n\
                 or run it with:  cargo run --release -- mavlink [SCENARIO] ENDPOINT..."
            );
            Ok(ExitCode::from(2))
        }
    }
}

/// What `serve --mavlink` starts on the served world once it runs: the
/// MAVLink vehicle, kept alive while the server serves (`None`: none asked).
#[cfg(feature = "serve")]
pub type Start =
    Box<dyn FnOnce(&quatcopter_world::Handle) -> Result<Option<Box<dyn std::any::Any>>, String>>;

/// `serve --mavlink ENDPOINT…`: the endpoints checked now, and what starts
/// the vehicle on the served world.
#[cfg(feature = "serve")]
pub fn mavlink_for_serve(endpoints: &[String]) -> Result<Start, CliError> {
    #[cfg(feature = "mavlink")]
    {
        mavlink::for_serve(endpoints)
    }
    #[cfg(not(feature = "mavlink"))]
    {
        if endpoints.is_empty() {
            Ok(Box::new(|_: &quatcopter_world::Handle| Ok(None)))
        } else {
            Err(CliError::Mavlink(
                "--mavlink needs the `mavlink` feature, which this build (--no-default-features) left out: rebuild with the default features, cargo build --release".into(),
            ))
        }
    }
}

/// The scenario `scenario` names: a file, or else a built-in scenario.
pub fn load(scenario: &str) -> Result<quatcopter_files::Source, CliError> {
    load_with(scenario, &quatcopter_scenario::Limits::default())
}

/// [`load`] read within `limits.text_bytes`.
pub fn load_with(
    scenario: &str,
    limits: &quatcopter_scenario::Limits,
) -> Result<quatcopter_files::Source, CliError> {
    quatcopter_files::source::load_with_limit(scenario, limits.text_bytes).map_err(CliError::from)
}

/// The scenario `scenario` names, read and validated within `limits`.
pub fn parse(
    scenario: &str,
    limits: &quatcopter_scenario::Limits,
) -> Result<(quatcopter_files::Source, quatcopter_scenario::Scenario), CliError> {
    let source = load_with(scenario, limits)?;
    let s = quatcopter_scenario::parse_with(&source.text, &source.label, limits)?;
    Ok((source, s))
}
