//! The vehicle over real UDP (and TCP) sockets, driven in lockstep by a
//! MAVLink client built on the `mavlink` crate: frames read back as NED /
//! FRD, a take-off, a mission uploaded, downloaded, flown; refusals with
//! reasons; parameters; offboard and its failsafe; several clients.

#![allow(deprecated)]

mod common;

use std::time::Duration;

use common::*;
use mavlink::MessageData;
use mavlink::dialects::common::{
    ATTITUDE_DATA, ATTITUDE_QUATERNION_DATA, EXTENDED_SYS_STATE_DATA, GLOBAL_POSITION_INT_DATA,
    HIGHRES_IMU_DATA, LOCAL_POSITION_NED_DATA, MISSION_REQUEST_LIST_DATA, MavCmd, MavFrame,
    MavLandedState, MavMessage, MavMissionResult, MavMissionType, MavModeFlag, MavParamType,
    MavResult, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA, PositionTargetTypemask as P,
    SET_POSITION_TARGET_LOCAL_NED_DATA, VFR_HUD_DATA,
};
use quatcopter_core::environment::geodetic::to_e7;
use quatcopter_core::math::EulerZyx;
use quatcopter_mavlink::px4::Px4Mode;
use quatcopter_world::{Pacing, World as Session};

const S: Duration = Duration::from_secs(5);

fn heartbeat_mode(c: &Client) -> (Option<Px4Mode>, bool) {
    c.flush();
    c.wait(S, |m| match m {
        MavMessage::HEARTBEAT(h) => Some((
            Px4Mode::from_custom_mode(h.custom_mode),
            h.base_mode
                .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED),
        )),
        _ => None,
    })
    .expect("a heartbeat")
}

fn local_position(c: &mut Client) -> [f32; 6] {
    match c.request(LOCAL_POSITION_NED_DATA::ID) {
        MavMessage::LOCAL_POSITION_NED(p) => [p.x, p.y, p.z, p.vx, p.vy, p.vz],
        _ => unreachable!(),
    }
}

fn landed(c: &mut Client) -> MavLandedState {
    match c.request(EXTENDED_SYS_STATE_DATA::ID) {
        MavMessage::EXTENDED_SYS_STATE(e) => e.landed_state,
        _ => unreachable!(),
    }
}

