//! `quatcopter mavlink [SCENARIO] ENDPOINT…`: the simulated quadcopter as a
//! MAVLink vehicle (PX4's dialect), flown live until interrupted. A thin
//! wrapper: the world engine flies it, `quatcopter-mavlink` speaks
//! MAVLink; see docs/mavlink.md.

use std::process::ExitCode;
use std::time::Duration;

use quatcopter_core::environment::geodetic::Origin;
use quatcopter_mavlink::{Endpoint, MavlinkVehicle, VehicleConfig};
use quatcopter_world::{Engine, Options, Pacing, World};

use crate::error::CliError;
use crate::pacing::PacingArgs;

const AFTER_HELP: &str = "\
Examples:
  quatcopter mavlink udpout://127.0.0.1:14540 udpout://127.0.0.1:14550
      a vehicle on the ground at PX4 SITL's home, streaming to a MAVSDK
      script (14540) and QGroundControl (14550), as PX4 SITL does
  quatcopter mavlink udpin://0.0.0.0:14550 --speed 10
      listen; answer whoever connects; ten times faster than real time
  quatcopter mavlink paper-circle tcpin://127.0.0.1:5760
      fly the paper's circle (armed, as the scenario says) over TCP

ENDPOINT: udpout://HOST:PORT sends to a listener (and answers it),
udpin://HOST:PORT listens and answers whoever sends, tcpin://HOST:PORT
accepts TCP connections. Give as many as needed. Without SCENARIO the
vehicle (PX4 SIH's generic quad) waits disarmed on the ground at home.";

/// `quatcopter mavlink`'s arguments.
#[derive(Debug, clap::Args)]
#[command(after_help = AFTER_HELP)]
pub struct MavlinkArgs {
    /// An optional scenario (a file or a built-in name), then one or more
    /// MAVLink endpoints.
    #[arg(required = true, num_args = 1.., value_name = "[SCENARIO] ENDPOINT")]
    args: Vec<String>,
    #[command(flatten)]
    pacing: PacingArgs,
    /// The vehicle's MAVLink system id (1-255).
    #[arg(long, default_value_t = 1)]
    system_id: u8,
    /// The vehicle's MAVLink component id (1: PX4's autopilot).
    #[arg(long, default_value_t = 1)]
    component_id: u8,
    /// The geodetic point of the local origin (home): LAT,LON,ALT in
    /// degrees and m above mean sea level [default: PX4 SITL's,
    /// 47.397742,8.545594,488].
    #[arg(long, value_name = "LAT,LON,ALT", allow_hyphen_values = true)]
    home: Option<String>,
}

fn bad(message: String) -> CliError {
    CliError::Mavlink(message)
}

/// `--home LAT,LON,ALT`.
fn home(arg: Option<&str>) -> Result<Origin, CliError> {
    let Some(arg) = arg else {
        let g = Origin::PX4_SITL;
        return Origin::new(g.latitude, g.longitude, g.altitude).map_err(bad);
    };
    let parts: Vec<&str> = arg.split(',').map(str::trim).collect();
    let [lat, lon, alt] = parts[..] else {
        return Err(bad(format!(
            "--home `{arg}`: give LAT,LON,ALT (degrees, degrees, m above mean sea level), e.g. 47.397742,8.545594,488"
        )));
    };
    let num = |what: &str, s: &str| -> Result<f64, CliError> {
        s.parse::<f64>()
            .map_err(|_| bad(format!("--home `{arg}`: {what} `{s}` is not a number")))
    };
    Origin::new(
        num("latitude", lat)?,
        num("longitude", lon)?,
        num("altitude", alt)?,
    )
    .map_err(|e| bad(format!("--home `{arg}`: {e}")))
}

pub fn mavlink(args: MavlinkArgs) -> Result<ExitCode, CliError> {
    let (scenario, endpoints) = match args.args.split_first() {
        Some((first, rest)) if !first.contains("://") => (Some(first.as_str()), rest),
        _ => (None, &args.args[..]),
    };
    if endpoints.is_empty() {
        return Err(bad(
            "give at least one MAVLink endpoint after the scenario, e.g. udpout://127.0.0.1:14540"
                .into(),
        ));
    }
    let endpoints: Vec<Endpoint> = endpoints
        .iter()
        .map(|e| e.parse::<Endpoint>().map_err(bad))
        .collect::<Result<_, _>>()?;
    if args.system_id == 0 {
        return Err(bad(
            "--system-id must be in 1..=255 (0 is broadcast), got 0".into(),
        ));
    }
    let origin = home(args.home.as_deref())?;
    let pacing = args.pacing.pacing()?;
    let world = match scenario {
        Some(s) => {
            let source = super::load(s)?;
            let parsed = quatcopter_scenario::parse(&source.text, &source.label)?;
            World::new(&source.name, parsed)
        }
        // The world's default vehicle, on the ground at home, disarmed.
        None => World::default_vehicle(),
    };
    let engine = Engine::spawn(
        world,
        Options {
            pacing,
            running: true,
            frame_interval: Duration::from_millis(5),
        },
    )
    .map_err(|e| bad(e.to_string()))?;
    let vehicle = MavlinkVehicle::start(
        engine.handle(),
        VehicleConfig {
            endpoints: endpoints.clone(),
            system_id: args.system_id,
            component_id: args.component_id,
            origin,
        },
    )
    .map_err(bad)?;
    let g = origin.point();
    let clock = match pacing {
        Pacing::Lockstep => "lockstep (MAV_CMD_USER_1 advances it)".to_owned(),
        Pacing::Fastest => "as fast as it computes".to_owned(),
        Pacing::RealTime { speed } => format!("real time x {speed}"),
    };
    println!(
        "quatcopter MAVLink vehicle: system {}, component {}, {}; home {:.7}, {:.7}, {} m; {clock}",
        args.system_id,
        args.component_id,
        scenario.map_or("on the ground, disarmed".to_owned(), |s| format!(
            "flying {s}"
        )),
        g.latitude,
        g.longitude,
        g.altitude
    );
    for (e, a) in endpoints.iter().zip(vehicle.local_addrs()) {
        println!("  {e} (bound {a})");
    }
    println!("Ctrl-C to stop.");
    loop {
        std::thread::sleep(Duration::from_secs(3600));
    }
}

/// `serve --mavlink ENDPOINT…`: the endpoints checked now, and what
/// starts the vehicle (system 1, component 1, PX4 SITL's home) on the served
/// world once it runs. No endpoints: nothing.
#[cfg(feature = "serve")]
pub fn for_serve(endpoints: &[String]) -> Result<super::Start, CliError> {
    let endpoints: Vec<Endpoint> = endpoints
        .iter()
        .map(|e| e.parse::<Endpoint>().map_err(bad))
        .collect::<Result<_, _>>()?;
    let origin = home(None)?;
    Ok(Box::new(move |live: &quatcopter_world::Handle| {
        if endpoints.is_empty() {
            return Ok(None);
        }
        let vehicle = MavlinkVehicle::start(
            live.clone(),
            VehicleConfig {
                endpoints: endpoints.clone(),
                system_id: 1,
                component_id: 1,
                origin,
            },
        )?;
        for (e, a) in endpoints.iter().zip(vehicle.local_addrs()) {
            println!("  MAVLink vehicle (system 1) on {e} (bound {a})");
        }
        Ok(Some(Box::new(vehicle) as Box<dyn std::any::Any>))
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_parses_and_names_what_is_wrong() {
        let o = home(Some("10.5, -20.25, 100")).unwrap().point();
        assert_eq!((o.latitude, o.longitude, o.altitude), (10.5, -20.25, 100.0));
        for (bad, says) in [
            ("1,2", "LAT,LON,ALT"),
            ("x,2,3", "latitude `x`"),
            ("95,0,0", "latitude must"),
        ] {
            let e = home(Some(bad)).unwrap_err().to_string();
            assert!(e.contains(says) && e.contains(bad), "{e}");
        }
    }
}
