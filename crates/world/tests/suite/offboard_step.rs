//! Issue 20's MAVSDK sequence flown through the world, with its commands at
//! the simulated instants a MAVSDK script's would reach the vehicle at
//! `--speed` 1, 4 and 10: the default vehicle on the ground, take off to
//! 5 m, a three-waypoint mission ending at (0, 6, −5) NED, then offboard:
//! stream (0, 0, −5) NED, start, and (5, 0, −5) NED — steps of 6 m and then
//! 7.8 m, with a quarter turn of yaw (the setpoints face north, the vehicle
//! east).
//!
//! A script's messages reach the vehicle at wall instants; at `--speed S`
//! an interval of δ wall seconds is δ·S simulated ones, so the stream's
//! timing (MAVSDK resends the setpoint at 20 Hz of wall time, and sends the
//! second setpoint about a millisecond after the first) is all that changes
//! with the speed. The autopilot must then fly the same flight at each:
//! like PX4's position controller (a tilt limit, vertical thrust first,
//! a far setpoint approached at a bounded speed; `docs/conventions.md`) it
//! holds its altitude within 0.3 m through the steps. Without the limits
//! (main before issue 20) the same sequence sagged 0.9 m at real time and
//! went into the ground at ×4 through MAVSDK.

use nalgebra::Vector3;
use quatcopter_world::{
    Command, FlightMode, LandedState, MissionItem, ParamValue, Setpoint, World,
};

/// ENU of a NED point.
fn ned(n: f64, e: f64, d: f64) -> [f64; 3] {
    [e, n, -d]
}

/// MAVSDK's yaw 0° (north), in quatcopter's yaw (ENU: 0 is east).
const NORTH: f64 = core::f64::consts::FRAC_PI_2;

/// What a flight of the sequence showed.
#[derive(Debug, Clone, Copy)]
struct Flown {
    /// The largest drop below 5 m from the take-off's end on, m.
    worst_drop: f64,
    /// When offboard started, s.
    offboard_start: f64,
    /// The time from offboard's start to within 0.2 m of (5, 0, −5) NED, s.
    arrival: f64,
    /// Where the vehicle is 10 s after offboard started.
    end: Vector3<f64>,
    /// The largest tilt during offboard, rad.
    worst_tilt: f64,
}

fn ok(w: &mut World, c: Command) {
    if let Err(e) = w.apply(c) {
        panic!("{e}");
    }
}

fn drop_below(w: &World) -> f64 {
    5.0 - w.run().state().position_i.z
}

/// Ticks until `done` (checked every `poll` s of simulated time, as a
/// script polls telemetry), at most `limit` s; the worst drop below 5 m
/// while `watch`.
fn fly_until(
    w: &mut World,
    poll: f64,
    limit: f64,
    watch: bool,
    worst: &mut f64,
    mut done: impl FnMut(&World) -> bool,
) {
    let dt = w.dt();
    let every = (poll / dt).round().max(1.0) as u64;
    let t0 = w.time();
    let mut k = 0_u64;
    loop {
        if k.is_multiple_of(every) && done(w) {
            return;
        }
        assert!(
            w.time() - t0 < limit,
            "not done after {limit} s: {:?}",
            w.mode()
        );
        assert!(w.tick(), "the run ended: {:?}", w.run().status());
        if watch {
            *worst = worst.max(drop_below(w));
        }
        k += 1;
    }
}

fn ticks(w: &World, seconds: f64) -> u64 {
    (seconds / w.dt()).round() as u64
}

