//! The automatic flight (`quatcopter_world::flight`): arming, take-off,
//! landing, return, missions and offboard setpoints, flown from the ground
//! of `takeoff-circle-land` to known answers.

use nalgebra::Vector3;
use quatcopter_world::{
    Command, FlightMode, LandedState, MissionItem, ParamValue, Reply, Setpoint, World,
};

const GROUND: &str = include_str!("../../../../scenarios/takeoff-circle-land.toml");

/// Disarmed on the ground at (3, 0, 0), with stiffer position gains
/// (K_pt = 1, K_vt = 2: critically damped at 1 rad/s) and feedforward.
fn session() -> World {
    let scenario = quatcopter_scenario::parse(GROUND, "ground.toml").unwrap();
    let mut s = World::new("ground", scenario).disarmed();
    for (name, value) in [
        ("K_pt", ParamValue::Number(1.0)),
        ("K_vt", ParamValue::Number(2.0)),
        ("acceleration_feedforward", ParamValue::Flag(true)),
    ] {
        ok(
            &mut s,
            Command::SetParameter {
                name: name.into(),
                value,
            },
        );
    }
    s
}

fn ok(s: &mut World, c: Command) {
    if let Err(e) = s.apply(c) {
        panic!("{e}");
    }
}

fn fly(s: &mut World, t: f64) {
    let n = (t / s.scenario().simulation().clock().dt()).round() as u64;
    for _ in 0..n {
        assert!(s.tick(), "the run ended: {:?}", s.run().status());
    }
}

/// Flies until `done` or `limit` s, returning the time it took.
fn fly_until(s: &mut World, limit: f64, mut done: impl FnMut(&World) -> bool) -> f64 {
    let t0 = s.run().time();
    while !done(s) {
        assert!(
            s.run().time() - t0 < limit,
            "not done after {limit} s: mode {:?}, at {:?}",
            s.mode(),
            s.run().state().position_i
        );
        assert!(s.tick(), "the run ended: {:?}", s.run().status());
    }
    s.run().time() - t0
}

fn p(s: &World) -> Vector3<f64> {
    s.run().state().position_i
}

fn view(s: &World) -> quatcopter_world::AutopilotView {
    s.snapshot(0, quatcopter_world::Pacing::Lockstep, false, None)
        .flight
}

#[test]
fn a_disarmed_vehicle_stays_on_the_ground_and_refuses_to_fly() {
    let mut s = session();
    assert!(!view(&s).armed);
    assert_eq!(view(&s).landed, LandedState::OnGround);
    fly(&mut s, 2.0);
    assert_eq!(p(&s), Vector3::new(3.0, 0.0, 0.0));
    assert_eq!(s.run().control().voltages, nalgebra::Vector4::zeros());
    for c in [
        Command::Takeoff { altitude: None },
        Command::GoTo {
            position: [0.0, 0.0, 2.0],
            yaw: None,
            speed: None,
        },
        Command::StartMission,
    ] {
        let e = s.apply(c).unwrap_err();
        assert!(e.message.contains("disarmed"), "{e}");
    }
    // A reset starts disarmed again.
    ok(&mut s, Command::Arm);
    ok(&mut s, Command::Reset);
    assert!(!view(&s).armed);
}

#[test]
fn arm_take_off_hold_land_and_disarm_after_landing() {
    let mut s = session();
    ok(&mut s, Command::Arm);
    assert!(matches!(s.mode(), FlightMode::Ground { .. }));
    fly(&mut s, 1.0);
    assert_eq!(p(&s).z, 0.0, "idling does not lift it");
    assert!(s.run().state().rotor_speeds.min() > 50.0, "the rotors idle");

    ok(
        &mut s,
        Command::Takeoff {
            altitude: Some(5.0),
        },
    );
    fly(&mut s, 0.5);
    assert_eq!(view(&s).landed, LandedState::TakingOff);
    // 5 m at up to 1.5 m/s: the path takes 1.875 · 5 / 1.5 = 6.25 s.
    fly_until(&mut s, 6.3, |s| matches!(s.mode(), FlightMode::Hold { .. }));
    fly(&mut s, 3.0);
    let here = p(&s);
    assert!((here - Vector3::new(3.0, 0.0, 5.0)).norm() < 0.05, "{here}");
    assert_eq!(view(&s).landed, LandedState::InAir);

    let e = s.apply(Command::Disarm { force: false }).unwrap_err();
    assert!(e.message.contains("not landed"), "{e}");

    ok(&mut s, Command::Land { position: None });
    fly(&mut s, 1.0);
    assert_eq!(view(&s).landed, LandedState::Landing);
    // 5.1 m at up to 0.7 m/s: 13.7 s, touching down a little before.
    let t = fly_until(&mut s, 16.0, |s| {
        matches!(s.mode(), FlightMode::Ground { .. })
    });
    assert!(t > 10.0, "{t}");
    assert_eq!(view(&s).landed, LandedState::OnGround);
    let down = p(&s);
    assert!(
        (down.xy() - Vector3::new(3.0, 0.0, 0.0).xy()).norm() < 0.02,
        "{down}"
    );
    assert!(view(&s).armed);
    fly(&mut s, 2.1);
    assert!(!view(&s).armed, "disarmed 2 s after landing");
}

