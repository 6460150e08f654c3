//! The world: the same step as `quatcopter run`, the autopilot's modes
//! flown to known answers, the world's commands, bad commands refused with
//! what is wrong (the parameters: `parameters.rs`; the recording and the
//! engine's thread: `engine.rs`).

use core::f64::consts::TAU;

use crate::common::*;
use quatcopter_core::sim::Sample;
use quatcopter_world::{Command, FlightMode, Pacing, Reply, StickFrame};

#[test]
fn untouched_session_flies_the_scenario_bit_for_bit() {
    let text = LOOP;
    let scenario = quatcopter_scenario::parse(text, "loop.toml").unwrap();
    let mut expected = Vec::new();
    scenario
        .simulation()
        .run(scenario.initial(), &mut |s: &Sample<'_>| {
            expected.push((s.tick, *s.state))
        });
    let mut live = session(text);
    // The run's last sample is at its last tick: one more step shows it.
    let n = expected.last().unwrap().0;
    ticks(&mut live, n + 1);
    let rec = match live.apply(Command::Recording).unwrap() {
        Reply::Recording(r) => r,
        other => panic!("{other:?}"),
    };
    assert_eq!(rec.samples.len(), expected.len());
    for (r, (tick, state)) in rec.samples.iter().zip(&expected) {
        assert_eq!(r.tick, *tick);
        assert_eq!(r.state, *state, "tick {tick}");
    }
}

#[test]
fn go_to_arrives_and_holds() {
    let mut s = session(HOVER);
    fly(&mut s, 10.0);
    let target = [3.0, -2.0, 4.0];
    // The segment starts where the vehicle is meant to be (the hover
    // point it holds within centimetres).
    let from = quatcopter_world::autopilot::here(s.run());
    assert!((from - position(&s)).norm() < 0.05);
    let d = (from - nalgebra::Vector3::from(target)).norm();
    ok(
        &mut s,
        Command::GoTo {
            position: target,
            yaw: Some(1.0),
            speed: None,
        },
    );
    let FlightMode::GoTo { arrival, .. } = *s.mode() else {
        panic!("{:?}", s.mode())
    };
    // 1.875 d / 2 m/s (the yaw turns 0.3 rad: 0.56 s at most).
    assert!((arrival - 10.0 - 1.875 * d / 2.0).abs() < 1e-9);
    fly(&mut s, arrival - 10.0 + 20.0);
    assert!(
        matches!(s.mode(), FlightMode::Hold { .. }),
        "{:?}",
        s.mode()
    );
    let err = (position(&s) - nalgebra::Vector3::from(target)).norm();
    assert!(err < 0.02, "{err} m from the target");
    let yaw = quatcopter_world::autopilot::heading(s.run().state());
    assert!((yaw - 1.0).abs() < 1e-3, "heading {yaw}");
}

#[test]
fn hold_stays_where_it_was() {
    let mut s = session(HOVER);
    fly(&mut s, 2.0);
    let here = position(&s);
    ok(&mut s, Command::Hold);
    fly(&mut s, 30.0);
    assert!((position(&s) - here).norm() < 0.05);
    let v = s.run().state().velocity_i.norm();
    assert!(v < 1e-3, "still moving at {v} m/s");
}

#[test]
fn velocity_mode_reaches_the_stick_velocity_then_lapses_to_hold() {
    let mut s = session(HOVER);
    fly(&mut s, 15.0);
    let yaw0 = quatcopter_world::autopilot::heading(s.run().state());
    // 1 m/s ahead and a slow turn; eq. (9) with its velocity term alone
    // converges as exp(−K_vt t): after 10 s, e^{−7.5} of the step is left
    // (plus the lag of the turning direction).
    for _ in 0..100 {
        ok(
            &mut s,
            Command::Velocity {
                velocity: [1.0, 0.0, 0.0],
                frame: StickFrame::Heading,
                yaw_rate: 0.05,
                timeout: Some(0.5),
            },
        );
        fly(&mut s, 0.1);
    }
    let v = s.run().state().velocity_i;
    let yaw = quatcopter_world::autopilot::heading(s.run().state());
    // The yaw trails ψ_d by ψ̇ K_vr / K_pr = 0.01 rad.
    assert!(
        (yaw - yaw0 - 0.49).abs() < 0.01,
        "turned {} rad",
        yaw - yaw0
    );
    assert!((v.norm() - 1.0).abs() < 0.05, "speed {}", v.norm());
    let along = v.y.atan2(v.x);
    assert!((along - yaw).abs() < 0.1, "flies at {along}, heads {yaw}");
    // No new stick for 0.5 s: it holds.
    fly(&mut s, 0.6);
    assert!(
        matches!(s.mode(), FlightMode::Hold { .. }),
        "{:?}",
        s.mode()
    );
}