#[test]
fn a_known_attitude_and_position_read_back_as_ned_and_frd() {
    // Ours: at (east 3, north 4, up 5), yaw 90° + 0.3 (facing 0.3 rad west
    // of north), pitch 0.2 about FLU y (nose down), roll 0.1; body rates
    // (0.1, 0.2, 0.3) about forward, left, up.
    let q = EulerZyx {
        roll: 0.1,
        pitch: 0.2,
        yaw: core::f64::consts::FRAC_PI_2 + 0.3,
    }
    .to_quaternion();
    let text = quatcopter_world::start::DEFAULT_VEHICLE.replace(
        "[initial]\nposition = [0.0, 0.0, 0.0]",
        &format!(
            "[initial]\nposition = [3.0, 4.0, 5.0]\nvelocity = [1.0, -2.0, 0.5]\nangular_velocity = [0.1, 0.2, 0.3]\nattitude = [{}, {}, {}, {}]",
            q.w, q.i, q.j, q.k
        ),
    );
    let scenario = quatcopter_scenario::parse(&text, "known.toml").unwrap();
    let r = rig(Session::new("known", scenario), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let [x, y, z, vx, vy, vz] = local_position(&mut c);
    // NED: north 4, east 3, down −5; velocity north −2, east 1, down −0.5.
    assert_eq!([x, y, z], [4.0, 3.0, -5.0]);
    assert_eq!([vx, vy, vz], [-2.0, 1.0, -0.5]);
    let MavMessage::ATTITUDE(a) = c.request(ATTITUDE_DATA::ID) else {
        unreachable!()
    };
    // FRD: roll 0.1, pitch −0.2 (nose down), heading −0.3 (west of north);
    // rates (0.1, −0.2, −0.3) about forward, right, down.
    for (got, want) in [
        (a.roll, 0.1),
        (a.pitch, -0.2),
        (a.yaw, -0.3),
        (a.rollspeed, 0.1),
        (a.pitchspeed, -0.2),
        (a.yawspeed, -0.3),
    ] {
        assert!((f64::from(got) - want).abs() < 1e-6, "{a:?}");
    }
    let MavMessage::ATTITUDE_QUATERNION(aq) = c.request(ATTITUDE_QUATERNION_DATA::ID) else {
        unreachable!()
    };
    let want = EulerZyx {
        roll: 0.1,
        pitch: -0.2,
        yaw: -0.3,
    }
    .to_quaternion();
    for (got, want) in [
        (aq.q1, want.w),
        (aq.q2, want.i),
        (aq.q3, want.j),
        (aq.q4, want.k),
    ] {
        assert!((f64::from(got) - want).abs() < 1e-6, "{aq:?} vs {want:?}");
    }
    let MavMessage::GLOBAL_POSITION_INT(g) = c.request(GLOBAL_POSITION_INT_DATA::ID) else {
        unreachable!()
    };
    let want = origin().to_geodetic(&nalgebra::Vector3::new(3.0, 4.0, 5.0));
    assert_eq!(
        (g.lat, g.lon),
        (to_e7(want.latitude), to_e7(want.longitude))
    );
    assert_eq!((g.alt, g.relative_alt), (493_000, 5_000));
    assert_eq!(g.hdg, 36_000 - 1719, "heading −0.3 rad = 342.81°");
    assert_eq!((g.vx, g.vy, g.vz), (-200, 100, -50));
    let MavMessage::VFR_HUD(h) = c.request(VFR_HUD_DATA::ID) else {
        unreachable!()
    };
    assert_eq!(h.heading, 343);
}

#[test]
fn heartbeat_arm_take_off_fly_a_mission_land_in_lockstep() {
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let hb = c
        .wait(S, |m| match m {
            MavMessage::HEARTBEAT(h) => Some(h.clone()),
            _ => None,
        })
        .unwrap();
    assert_eq!(
        hb.autopilot,
        mavlink::dialects::common::MavAutopilot::MAV_AUTOPILOT_PX4
    );
    assert_eq!(
        hb.mavtype,
        mavlink::dialects::common::MavType::MAV_TYPE_QUADROTOR
    );
    assert!(
        !hb.base_mode
            .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED)
    );
    assert_eq!(landed(&mut c), MavLandedState::MAV_LANDED_STATE_ON_GROUND);

    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    assert!(heartbeat_mode(&c).1, "armed");
    let home = origin().point().altitude as f32;
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [f32::NAN, 0.0, 0.0, f32::NAN, f32::NAN, f32::NAN, home + 5.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    c.step(1.0);
    assert_eq!(landed(&mut c), MavLandedState::MAV_LANDED_STATE_TAKEOFF);
    c.step(9.0);
    let p = local_position(&mut c);
    assert!(
        (p[2] + 5.0).abs() < 0.2 && p[0].abs() < 0.05 && p[1].abs() < 0.05,
        "{p:?}"
    );
    assert_eq!(landed(&mut c), MavLandedState::MAV_LANDED_STATE_IN_AIR);

    // A three-waypoint mission around home at 5 m above it.
    let items = [
        waypoint(0, 10.0, 0.0),
        waypoint(1, 10.0, 10.0),
        waypoint(2, 0.0, 10.0),
    ];
    let ack = c.upload(&items);
    assert_eq!(ack, MavMissionResult::MAV_MISSION_ACCEPTED);
    // Downloaded back equal.
    c.send(&MavMessage::MISSION_REQUEST_LIST(
        MISSION_REQUEST_LIST_DATA {
            target_system: SYSTEM,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        },
    ));
    let n = c
        .wait(S, |m| match m {
            MavMessage::MISSION_COUNT(n) => Some(n.count),
            _ => None,
        })
        .unwrap();
    assert_eq!(n, 3);
    for i in 0..3u16 {
        c.send(&MavMessage::MISSION_REQUEST_INT(
            mavlink::dialects::common::MISSION_REQUEST_INT_DATA {
                seq: i,
                target_system: SYSTEM,
                target_component: 1,
                mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            },
        ));
        let got = c
            .wait(S, |m| match m {
                MavMessage::MISSION_ITEM_INT(it) if it.seq == i => Some(it.clone()),
                _ => None,
            })
            .unwrap();
        let mut want = items[usize::from(i)].clone();
        want.target_system = 255;
        want.target_component = 190;
        assert_eq!(
            (
                got.x,
                got.y,
                got.z,
                got.command,
                got.frame,
                got.param1,
                got.param2
            ),
            (
                want.x,
                want.y,
                want.z,
                want.command,
                want.frame,
                want.param1,
                want.param2
            )
        );
        assert!(got.param4.is_nan());
    }
    // Mission mode: every item reached, in order.
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    assert_eq!(heartbeat_mode(&c).0, Some(Px4Mode::Mission));
    // Stepped a second at a time: the items reached in a step are said
    // before the step's COMMAND_ACK.
    let mut reached = Vec::new();
    for _ in 0..60 {
        for m in c.step(1.0) {
            if let MavMessage::MISSION_ITEM_REACHED(r) = m {
                reached.push(r.seq);
            }
        }
        if reached.len() == 3 {
            break;
        }
    }
    assert_eq!(reached, [0, 1, 2]);
    let p = local_position(&mut c);
    assert!((p[0] - 10.0).abs() < 0.5 && p[1].abs() < 0.5, "{p:?}");
    // Land and disarm.
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_NAV_LAND,
            [0.0, 0.0, 0.0, f32::NAN, f32::NAN, f32::NAN, f32::NAN]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    // 5.1 m down at up to 0.7 m/s: 13.7 s, and 0.5 s to detect the landing.
    c.step(16.0);
    assert_eq!(landed(&mut c), MavLandedState::MAV_LANDED_STATE_ON_GROUND);
    assert_eq!(
        c.command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [0.0; 7]),
        MavResult::MAV_RESULT_ACCEPTED
    );
    assert!(!heartbeat_mode(&c).1);
}

