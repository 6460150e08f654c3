//! `quatcopter serve`: the live session in a browser (crates/serve), in a
//! build with the `serve` feature; without it, how to get one.

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::error::CliError;

/// The scenario flown when none is named.
#[cfg(feature = "serve")]
pub const DEFAULT_SCENARIO: &str = "paper-circle";

#[cfg(feature = "serve")]
pub fn serve(
    scenario: Option<&str>,
    mut folders: Vec<PathBuf>,
    port: u16,
    speed: &str,
    bind: IpAddr,
    mavlink: &[String],
) -> Result<ExitCode, CliError> {
    let start = super::mavlink_for_serve(mavlink)?;
    let pacing = match quatcopter_serve::pacing(speed) {
        Ok(p) => p,
        Err(message) => {
            eprintln!("error: {message}");
            return Ok(ExitCode::from(2));
        }
    };
    // A folder given first is a scenario folder, not the scenario.
    let scenario = match scenario {
        Some(s) if std::path::Path::new(s).is_dir() => {
            folders.insert(0, PathBuf::from(s));
            DEFAULT_SCENARIO
        }
        Some(s) => s,
        None => DEFAULT_SCENARIO,
    };
    let source = super::load(scenario)?;
    let parsed = quatcopter_scenario::parse(&source.text, &source.label)?;
    let name = quatcopter_serve::catalog::name_of(&source);
    let config = quatcopter_serve::Config {
        scenario: (name, parsed),
        folders,
        bind,
        port,
        pacing,
    };
    match quatcopter_serve::serve_with(config, start) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(1))
        }
    }
}

#[cfg(not(feature = "serve"))]
pub fn serve(
    _scenario: Option<&str>,
    _folders: Vec<PathBuf>,
    _port: u16,
    _speed: &str,
    _bind: IpAddr,
    _mavlink: &[String],
) -> Result<ExitCode, CliError> {
    eprintln!(
        "error: this quatcopter was built without the `serve` feature (the web server is optional, to keep the default build quick).\n\
         Rebuild it with: cargo build --release --features serve\n\
         or run it with:  cargo run --release --features serve -- serve [SCENARIO]"
    );
    Ok(ExitCode::from(2))
}