#[test]
fn loop_from_here_turns_once_about_body_x_and_recovers() {
    let mut s = session(HOVER);
    fly(&mut s, 20.0);
    let start = position(&s);
    ok(&mut s, Command::Loop);
    let FlightMode::Loop { recovery, .. } = *s.mode() else {
        panic!("{:?}", s.mode())
    };
    let yaw = quatcopter_world::autopilot::heading(s.run().state());
    let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw)
        * nalgebra::Vector3::new(0.0, 14.0, 2.0);
    assert!((nalgebra::Vector3::from(recovery) - start - r).norm() < 1e-12);
    let dt = s.scenario().simulation().clock().dt();
    let mut about_x = 0.0;
    let mut max_tilt: f64 = 0.0;
    let n = seconds(&s, 42.5);
    for i in 0..n {
        about_x += s.run().state().rates_b.x * dt;
        max_tilt = max_tilt.max(quatcopter_core::math::quaternion::tilt(
            &s.run().state().attitude_ib,
        ));
        ticks(&mut s, 1);
        if i == seconds(&s, 2.5) {
            assert!(
                matches!(s.mode(), FlightMode::Hold { .. }),
                "{:?}",
                s.mode()
            );
        }
    }
    // Level again after one full turn (and the roll there and back).
    assert!((about_x - TAU).abs() < 1e-3, "turned {about_x} rad about x");
    assert!(max_tilt > 3.1, "max tilt {max_tilt}");
    let err = (position(&s) - nalgebra::Vector3::from(recovery)).norm();
    assert!(err < 0.05, "{err} m from the recovery point");
}

#[test]
fn loop_is_refused_for_a_scheme() {
    let mut s = session(CIRCLE_SCHEME);
    let e = s.apply(Command::Loop).unwrap_err();
    assert_eq!(e.field, "loop");
    assert!(e.message.contains("scheme"), "{e}");
}

#[test]
fn bad_commands_name_what_is_wrong_and_change_nothing() {
    let mut s = session(HOVER);
    ticks(&mut s, 100);
    let before = s.mode().clone();
    let cases: Vec<(Command, &str)> = vec![
        (
            Command::GoTo {
                position: [f64::NAN, 0.0, 1.0],
                yaw: None,
                speed: None,
            },
            "position[0]",
        ),
        (
            Command::GoTo {
                position: [0.0, 0.0, 1e9],
                yaw: None,
                speed: None,
            },
            "position[2]",
        ),
        (
            Command::GoTo {
                position: [0.0, 0.0, 1.0],
                yaw: None,
                speed: Some(0.0),
            },
            "speed",
        ),
        (
            Command::Velocity {
                velocity: [0.0, 100.0, 0.0],
                frame: StickFrame::Heading,
                yaw_rate: 0.0,
                timeout: None,
            },
            "velocity[1]",
        ),
        (
            Command::Velocity {
                velocity: [0.0, 0.0, 0.0],
                frame: StickFrame::Heading,
                yaw_rate: f64::INFINITY,
                timeout: None,
            },
            "yaw_rate",
        ),
        (
            Command::Wind {
                enabled: true,
                mean: [0.0, 0.0, 0.0],
                turbulence: -1.0,
            },
            "turbulence",
        ),
        (
            Command::Gust {
                amplitude: [1.0, 0.0, 0.0],
                duration: 0.0,
            },
            "duration",
        ),
        (
            Command::Push {
                kind: quatcopter_world::PushKind::Torque,
                frame: quatcopter_world::PushFrame::Body,
                value: [1e6, 0.0, 0.0],
                duration: 0.1,
            },
            "value[0]",
        ),
        (
            Command::RotorHealth {
                rotor: 5,
                health: 0.0,
            },
            "rotor",
        ),
        (
            Command::RotorHealth {
                rotor: 1,
                health: 1.5,
            },
            "health",
        ),
    ];
    for (c, field) in cases {
        let name = c.name();
        let e = s.apply(c).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert_eq!(e.command, name);
        assert!(e.to_string().contains(field), "{e}");
    }
    assert_eq!(*s.mode(), before);
    ticks(&mut s, 1000);
}