#[test]
fn refusals_are_denied_with_the_reason_and_unknowns_unsupported() {
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let reason = |c: &Client| c.text();
    // Take-off while disarmed.
    assert_eq!(
        c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, NAN7),
        MavResult::MAV_RESULT_DENIED
    );
    assert!(reason(&c).contains("disarmed"));
    c.command(
        MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    // An altitude below home (a relative one given where PX4 wants AMSL).
    let mut p = NAN7;
    p[6] = 5.0;
    assert_eq!(
        c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, p),
        MavResult::MAV_RESULT_DENIED
    );
    assert!(reason(&c).contains("MAV_CMD_NAV_TAKEOFF denied"));
    assert_eq!(
        c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, NAN7),
        MavResult::MAV_RESULT_ACCEPTED
    );
    c.step(3.0);
    // Disarm in the air.
    assert_eq!(
        c.command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [0.0; 7]),
        MavResult::MAV_RESULT_DENIED
    );
    assert!(reason(&c).contains("not landed"));
    // Manual mode, offboard without setpoints, unsupported commands.
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_DENIED
    );
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_DENIED
    );
    assert!(reason(&c).contains("setpoints streaming first"));
    assert_eq!(
        c.command(MavCmd::MAV_CMD_DO_SET_SERVO, [0.0; 7]),
        MavResult::MAV_RESULT_UNSUPPORTED
    );
    // A command for another system is not for this vehicle: no answer.
    c.send(&MavMessage::COMMAND_LONG(
        mavlink::dialects::common::COMMAND_LONG_DATA {
            param1: 0.0,
            param2: 21196.0,
            param3: 0.0,
            param4: 0.0,
            param5: 0.0,
            param6: 0.0,
            param7: 0.0,
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            target_system: 42,
            target_component: 1,
            confirmation: 0,
        },
    ));
    assert!(
        c.wait(Duration::from_millis(500), |m| matches!(
            m,
            MavMessage::COMMAND_ACK(_)
        )
        .then_some(()))
            .is_none()
    );
    assert!(heartbeat_mode(&c).1, "still armed");
}

