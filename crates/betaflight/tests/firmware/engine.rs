//! The session on the world engine's thread, as `serve --betaflight` runs
//! it: the scenario's stick script arms it, the firmware's own state
//! (MSP) in the snapshots, RC channels from a front end take over, and RC
//! lost brings Betaflight's failsafe.

use std::time::{Duration, Instant};

use quatcopter_betaflight::session::{self, Waits};
use quatcopter_core::environment::geodetic::Origin;
use quatcopter_world::{Command, Engine, Options, Pacing, Snapshot, World};

use crate::rig::{exclusive, firmware};

/// Waits (at most `wall` s) for a snapshot that `done` accepts.
fn until(
    live: &quatcopter_world::Handle,
    wall: f64,
    what: &str,
    done: impl Fn(&Snapshot) -> bool,
) -> std::sync::Arc<Snapshot> {
    let t0 = Instant::now();
    let mut s = live.latest();
    while !done(&s) {
        assert!(
            t0.elapsed().as_secs_f64() < wall,
            "{what}: not within {wall} s; last: t = {:.2} s, {:?}",
            s.time,
            s.outside
        );
        s = live.wait_newer(s.version, Duration::from_millis(200));
    }
    s
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn the_engine_flies_the_script_then_a_front_ends_rc() {
    let _one = exclusive();
    let text = format!(
        "{}\n{}",
        include_str!("px4-sih-quad.toml").replace("dt = 0.000125", "dt = 0.001"),
        "[betaflight]\ncli = [\"set p_roll = 90\", \"set d_roll = 60\", \"set p_pitch = 90\", \"set d_pitch = 60\"]\n\
         [[betaflight.sticks]]\nat = 4.0\narm = true\nangle = true\n"
    );
    let scenario = quatcopter_scenario::parse(&text, "engine.toml").unwrap();
    let g = Origin::PX4_SITL;
    let origin = Origin::new(g.latitude, g.longitude, g.altitude).unwrap();
    let wall0 = Instant::now();
    let s = session::start(&firmware(), scenario.betaflight(), origin, Waits::default())
        .expect("the session starts");
    let world = World::new("engine", scenario).flown_from_outside();
    let engine = Engine::spawn_piloted(
        world,
        Options {
            pacing: Pacing::Fastest,
            ..Options::default()
        },
        Box::new(s.pilot),
    )
    .unwrap();
    let live = engine.handle();
    // The script arms it at 4 s; MSP says so in the snapshot.
    let armed = until(&live, 60.0, "armed by the script", |s| {
        s.outside.as_ref().is_some_and(|o| o.armed == Some(true))
    });
    let o = armed.outside.as_ref().unwrap();
    assert!(o.modes.iter().any(|m| m == "ANGLE"), "{:?}", o.modes);
    assert!(o.arming_disabled.is_empty(), "{:?}", o.arming_disabled);
    println!(
        "[engine] armed by the stick script, seen at t = {:.2} s ({:.1} s wall from start): modes {:?}",
        armed.time,
        wall0.elapsed().as_secs_f64(),
        o.modes
    );
    // A front end's RC takes over: throttle up, it climbs.
    live.request(Command::RcChannels {
        channels: vec![1500, 1500, 1800, 1500, 2000, 2000],
    })
    .unwrap();
    let up = until(&live, 30.0, "a climb on the front end's throttle", |s| {
        s.vehicle.position_i[2] > 2.0
    });
    assert_eq!(
        &up.outside.as_ref().unwrap().rc[..6],
        &[1500, 1500, 1800, 1500, 2000, 2000]
    );
    // Out of range: refused, naming the channel; the flight goes on.
    let e = live
        .request(Command::RcChannels {
            channels: vec![1500, 3000],
        })
        .unwrap_err();
    assert_eq!(e.field, "channels[1]");
    // RC lost: Betaflight's failsafe disarms it.
    let lost_at = live.latest().time;
    live.request(Command::RcChannels {
        channels: vec![0; 16],
    })
    .unwrap();
    let down = until(&live, 60.0, "disarmed by the failsafe", |s| {
        s.outside.as_ref().is_some_and(|o| o.armed == Some(false))
    });
    let o = down.outside.as_ref().unwrap();
    println!(
        "[engine] RC lost at t = {lost_at:.2} s: disarmed, seen at +{:.2} s, arming disabled by {:?}; {:.1} s simulated in {:.1} s wall from start",
        down.time - lost_at,
        o.arming_disabled,
        down.time,
        wall0.elapsed().as_secs_f64()
    );
    assert!(
        o.arming_disabled
            .iter()
            .any(|f| f == "FAILSAFE" || f == "RXLOSS"),
        "{:?}",
        o.arming_disabled
    );
    assert!(o.error.is_none());
    engine.shutdown();
    drop(s.sitl);
}