#[test]
fn json_commands_parse_and_unknown_ones_are_named() {
    let c: Command =
        serde_json::from_str(r#"{"command": "go_to", "position": [1, 2, 3]}"#).unwrap();
    assert!(matches!(
        c,
        Command::GoTo {
            position: [1.0, 2.0, 3.0],
            yaw: None,
            speed: None
        }
    ));
    let c: Command = serde_json::from_str(r#"{"command": "step"}"#).unwrap();
    assert!(matches!(c, Command::Step { ticks: 1 }));
    let e = serde_json::from_str::<Command>(r#"{"command": "fly_away"}"#).unwrap_err();
    assert!(e.to_string().contains("fly_away"), "{e}");
    let e = serde_json::from_str::<Command>(r#"{"command": "go_to", "positon": [1, 2, 3]}"#)
        .unwrap_err();
    assert!(e.to_string().contains("positon"), "{e}");
    // Front-end-only commands have no JSON form.
    assert!(serde_json::from_str::<Command>(r#"{"command": "recording"}"#).is_err());
}

#[test]
fn motor_failure_cuts_one_rotor() {
    let mut s = session(HOVER);
    ticks(&mut s, 1000);
    ok(
        &mut s,
        Command::RotorHealth {
            rotor: 3,
            health: 0.0,
        },
    );
    ticks(&mut s, 1);
    let u = s.run().control().voltages;
    assert_eq!(u[2], 0.0);
    assert!(u[0] > 0.0 && u[1] > 0.0 && u[3] > 0.0);
    let snap = s.snapshot(1, Pacing::Lockstep, false, None);
    assert_eq!(snap.vehicle.rotor_health, [1.0, 1.0, 0.0, 1.0]);
}

#[test]
fn wind_gust_and_push_move_the_vehicle_and_the_wind_shows() {
    let mut s = session(HOVER);
    fly(&mut s, 10.0);
    ok(&mut s, Command::Hold);
    ok(
        &mut s,
        Command::Wind {
            enabled: true,
            mean: [3.0, 0.0, 0.0],
            turbulence: 0.0,
        },
    );
    ticks(&mut s, 2);
    let snap = s.snapshot(1, Pacing::Lockstep, false, None);
    assert_eq!(snap.wind_i, Some([3.0, 0.0, 0.0]));
    ok(
        &mut s,
        Command::Wind {
            enabled: false,
            mean: [3.0, 0.0, 0.0],
            turbulence: 2.0,
        },
    );
    ticks(&mut s, 2);
    assert_eq!(s.snapshot(1, Pacing::Lockstep, false, None).wind_i, None);
    // A gust of 5 m/s over 2 s: its peak at the middle.
    ok(
        &mut s,
        Command::Gust {
            amplitude: [0.0, 5.0, 0.0],
            duration: 2.0,
        },
    );
    fly(&mut s, 1.0);
    let w = s.snapshot(1, Pacing::Lockstep, false, None).wind_i.unwrap();
    assert!((w[1] - 5.0).abs() < 1e-2, "{w:?}");
    // A 10 N push along +x for 0.1 s on a 1 kg vehicle: Δv ≈ 1 m/s.
    fly(&mut s, 20.0);
    let v0 = s.run().state().velocity_i.x;
    ok(
        &mut s,
        Command::Push {
            kind: quatcopter_world::PushKind::Force,
            frame: quatcopter_world::PushFrame::Inertial,
            value: [10.0, 0.0, 0.0],
            duration: 0.1,
        },
    );
    fly(&mut s, 0.1);
    let dv = s.run().state().velocity_i.x - v0;
    assert!((dv - 1.0).abs() < 0.05, "Δv = {dv} m/s");
}

#[test]
fn reset_starts_again_and_counts() {
    let mut s = session(HOVER);
    ticks(&mut s, 500);
    ok(&mut s, Command::Hold);
    let g = s.generation();
    ok(&mut s, Command::Reset);
    assert_eq!(s.generation(), g + 1);
    assert_eq!(s.run().tick(), 0);
    assert_eq!(*s.mode(), FlightMode::Scenario);
    let Reply::Recording(r) = s.apply(Command::Recording).unwrap() else {
        panic!()
    };
    assert!(r.samples.is_empty());
}
