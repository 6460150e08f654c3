//! `quatcopter serve`: the world live in a browser (crates/serve), in a
//! build with the `serve` feature; without it, how to get one. The only
//! place that prints what the server does.

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::error::CliError;
use crate::pacing::PacingArgs;

/// The scenario flown when none is named (and no MAVLink vehicle is asked:
/// then the world's default vehicle, as `quatcopter mavlink` flies it).
#[cfg(feature = "serve")]
pub const DEFAULT_SCENARIO: &str = "paper-circle";

/// `quatcopter serve`'s arguments (read only in a build with the `serve`
/// feature).
#[derive(Debug)]
#[cfg_attr(not(feature = "serve"), allow(dead_code))]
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
    let world = world_for(scenario.as_deref(), !mavlink.is_empty())?;
    let config = quatcopter_serve::ServerConfig {
        world,
        folders,
        bind,
        port,
        pacing,
    };
    let served = quatcopter_serve::serve_with(config, |at| {
        println!("quatcopter serve: flying {}; open {}", at.scenario, at.url);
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

/// The world `serve` flies: the named scenario; without one, the world's
/// default vehicle when a MAVLink vehicle is asked (on the ground at home,
/// disarmed, as `quatcopter mavlink` starts it), else [`DEFAULT_SCENARIO`].
#[cfg(feature = "serve")]
fn world_for(scenario: Option<&str>, mavlink: bool) -> Result<quatcopter_world::World, CliError> {
    use quatcopter_world::World;
    if scenario.is_none() && mavlink {
        return Ok(World::default_vehicle());
    }
    let source = super::load(scenario.unwrap_or(DEFAULT_SCENARIO))?;
    let parsed = quatcopter_scenario::parse(&source.text, &source.label)?;
    Ok(World::new(
        &quatcopter_serve::catalog::name_of(&source),
        parsed,
    ))
}

#[cfg(all(test, feature = "serve"))]
mod tests {
    use super::*;

    #[test]
    fn serve_mavlink_without_a_scenario_starts_as_mavlink_does() {
        let w = world_for(None, true).unwrap();
        let mavlink = quatcopter_world::World::default_vehicle();
        assert_eq!(w.name(), mavlink.name());
        assert_eq!(w.state(0), mavlink.state(0));
        let s = w.snapshot(0, quatcopter_world::Pacing::Lockstep, false, None);
        assert!(!s.flight.armed);
        assert_eq!(s.flight.landed, quatcopter_world::LandedState::OnGround);
        assert_eq!(s.vehicle.position_i, [0.0; 3]);
        // Without MAVLink, the paper's circle, armed; a scenario named is
        // flown either way.
        assert_eq!(world_for(None, false).unwrap().name(), DEFAULT_SCENARIO);
        assert_eq!(world_for(Some("hover"), true).unwrap().name(), "hover");
    }
}

#[cfg(not(feature = "serve"))]
pub fn serve(_args: ServeArgs) -> Result<ExitCode, CliError> {
    eprintln!(
        "error: this quatcopter was built without the `serve` feature (--no-default-features), so it has no web server.\n\
         Rebuild it with the default features: cargo build --release\n\
         or run it with:  cargo run --release -- serve [SCENARIO]"
    );
    Ok(ExitCode::from(2))
}