/// The sequence at `--speed speed` on `world` (the default vehicle, or a
/// variant of it).
fn fly(mut w: World, speed: f64) -> Flown {
    // What a wall interval of a script is, in simulated seconds.
    let wall = |s: f64| s * speed;
    let poll = wall(0.02);
    let mut worst = 0.0_f64;
    ok(
        &mut w,
        Command::SetParameter {
            name: "takeoff_altitude".into(),
            value: ParamValue::Number(5.0),
        },
    );
    ok(&mut w, Command::Arm);
    ok(&mut w, Command::Takeoff { altitude: None });
    fly_until(&mut w, poll, 30.0, false, &mut worst, |w| {
        (w.run().state().position_i.z - 5.0).abs() < 0.2
            && w.snapshot(0, quatcopter_world::Pacing::Lockstep, false, None)
                .flight
                .landed
                == LandedState::InAir
    });
    let waypoint = |n: f64, e: f64| MissionItem::Waypoint {
        position: ned(n, e, -5.0),
        hold: 0.0,
        acceptance_radius: Some(1.0),
        yaw: None,
    };
    ok(
        &mut w,
        Command::Mission {
            items: vec![
                MissionItem::ChangeSpeed { speed: 5.0 },
                waypoint(6.0, 0.0),
                waypoint(6.0, 6.0),
                waypoint(0.0, 6.0),
            ],
        },
    );
    ok(&mut w, Command::StartMission);
    fly_until(&mut w, poll, 60.0, true, &mut worst, |w| {
        w.snapshot(0, quatcopter_world::Pacing::Lockstep, false, None)
            .flight
            .mission
            .finished
    });
    // The script waits 3 s before going offboard.
    for _ in 0..ticks(&w, 3.0) {
        assert!(w.tick());
        worst = worst.max(drop_below(&w));
    }
    let at = |p: [f64; 3]| Command::Setpoint {
        setpoint: Setpoint::Position {
            position: p,
            velocity: None,
            acceleration: None,
            yaw: Some(NORTH),
            yaw_rate: None,
        },
        timeout: None,
    };
    let first = ned(0.0, 0.0, -5.0);
    let second = ned(5.0, 0.0, -5.0);
    // Stream, start (the mode switch flies the stream's setpoint), then
    // the second setpoint a millisecond of wall time later.
    ok(&mut w, at(first));
    ok(&mut w, at(first));
    let offboard_start = w.time();
    assert!(matches!(w.mode(), FlightMode::Offboard { .. }));
    for _ in 0..ticks(&w, wall(0.001)) {
        assert!(w.tick());
        worst = worst.max(drop_below(&w));
    }
    ok(&mut w, at(second));
    // MAVSDK resends the last setpoint at 20 Hz of wall time.
    let resend = ticks(&w, wall(0.05)).max(1);
    let target = Vector3::from(second);
    let mut arrival = None;
    let mut worst_tilt = 0.0_f64;
    let mut k = 0_u64;
    while w.time() - offboard_start < 10.0 {
        if k > 0 && k.is_multiple_of(resend) {
            ok(&mut w, at(second));
        }
        assert!(w.tick(), "the run ended: {:?}", w.run().status());
        let s = w.run().state();
        worst = worst.max(drop_below(&w));
        worst_tilt = worst_tilt.max(quatcopter_core::math::quaternion::tilt(&s.attitude_ib));
        if arrival.is_none() && (s.position_i - target).norm() < 0.2 {
            arrival = Some(w.time() - offboard_start);
        }
        k += 1;
    }
    assert!(
        matches!(w.mode(), FlightMode::Offboard { .. }),
        "the stream kept it in offboard: {:?}",
        w.mode()
    );
    Flown {
        worst_drop: worst,
        offboard_start,
        arrival: arrival.expect("the vehicle reached the second setpoint"),
        end: w.run().state().position_i,
        worst_tilt,
    }
}

#[test]
fn the_default_vehicle_holds_its_altitude_through_the_offboard_steps_at_every_speed() {
    let flown: Vec<(f64, Flown)> = [1.0, 4.0, 10.0]
        .into_iter()
        .map(|s| (s, fly(World::default_vehicle(), s)))
        .collect();
    for (speed, f) in &flown {
        eprintln!(
            "--speed {speed}: worst drop {:.3} m, worst tilt {:.1}°, at (5, 0, -5) NED {:.2} s after offboard's start",
            f.worst_drop,
            f.worst_tilt.to_degrees(),
            f.arrival
        );
        assert!(
            f.worst_drop < 0.3,
            "--speed {speed}: the altitude dropped {:.3} m below the setpoint",
            f.worst_drop
        );
        // The tilt limit (35°) holds, within the attitude loop's lag.
        assert!(f.worst_tilt < 45_f64.to_radians(), "{speed}: {f:?}");
        assert!(
            (f.end - Vector3::from(ned(5.0, 0.0, -5.0))).norm() < 0.05,
            "{speed}: {f:?}"
        );
    }
    // The same flight at each speed, within the stream's timing: the
    // approach is bounded at 5 m/s, so the 7.8 m leg takes about the same
    // time whatever the millisecond the second setpoint came at.
    let (_, base) = flown[0];
    for (speed, f) in &flown[1..] {
        assert!(
            (f.arrival - base.arrival).abs() < 0.1,
            "--speed {speed}: arrived {:.3} s after the start, at real time {:.3} s",
            f.arrival,
            base.arrival
        );
        assert!(
            (f.worst_drop - base.worst_drop).abs() < 0.1,
            "{speed}: {f:?} vs {base:?}"
        );
        assert!(f.offboard_start > 0.0);
    }
}

#[test]
fn the_same_commands_at_the_same_ticks_fly_the_same_flight_bit_for_bit() {
    let a = fly(World::default_vehicle(), 4.0);
    let b = fly(World::default_vehicle(), 4.0);
    assert_eq!(a.end.map(f64::to_bits), b.end.map(f64::to_bits));
    assert_eq!(a.worst_drop.to_bits(), b.worst_drop.to_bits());
}

/// The regression the limits fix: the default vehicle as it was before
/// issue 20 (the cascade unbounded, the mixer clamping each rotor) sags
/// well beyond 0.3 m through the same steps (and through MAVSDK at ×4 went
/// into the ground).
#[test]
fn without_the_limits_the_same_steps_sag() {
    let text = quatcopter_world::start::DEFAULT_VEHICLE;
    let start = text.find("allocation = \"prioritized\"").unwrap();
    let end = text.find("[trajectory]").unwrap();
    let old = format!("{}{}", &text[..start], &text[end..]);
    assert!(!old.contains("[controller.limits]") && !old.contains("\"prioritized\""));
    let scenario = quatcopter_scenario::parse(&old, "old-vehicle.toml").unwrap();
    let mut worst = 0.0_f64;
    for speed in [1.0, 4.0] {
        let w = World::new("vehicle", scenario.clone()).disarmed();
        let drop = std::panic::catch_unwind(|| fly(w, speed).worst_drop).unwrap_or(5.0);
        eprintln!("without limits, --speed {speed}: worst drop {drop:.3} m");
        worst = worst.max(drop);
    }
    assert!(worst > 0.5, "{worst}");
}