fn param(c: &mut Client, name: &str) -> (f32, MavParamType) {
    c.send(&MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
        param_index: -1,
        target_system: SYSTEM,
        target_component: 1,
        param_id: name.into(),
    }));
    c.wait(S, |m| match m {
        MavMessage::PARAM_VALUE(v) if v.param_id.to_str().unwrap_or("") == name => {
            Some((v.param_value, v.param_type))
        }
        _ => None,
    })
    .unwrap_or_else(|| panic!("no PARAM_VALUE for {name}"))
}

fn set_param(c: &mut Client, name: &str, value: f32, kind: MavParamType) -> f32 {
    c.send(&MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: value,
        target_system: SYSTEM,
        target_component: 1,
        param_id: name.into(),
        param_type: kind,
    }));
    c.wait(S, |m| match m {
        MavMessage::PARAM_VALUE(v) if v.param_id.to_str().unwrap_or("") == name => {
            Some(v.param_value)
        }
        _ => None,
    })
    .unwrap()
}

#[test]
fn parameters_are_read_and_tuned_live() {
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let real = MavParamType::MAV_PARAM_TYPE_REAL32;
    assert_eq!(param(&mut c, "QC_KPT_X"), (1.0, real));
    assert_eq!(param(&mut c, "MIS_TAKEOFF_ALT"), (2.5, real));
    assert_eq!(set_param(&mut c, "QC_KPT_X", 1.5, real), 1.5);
    assert_eq!(param(&mut c, "QC_KPT_X").0, 1.5);
    // Out of range: the value stays, and a STATUSTEXT says why.
    assert_eq!(set_param(&mut c, "QC_KPT_X", -1.0, real), 1.5);
    assert_eq!(set_param(&mut c, "QC_KPT_X", f32::NAN, real), 1.5);
    // An integer (byte-wise) choice.
    let (v, t) = param(&mut c, "QC_ATT_ERR");
    assert_eq!((v.to_bits(), t), (0, MavParamType::MAV_PARAM_TYPE_INT32));
    assert_eq!(
        set_param(
            &mut c,
            "QC_ATT_ERR",
            f32::from_bits(1),
            MavParamType::MAV_PARAM_TYPE_INT32
        )
        .to_bits(),
        1
    );
    // The whole list, with indices and count.
    c.send(&MavMessage::PARAM_REQUEST_LIST(
        mavlink::dialects::common::PARAM_REQUEST_LIST_DATA {
            target_system: SYSTEM,
            target_component: 1,
        },
    ));
    let mut seen = std::collections::BTreeSet::new();
    let mut count = 0;
    let all = c.wait(S, |m| {
        if let MavMessage::PARAM_VALUE(v) = m {
            count = v.param_count;
            seen.insert(v.param_index);
        }
        (count > 0 && seen.len() >= usize::from(count)).then_some(())
    });
    assert!(all.is_some(), "{} of {count} parameters came", seen.len());
    assert!(count >= 25, "{count}");
    assert_eq!(seen, (0..count).collect());
}

fn position_setpoint(c: &mut Client, ned: [f32; 3]) {
    setpoint_in(c, MavFrame::MAV_FRAME_LOCAL_NED, ned);
}

