//! Servers keep serving through garbage: 100 000 random and malformed
//! packets leave the vehicle flying and answering; a client that goes
//! silent triggers the link-loss failsafe it asked for.

#![allow(deprecated)]

mod common;

use std::time::{Duration, Instant};

use common::*;
use mavlink::MessageData;
use mavlink::dialects::common::{
    COMMAND_LONG_DATA, HEARTBEAT_DATA, LOCAL_POSITION_NED_DATA, MavCmd, MavMessage, MavModeFlag,
    MavParamType, MavResult, MavState, PARAM_SET_DATA, PositionTargetTypemask,
    SET_ATTITUDE_TARGET_DATA, SET_POSITION_TARGET_LOCAL_NED_DATA,
};
use quatcopter_mavlink::px4::Px4Mode;
use quatcopter_world::Pacing;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn long(command: MavCmd, target: u8, p: [f32; 7]) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1: p[0],
        param2: p[1],
        param3: p[2],
        param4: p[3],
        param5: p[4],
        param6: p[5],
        param7: p[6],
        command,
        target_system: target,
        target_component: 1,
        confirmation: 0,
    })
}

/// Airborne at the take-off height (2.5 m) over home, holding, at ×10.
fn airborne() -> (Rig, Client) {
    let r = rig(ground_session(), Pacing::RealTime { speed: 10.0 });
    let mut c = Client::new(r.addr);
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    assert_eq!(
        c.command(MavCmd::MAV_CMD_NAV_TAKEOFF, NAN7),
        MavResult::MAV_RESULT_ACCEPTED
    );
    // 2.5 m at 1.5 m/s peak: 3.1 s of simulated time, then settle.
    let end = Instant::now() + Duration::from_secs(30);
    loop {
        assert!(Instant::now() < end, "never reached hold");
        c.heartbeat();
        if let Some((Some(Px4Mode::Hold), _)) = mode(&c) {
            break;
        }
    }
    std::thread::sleep(Duration::from_millis(500));
    (r, c)
}

fn mode(c: &Client) -> Option<(Option<Px4Mode>, MavState)> {
    c.wait(Duration::from_secs(3), |m| match m {
        MavMessage::HEARTBEAT(h) => {
            Some((Px4Mode::from_custom_mode(h.custom_mode), h.system_status))
        }
        _ => None,
    })
}

fn position(c: &mut Client) -> [f32; 3] {
    match c.request(LOCAL_POSITION_NED_DATA::ID) {
        MavMessage::LOCAL_POSITION_NED(p) => [p.x, p.y, p.z],
        _ => unreachable!(),
    }
}