#[test]
fn a_mission_is_flown_item_by_item() {
    let mut s = session();
    let items = vec![
        MissionItem::Takeoff {
            altitude: 4.0,
            yaw: None,
        },
        MissionItem::Waypoint {
            position: [8.0, 0.0, 4.0],
            hold: 1.0,
            acceptance_radius: Some(0.3),
            yaw: None,
        },
        MissionItem::ChangeSpeed { speed: 2.0 },
        MissionItem::Waypoint {
            position: [8.0, 5.0, 4.0],
            hold: 0.0,
            acceptance_radius: Some(0.3),
            yaw: None,
        },
        MissionItem::LoiterTime {
            position: None,
            time: 2.0,
            yaw: None,
        },
        MissionItem::Land {
            position: Some([6.0, 5.0]),
            yaw: None,
        },
    ];
    ok(&mut s, Command::Mission { items });
    assert!(s.apply(Command::StartMission).is_err(), "disarmed");
    ok(&mut s, Command::Arm);
    ok(&mut s, Command::StartMission);
    let mut reached_at = Vec::new();
    let mut seen = 0;
    fly_until(&mut s, 120.0, |s| {
        let v = view(s).mission;
        if v.reached_total > seen {
            for &i in &v.reached[v.reached.len() - (v.reached_total - seen) as usize..] {
                reached_at.push((i, s.run().state().position_i));
            }
            seen = v.reached_total;
        }
        v.finished && matches!(s.mode(), FlightMode::Ground { .. })
    });
    let order: Vec<usize> = reached_at.iter().map(|(i, _)| *i).collect();
    assert_eq!(order, [0, 1, 2, 3, 4, 5]);
    assert!((reached_at[1].1 - Vector3::new(8.0, 0.0, 4.0)).norm() <= 0.3);
    assert!((reached_at[3].1 - Vector3::new(8.0, 5.0, 4.0)).norm() <= 0.3);
    let down = p(&s);
    assert!(
        (down.xy() - Vector3::new(6.0, 5.0, 0.0).xy()).norm() < 0.05,
        "{down}"
    );
    assert_eq!(down.z, 0.0);
}

#[test]
fn a_mission_from_the_ground_without_takeoff_climbs_first() {
    let mut s = session();
    let items = vec![MissionItem::Waypoint {
        position: [3.0, 4.0, 3.0],
        hold: 0.0,
        acceptance_radius: None,
        yaw: None,
    }];
    ok(&mut s, Command::Mission { items });
    ok(&mut s, Command::Arm);
    ok(&mut s, Command::StartMission);
    fly(&mut s, 0.5);
    assert_eq!(view(&s).landed, LandedState::TakingOff);
    fly_until(&mut s, 30.0, |s| view(s).mission.finished);
    assert!((p(&s) - Vector3::new(3.0, 4.0, 3.0)).norm() <= 2.0);
}

#[test]
fn return_to_launch_climbs_cruises_home_and_lands() {
    let mut s = session();
    ok(
        &mut s,
        Command::SetParameter {
            name: "return_altitude".into(),
            value: ParamValue::Number(8.0),
        },
    );
    ok(&mut s, Command::Arm);
    ok(
        &mut s,
        Command::Takeoff {
            altitude: Some(3.0),
        },
    );
    fly(&mut s, 6.0);
    ok(
        &mut s,
        Command::GoTo {
            position: [10.0, 6.0, 3.0],
            yaw: None,
            speed: Some(4.0),
        },
    );
    fly(&mut s, 6.0);
    ok(&mut s, Command::ReturnToLaunch);
    let mut top: f64 = 0.0;
    fly_until(&mut s, 60.0, |s| {
        top = top.max(p(s).z);
        matches!(s.mode(), FlightMode::Ground { .. })
    });
    assert!((top - 8.0).abs() < 0.2, "climbed to {top}");
    let home = Vector3::from(view(&s).home_i);
    assert_eq!(home, Vector3::new(3.0, 0.0, 0.0));
    assert!((p(&s) - home).norm() < 0.05, "{}", p(&s));
}