fn setpoint_in(c: &mut Client, frame: MavFrame, ned: [f32; 3]) {
    let ignore = P::POSITION_TARGET_TYPEMASK_VX_IGNORE
        | P::POSITION_TARGET_TYPEMASK_VY_IGNORE
        | P::POSITION_TARGET_TYPEMASK_VZ_IGNORE
        | P::POSITION_TARGET_TYPEMASK_AX_IGNORE
        | P::POSITION_TARGET_TYPEMASK_AY_IGNORE
        | P::POSITION_TARGET_TYPEMASK_AZ_IGNORE
        | P::POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE;
    c.send(&MavMessage::SET_POSITION_TARGET_LOCAL_NED(
        SET_POSITION_TARGET_LOCAL_NED_DATA {
            time_boot_ms: 0,
            x: ned[0],
            y: ned[1],
            z: ned[2],
            vx: 0.0,
            vy: 0.0,
            vz: 0.0,
            afx: 0.0,
            afy: 0.0,
            afz: 0.0,
            yaw: 0.0,
            yaw_rate: 0.0,
            type_mask: ignore,
            target_system: SYSTEM,
            target_component: 1,
            coordinate_frame: frame,
        },
    ));
}

#[test]
fn offboard_flies_streamed_setpoints_and_holds_when_they_stop() {
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    c.command(
        MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, NAN7);
    c.step(5.0);
    // Stream first (PX4's rule), then switch, then 5 m north.
    position_setpoint(&mut c, [0.0, 0.0, -2.5]);
    c.step(0.05);
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    for _ in 0..200 {
        position_setpoint(&mut c, [5.0, 0.0, -2.5]);
        c.step(0.05);
    }
    assert_eq!(heartbeat_mode(&c).0, Some(Px4Mode::Offboard));
    let p = local_position(&mut c);
    assert!(
        (p[0] - 5.0).abs() < 0.05 && p[1].abs() < 0.05 && (p[2] + 2.5).abs() < 0.05,
        "{p:?}"
    );
    // The client stops: after COM_OF_LOSS_T (1 s) the vehicle holds, and
    // says so during the step.
    let text = texts(&c.step(1.5));
    assert!(text.contains("Failsafe"), "{text}");
    assert_eq!(heartbeat_mode(&c).0, Some(Px4Mode::Hold));
    c.step(5.0);
    let q = local_position(&mut c);
    assert!(
        (q[0] - 5.0).abs() < 0.1 && (q[2] + 2.5).abs() < 0.1,
        "{q:?}"
    );
}

#[test]
fn lockstep_flies_the_same_messages_to_the_same_state_bit_for_bit() {
    // Setpoints 1 m north of wherever the vehicle is when each arrives
    // (LOCAL_OFFSET_NED): each is read against the state the step before
    // it left, so two flights of the same messages end in the same state.
    let fly = || {
        let r = rig(ground_session(), Pacing::Lockstep);
        let mut c = Client::new(r.addr);
        c.command(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, NAN7);
        c.step(3.0);
        let north = |c: &mut Client| {
            setpoint_in(c, MavFrame::MAV_FRAME_LOCAL_OFFSET_NED, [1.0, 0.0, 0.0]);
            c.step(0.05);
        };
        north(&mut c);
        assert_eq!(
            c.command(
                MavCmd::MAV_CMD_DO_SET_MODE,
                [1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            ),
            MavResult::MAV_RESULT_ACCEPTED
        );
        for _ in 0..60 {
            north(&mut c);
        }
        local_position(&mut c)
    };
    let (a, b) = (fly(), fly());
    assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "{a:?} vs {b:?}");
    assert!(a[0] > 0.5, "it flew north: {a:?}");
}

#[test]
fn two_udp_clients_and_a_tcp_one_all_get_telemetry() {
    let r = rig_on(
        ground_session(),
        Pacing::RealTime { speed: 1.0 },
        vec![
            "udpin://127.0.0.1:0".parse().unwrap(),
            "tcpin://127.0.0.1:0".parse().unwrap(),
        ],
    );
    let a = Client::new(r.addr);
    let b = Client::new(r.addr);
    let tcp = std::net::TcpStream::connect(r.vehicle.local_addrs()[1]).unwrap();
    tcp.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let attitude = |c: &Client| {
        c.wait(S, |m| matches!(m, MavMessage::ATTITUDE(_)).then_some(()))
            .is_some()
    };
    assert!(attitude(&a));
    assert!(attitude(&b));
    let mut reader = mavlink::MavlinkReader::new(tcp);
    let mut got = false;
    for _ in 0..200 {
        if let Ok((_, MavMessage::ATTITUDE(_))) = reader.read_any_message::<MavMessage>() {
            got = true;
            break;
        }
    }
    assert!(got, "the TCP client gets ATTITUDE");
}

