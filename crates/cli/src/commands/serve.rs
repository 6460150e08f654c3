//! `quatcopter serve`: the world live in a browser (crates/serve), in a
//! build with the `serve` feature; without it, how to get one. The only
//! place that prints what the server does.

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::cli::PacingArgs;
use crate::error::CliError;

/// The scenario flown when none is named (and no MAVLink vehicle is asked:
/// then the world's default vehicle, as `quatcopter mavlink` flies it).
#[cfg(feature = "serve")]
pub const DEFAULT_SCENARIO: &str = "paper-circle";

/// `quatcopter serve`'s arguments.
#[derive(Debug)]
pub struct ServeArgs {
    pub scenario: Option<String>,
    pub folders: Vec<PathBuf>,
    pub port: u16,
    pub pacing: PacingArgs,
    pub bind: IpAddr,
    pub mavlink: Vec<String>,
}

#[cfg(feature = "serve")]
pub fn serve(args: ServeArgs) -> Result<ExitCode, CliError> {
    use quatcopter_world::World;

    let ServeArgs {
        scenario,
        mut folders,
        port,
        pacing,
        bind,
        mavlink,
    } = args;
    let start = super::mavlink_for_serve(&mavlink)?;
    let pacing = match pacing.pacing() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    // A folder given first is a scenario folder, not the scenario.
    let scenario = match scenario {
        Some(s) if std::path::Path::new(&s).is_dir() => {
            folders.insert(0, PathBuf::from(s));
            None
        }
        other => other,
    };
    let world = match scenario.as_deref() {
        // A MAVLink vehicle and no scenario: the world's default vehicle,
        // on the ground at home, disarmed (as `quatcopter mavlink` starts).
        None if !mavlink.is_empty() => World::default_vehicle(),
        named => {
            let source = super::load(named.unwrap_or(DEFAULT_SCENARIO))?;
            let parsed = quatcopter_scenario::parse(&source.text, &source.label)?;
            World::new(&quatcopter_serve::catalog::name_of(&source), parsed)
        }
    };
    let config = quatcopter_serve::Config {
        world,
        folders,
        bind,
        port,
        pacing,
    };
    let served = quatcopter_serve::serve_with(config, |at| {
        println!(
            "quatcopter serve: flying {}; open {}",
            at.scenario, at.url
        );
        if at.loopback {
            println!(
                "  listening on {}, this machine only (--bind ADDR to serve others)",
                at.addr
            );
        } else {
            println!(
                "  listening on {}: reachable from other machines, with no authentication",
                at.addr
            );
        }
        let vehicle = start(at.live)?;
        println!("  the JSON API: docs/live-api.md; stop with Ctrl-C");
        Ok(vehicle)
    });
    match served {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e @ quatcopter_serve::ServeError::Bind { .. }) => {
            let in_use = matches!(&e, quatcopter_serve::ServeError::Bind { source, .. }
                if source.kind() == std::io::ErrorKind::AddrInUse);
            let hint = if in_use {
                " (another server has it: pick another --port, or --port 0 for any free one)"
            } else {
                ""
            };
            eprintln!("error: {e}{hint}");
            Ok(ExitCode::from(1))
        }
        Err(e) => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(1))
        }
    }
}

#[cfg(not(feature = "serve"))]
pub fn serve(_args: ServeArgs) -> Result<ExitCode, CliError> {
    eprintln!(
        "error: this quatcopter was built without the `serve` feature (the web server is optional, to keep the default build quick).\n\
         Rebuild it with: cargo build --release --features serve\n\
         or run it with:  cargo run --release --features serve -- serve [SCENARIO]"
    );
    Ok(ExitCode::from(2))
}