#[test]
fn offboard_setpoints_are_flown_and_lapse_into_hold() {
    let mut s = session();
    ok(&mut s, Command::Arm);
    ok(
        &mut s,
        Command::Takeoff {
            altitude: Some(3.0),
        },
    );
    fly(&mut s, 8.0);
    // A position 5 m east, streamed at 20 Hz for 8 s.
    let target = [8.0, 0.0, 3.0];
    for _ in 0..160 {
        ok(
            &mut s,
            Command::Setpoint {
                setpoint: Setpoint::Position {
                    position: target,
                    velocity: None,
                    acceleration: None,
                    yaw: None,
                    yaw_rate: None,
                },
                timeout: None,
            },
        );
        fly(&mut s, 0.05);
    }
    assert!(matches!(
        s.mode(),
        FlightMode::Offboard {
            stage: "position",
            ..
        }
    ));
    assert!((p(&s) - Vector3::from(target)).norm() < 0.05, "{}", p(&s));
    // A velocity of 1 m/s north for 4 s.
    for _ in 0..80 {
        ok(
            &mut s,
            Command::Setpoint {
                setpoint: Setpoint::Velocity {
                    velocity: [0.0, 1.0, 0.0],
                    acceleration: None,
                    yaw: None,
                    yaw_rate: None,
                },
                timeout: None,
            },
        );
        fly(&mut s, 0.05);
    }
    let v = s.run().state().velocity_i;
    assert!((v - Vector3::new(0.0, 1.0, 0.0)).norm() < 0.02, "{v}");
    // The stream stops: after the 1 s timeout the vehicle holds.
    assert_eq!(view(&s).setpoint_failsafes, 0);
    fly(&mut s, 1.01);
    assert!(
        matches!(s.mode(), FlightMode::Hold { .. }),
        "{:?}",
        s.mode()
    );
    assert_eq!(view(&s).setpoint_failsafes, 1);
    let held = p(&s);
    fly(&mut s, 5.0);
    assert!((p(&s) - held).norm() < 0.6, "{held} → {}", p(&s));
    assert!(s.run().state().velocity_i.norm() < 0.05);
}

#[test]
fn bad_setpoints_and_missions_are_refused_with_the_field() {
    let mut s = session();
    ok(&mut s, Command::Arm);
    let e = s
        .apply(Command::Setpoint {
            setpoint: Setpoint::Attitude {
                attitude: [f64::NAN, 0.0, 0.0, 0.0],
                thrust: 1.0,
                rates: None,
            },
            timeout: None,
        })
        .unwrap_err();
    assert_eq!(e.field, "attitude");
    let e = s
        .apply(Command::Setpoint {
            setpoint: Setpoint::Rates {
                rates: [0.0; 3],
                thrust: -1.0,
            },
            timeout: None,
        })
        .unwrap_err();
    assert_eq!(e.field, "thrust");
    let e = s
        .apply(Command::Mission {
            items: vec![MissionItem::Delay {
                time: f64::INFINITY,
            }],
        })
        .unwrap_err();
    assert_eq!(e.field, "items[0].time");
    let e = s
        .apply(Command::SetMissionCurrent { index: 3 })
        .unwrap_err();
    assert_eq!(e.field, "index");
}

#[test]
fn flight_settings_are_parameters() {
    let mut s = session();
    let Reply::Parameters { parameters } = s.apply(Command::Parameters).unwrap() else {
        panic!()
    };
    let takeoff = parameters
        .iter()
        .find(|p| p.name == "takeoff_altitude")
        .unwrap();
    assert_eq!(takeoff.value, ParamValue::Number(2.5));
    ok(
        &mut s,
        Command::SetParameter {
            name: "takeoff_altitude".into(),
            value: ParamValue::Number(4.0),
        },
    );
    ok(&mut s, Command::Arm);
    ok(&mut s, Command::Takeoff { altitude: None });
    let FlightMode::Takeoff { target, .. } = s.mode() else {
        panic!("{:?}", s.mode())
    };
    assert_eq!(target[2], 4.0);
}