#[test]
fn highres_imu_comes_from_the_virtual_sensors_when_there_are_some() {
    // No [sensors]: not sent, and a request is unsupported.
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_REQUEST_MESSAGE,
            [105.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_UNSUPPORTED
    );
    // The paper's circle with noisy sensors: the accelerometer feels the
    // thrust, about m g up along body z, which in FRD is z ≈ −9.81 m/s².
    let text = include_str!("../../../scenarios/paper-circle-noisy.toml");
    let scenario = quatcopter_scenario::parse(text, "noisy.toml").unwrap();
    let r = rig(Session::new("noisy", scenario), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    c.step(1.0);
    let MavMessage::HIGHRES_IMU(imu) = c.request(HIGHRES_IMU_DATA::ID) else {
        unreachable!()
    };
    assert!((imu.zacc + 9.81).abs() < 1.0, "{imu:?}");
    assert!(imu.xacc.abs() < 1.0 && imu.yacc.abs() < 1.0, "{imu:?}");
    assert!(
        imu.xgyro.abs() < 0.2 && imu.ygyro.abs() < 0.2 && imu.zgyro.abs() < 0.3,
        "{imu:?}"
    );
    assert_eq!(imu.time_usec, 1_000_000);
}

fn currents(messages: &[MavMessage]) -> Vec<u16> {
    messages
        .iter()
        .filter_map(|m| match m {
            MavMessage::MISSION_CURRENT(c) => Some(c.seq),
            _ => None,
        })
        .collect()
}

#[test]
fn setting_the_current_item_says_mission_current_once() {
    // Lockstep: no stream runs while the clock stands, so every
    // MISSION_CURRENT seen is one the mission service sent.
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let items = [
        waypoint(0, 10.0, 0.0),
        waypoint(1, 10.0, 10.0),
        waypoint(2, 0.0, 10.0),
    ];
    assert_eq!(c.upload(&items), MavMissionResult::MAV_MISSION_ACCEPTED);
    let quiet = Duration::from_millis(400);
    c.drain(quiet);
    let set_current = |c: &mut Client, seq: u16| {
        c.send(&MavMessage::MISSION_SET_CURRENT(
            mavlink::dialects::common::MISSION_SET_CURRENT_DATA {
                seq,
                target_system: SYSTEM,
                target_component: 1,
            },
        ));
        currents(&c.drain(quiet))
    };
    // A change, and the same item again: one MISSION_CURRENT each.
    assert_eq!(set_current(&mut c, 1), [1]);
    assert_eq!(set_current(&mut c, 1), [1]);
    // The command: one MISSION_CURRENT, before its COMMAND_ACK, none after.
    for _ in 0..2 {
        let (result, before) = c.command_told(
            MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT,
            [2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        assert_eq!(result, MavResult::MAV_RESULT_ACCEPTED);
        assert_eq!(currents(&before), [2]);
        assert_eq!(currents(&c.drain(quiet)), Vec::<u16>::new());
    }
    // Past the end: refused, with the reason.
    c.send(&MavMessage::MISSION_SET_CURRENT(
        mavlink::dialects::common::MISSION_SET_CURRENT_DATA {
            seq: 7,
            target_system: SYSTEM,
            target_component: 1,
        },
    ));
    let told = c.drain(quiet);
    assert!(told.iter().any(|m| matches!(
        m,
        MavMessage::MISSION_ACK(a) if a.mavtype == MavMissionResult::MAV_MISSION_INVALID_SEQUENCE
    )));
    assert!(
        texts(&told).contains("MISSION_SET_CURRENT refused"),
        "{}",
        texts(&told)
    );
    assert_eq!(currents(&told), Vec::<u16>::new());
}

#[test]
fn without_a_battery_model_the_battery_is_a_full_4s_pack_in_both_messages() {
    let r = rig(ground_session(), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let MavMessage::SYS_STATUS(s) = c.request(mavlink::dialects::common::SYS_STATUS_DATA::ID)
    else {
        unreachable!()
    };
    assert_eq!(
        (s.voltage_battery, s.current_battery, s.battery_remaining),
        (16_800, -1, 100)
    );
    let MavMessage::BATTERY_STATUS(b) =
        c.request(mavlink::dialects::common::BATTERY_STATUS_DATA::ID)
    else {
        unreachable!()
    };
    assert_eq!(b.voltages[..5], [4200, 4200, 4200, 4200, u16::MAX]);
    assert_eq!((b.battery_remaining, b.current_battery), (100, -1));
    assert_eq!((b.current_consumed, b.energy_consumed), (-1, -1));
}

/// The Crazyflie hovering on its 1-cell pack, rotor 2 losing 10 % of its
/// thrust at 0.5 s.
const CRAZYFLIE_ON_ITS_BATTERY: &str = r#"
[sim]
dt = 0.001
duration = 60.0

[vehicle]
preset = "crazyflie-2.1"

[vehicle.battery]

[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]

[initial]
position = [0.0, 0.0, 1.0]

[[fault]]
kind = "thrust_loss"
motor = 2
fraction = 0.1
at = 0.5
"#;

#[test]
fn a_modelled_battery_and_a_failure_are_the_worlds_in_sys_status_and_battery_status() {
    use mavlink::dialects::common::{
        BATTERY_STATUS_DATA, MavBatteryChargeState, MavSysStatusSensor, SYS_STATUS_DATA,
    };
    let scenario = quatcopter_scenario::parse(CRAZYFLIE_ON_ITS_BATTERY, "cf.toml").unwrap();
    let r = rig(Session::new("cf", scenario), Pacing::Lockstep);
    let mut c = Client::new(r.addr);
    let told = c.step(1.0);
    // The failure is said once, as it happens.
    let mut said = texts(&told);
    if !said.contains("Failure") {
        said += &c
            .wait(S, |m| {
                let t = texts(std::slice::from_ref(m));
                t.contains("Failure").then_some(t)
            })
            .unwrap_or_default();
    }
    assert!(
        said.contains("Failure: rotor 2 lost 10% of its thrust at t = 0.5 s"),
        "{said}"
    );
    let MavMessage::SYS_STATUS(s) = c.request(SYS_STATUS_DATA::ID) else {
        unreachable!()
    };
    // docs/vehicles.md's hover by hand: 2.13 A at 3.852 V from a full cell.
    assert!((3_830..=3_870).contains(&s.voltage_battery), "{s:?}");
    assert!((200..=225).contains(&s.current_battery), "{s:?}");
    assert_eq!(s.battery_remaining, 100, "{s:?}");
    let motors = MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS;
    assert!(s.onboard_control_sensors_present.contains(motors));
    assert!(!s.onboard_control_sensors_health.contains(motors), "{s:?}");
    assert!(
        s.onboard_control_sensors_health
            .contains(MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_BATTERY)
    );
    // Ten seconds on: the charge and energy drawn, I t and V I t.
    c.step(10.0);
    let MavMessage::BATTERY_STATUS(b) = c.request(BATTERY_STATUS_DATA::ID) else {
        unreachable!()
    };
    assert_eq!(b.voltages[1], u16::MAX, "one cell: {b:?}");
    assert!((3_780..=3_860).contains(&b.voltages[0]), "{b:?}");
    // 2.13 A × 11 s = 6.5 mAh; × 3.85 V = 90 J.
    assert!((6..=7).contains(&b.current_consumed), "{b:?}");
    assert_eq!(b.energy_consumed, 1, "hJ: {b:?}");
    assert_eq!(b.battery_remaining, 97, "{b:?}");
    assert_eq!(
        b.charge_state,
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_OK
    );
}