#[test]
fn a_hundred_thousand_bad_packets_leave_it_flying_and_answering() {
    let (r, mut c) = airborne();
    let before = position(&mut c);
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let garbage = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let valid = |c: &mut Client, rng: &mut ChaCha8Rng| -> Vec<u8> {
        let m = match rng.random_range(0..3) {
            0 => MavMessage::HEARTBEAT(HEARTBEAT_DATA::DEFAULT),
            1 => long(
                MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
                1,
                [0.0, 21196.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ),
            _ => long(MavCmd::MAV_CMD_NAV_LAND, 1, NAN7),
        };
        c.bytes(&m)
    };
    let mut kinds = [0usize; 7];
    for i in 0..100_000u32 {
        let kind = rng.random_range(0..7);
        kinds[kind] += 1;
        let bytes: Vec<u8> = match kind {
            // Random bytes, some starting like a frame.
            0 => {
                let n = rng.random_range(0..300);
                let mut b: Vec<u8> = (0..n).map(|_| rng.random()).collect();
                if n > 0 && rng.random_bool(0.5) {
                    b[0] = 0xFD;
                }
                b
            }
            // A valid frame (a disarm, a land) with a byte flipped: bad CRC.
            1 => {
                let mut b = valid(&mut c, &mut rng);
                let at = rng.random_range(1..b.len());
                b[at] ^= 1 << rng.random_range(0..8);
                b
            }
            // Wrong lengths: truncated, or the length byte changed.
            2 => {
                let mut b = valid(&mut c, &mut rng);
                if rng.random_bool(0.5) {
                    b.truncate(rng.random_range(1..b.len()));
                } else {
                    // Never the length it had: that would be a valid frame.
                    b[1] = b[1].wrapping_add(rng.random_range(1..=255));
                }
                b
            }
            // Unknown message ids.
            3 => {
                let mut b = valid(&mut c, &mut rng);
                let id: u32 = rng.random_range(20_000..0xFF_FFFF);
                b[7..10].copy_from_slice(&id.to_le_bytes()[..3]);
                b
            }
            // Valid commands for another system: a forced disarm, a land, a loop.
            4 => {
                let m = match rng.random_range(0..3) {
                    0 => long(
                        MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
                        42,
                        [0.0, 21196.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                    ),
                    1 => long(MavCmd::MAV_CMD_NAV_LAND, 42, NAN7),
                    _ => long(MavCmd::MAV_CMD_USER_2, 2, NAN7),
                };
                c.bytes(&m)
            }
            // NaN fields for this vehicle.
            5 => {
                let m = match rng.random_range(0..5) {
                    0 => MavMessage::PARAM_SET(PARAM_SET_DATA {
                        param_value: f32::NAN,
                        target_system: 1,
                        target_component: 1,
                        param_id: "QC_KPT_X".into(),
                        param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
                    }),
                    1 => MavMessage::SET_ATTITUDE_TARGET(SET_ATTITUDE_TARGET_DATA {
                        time_boot_ms: 0,
                        q: [f32::NAN; 4],
                        body_roll_rate: f32::NAN,
                        body_pitch_rate: 0.0,
                        body_yaw_rate: 0.0,
                        thrust: f32::NAN,
                        target_system: 1,
                        target_component: 1,
                        type_mask: mavlink::dialects::common::AttitudeTargetTypemask::empty(),
                        thrust_body: [f32::NAN; 3],
                    }),
                    2 => MavMessage::SET_POSITION_TARGET_LOCAL_NED(
                        SET_POSITION_TARGET_LOCAL_NED_DATA {
                            time_boot_ms: 0,
                            x: f32::NAN,
                            y: 0.0,
                            z: f32::INFINITY,
                            vx: f32::NAN,
                            vy: 0.0,
                            vz: 0.0,
                            afx: 0.0,
                            afy: 0.0,
                            afz: 0.0,
                            yaw: f32::NAN,
                            yaw_rate: f32::NAN,
                            type_mask: PositionTargetTypemask::empty(),
                            target_system: 1,
                            target_component: 1,
                            coordinate_frame:
                                mavlink::dialects::common::MavFrame::MAV_FRAME_LOCAL_NED,
                        },
                    ),
                    3 => long(MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL, 1, [f32::NAN; 7]),
                    _ => long(MavCmd::MAV_CMD_DO_CHANGE_SPEED, 1, [f32::NAN; 7]),
                };
                c.bytes(&m)
            }
            // MAVLink 1 noise.
            _ => {
                let n = rng.random_range(6..40);
                let mut b: Vec<u8> = (0..n).map(|_| rng.random()).collect();
                b[0] = 0xFE;
                b
            }
        };
        let _ = garbage.send_to(&bytes, r.addr);
        if i % 1000 == 999 {
            c.heartbeat();
            std::thread::sleep(Duration::from_millis(2));
        }
    }
    assert!(kinds.iter().all(|&k| k > 10_000), "{kinds:?}");
    std::thread::sleep(Duration::from_millis(500));
    for m in c.drain(Duration::from_millis(300)) {
        if let MavMessage::STATUSTEXT(t) = m {
            let s = t.text.to_str().unwrap_or("").to_owned();
            assert!(!s.contains("stopped"), "{s}");
        }
    }
    let snap = r.engine.handle().latest();
    assert_eq!(
        snap.status.name, "ok",
        "{:?} mode {:?}",
        snap.status, snap.mode
    );
    // Still flying, armed, holding where it was; still answering.
    let (m, status) = mode(&c).expect("a heartbeat after the flood");
    assert_eq!(
        (m, status),
        (Some(Px4Mode::Hold), MavState::MAV_STATE_ACTIVE)
    );
    let after = position(&mut c);
    for k in 0..3 {
        assert!((after[k] - before[k]).abs() < 0.1, "{before:?} → {after:?}");
    }
    assert_eq!(
        c.command(
            MavCmd::MAV_CMD_REQUEST_MESSAGE,
            [148.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    c.send(&MavMessage::PARAM_REQUEST_READ(
        mavlink::dialects::common::PARAM_REQUEST_READ_DATA {
            param_index: -1,
            target_system: 1,
            target_component: 1,
            param_id: "QC_KPT_X".into(),
        },
    ));
    let v = c
        .wait(Duration::from_secs(5), |m| match m {
            MavMessage::PARAM_VALUE(v) if v.param_id.to_str().unwrap_or("") == "QC_KPT_X" => {
                Some(v.param_value)
            }
            _ => None,
        })
        .expect("a parameter read answered");
    assert_eq!(v, 1.0, "the NaN sets were refused");
    eprintln!("frames dropped by the full queue: {}", r.vehicle.dropped());
}

#[test]
fn a_client_that_goes_silent_triggers_the_link_loss_failsafe() {
    let (_r, mut c) = airborne();
    // NAV_DLL_ACT 2: return; COM_DL_LOSS_T 5 s.
    for (name, value, kind) in [
        (
            "NAV_DLL_ACT",
            f32::from_bits(2),
            MavParamType::MAV_PARAM_TYPE_INT32,
        ),
        ("COM_DL_LOSS_T", 5.0, MavParamType::MAV_PARAM_TYPE_REAL32),
    ] {
        c.send(&MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: value,
            target_system: 1,
            target_component: 1,
            param_id: name.into(),
            param_type: kind,
        }));
        let got = c
            .wait(Duration::from_secs(5), |m| match m {
                MavMessage::PARAM_VALUE(v) if v.param_id.to_str().unwrap_or("") == name => {
                    Some(v.param_value)
                }
                _ => None,
            })
            .unwrap();
        assert_eq!(got.to_bits(), value.to_bits(), "{name}");
    }
    // Silence: at ×10, 5 simulated seconds are half a wall second.
    let end = Instant::now() + Duration::from_secs(10);
    let mut said = String::new();
    let mut returned = false;
    while Instant::now() < end && (!returned || said.is_empty()) {
        for m in c.drain(Duration::from_millis(100)) {
            match m {
                MavMessage::HEARTBEAT(h) => {
                    returned |= Px4Mode::from_custom_mode(h.custom_mode) == Some(Px4Mode::Return);
                    assert!(
                        h.base_mode
                            .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED)
                            || returned
                    );
                }
                MavMessage::STATUSTEXT(t) => {
                    let s = t.text.to_str().unwrap_or("").to_owned();
                    if s.contains("link lost") {
                        said = s;
                    }
                }
                _ => {}
            }
        }
    }
    assert!(returned, "the vehicle returns when the link is lost");
    assert!(said.contains("Failsafe"), "{said}");
}
