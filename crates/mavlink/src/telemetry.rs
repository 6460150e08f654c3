//! Telemetry: the live session's snapshot as MAVLink messages, and the
//! streams that send them at PX4's default rates.
//!
//! Rates are PX4's for a normal (ground-station) link (its
//! `mavlink_main.cpp`, `MAVLINK_MODE_NORMAL`), in simulated time: HEARTBEAT
//! 1 Hz (also every wall second, so a paused or lockstep clock still shows
//! the vehicle alive), SYS_STATUS 1, EXTENDED_SYS_STATE 1, ATTITUDE 15,
//! ATTITUDE_QUATERNION 10, LOCAL_POSITION_NED 1, GLOBAL_POSITION_INT 5,
//! GPS_RAW_INT 1, GPS_GLOBAL_ORIGIN 1, HOME_POSITION 0.5, VFR_HUD 4,
//! ALTITUDE 1, BATTERY_STATUS 0.5, and (as PX4's onboard link) SYSTEM_TIME 1,
//! MISSION_CURRENT 1 (and on every change) and, when the scenario has
//! `[sensors]`, HIGHRES_IMU 50 from the virtual sensors. `SET_MESSAGE_INTERVAL` and
//! `REQUEST_MESSAGE` change or ask for any of them, and AUTOPILOT_VERSION.
//!
//! Times: `time_boot_ms` and `time_usec` are the simulated clock;
//! SYSTEM_TIME's Unix time is the wall clock at the session's start plus
//! the simulated time.
//!
//! The battery is a documented constant: a full 4S pack (4 × 4.2 V =
//! 16.8 V, 100 %), since the simulator models no battery. GPS is a perfect
//! 3-D fix from the true state (16 satellites, HDOP 0.8, VDOP 1.2).

use mavlink::dialects::common::{
    ALTITUDE_DATA, ATTITUDE_DATA, ATTITUDE_QUATERNION_DATA, AUTOPILOT_VERSION_DATA,
    BATTERY_STATUS_DATA, EXTENDED_SYS_STATE_DATA, GLOBAL_POSITION_INT_DATA, GPS_GLOBAL_ORIGIN_DATA,
    GPS_RAW_INT_DATA, GpsFixType, HEARTBEAT_DATA, HIGHRES_IMU_DATA, HOME_POSITION_DATA,
    HighresImuUpdatedFlags, LOCAL_POSITION_NED_DATA, MISSION_CURRENT_DATA, MavAutopilot,
    MavBatteryChargeState, MavBatteryFault, MavBatteryFunction, MavBatteryMode, MavBatteryType,
    MavLandedState, MavMessage, MavModeFlag, MavProtocolCapability, MavState, MavSysStatusSensor,
    MavSysStatusSensorExtended, MavType, MavVtolState, MissionState, SYS_STATUS_DATA,
    SYSTEM_TIME_DATA, VFR_HUD_DATA,
};
use nalgebra::{UnitQuaternion, Vector3};
use quatcopter_world::{FlightMode as Mode, LandedState, Snapshot};

use crate::px4::Px4Mode;
use quatcopter_core::environment::geodetic::{Origin, to_e7};
use quatcopter_core::math::frames::{self, EulerNed};

/// Battery voltage reported, mV: a full 4S pack.
pub const BATTERY_MV: u16 = 16_800;
/// PX4 version reported in AUTOPILOT_VERSION (v1.15.0, official):
/// clients written for PX4 pick their code paths by it.
pub const PX4_VERSION: u32 = (1 << 24) | (15 << 16) | 0xFF;
/// AUTOPILOT_VERSION's `uid`: "QUATCOPT".
pub const UID: u64 = u64::from_be_bytes(*b"QUATCOPT");

/// What a stream needs besides the snapshot.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    /// The local origin's geodetic point.
    pub origin: Origin,
    /// The mode a client selected last (shown while landed).
    pub selected: Px4Mode,
    /// Unix time of the session's start, µs.
    pub start_unix_us: u64,
}

/// Message ids.
pub mod id {
    /// HEARTBEAT.
    pub const HEARTBEAT: u32 = 0;
    /// SYS_STATUS.
    pub const SYS_STATUS: u32 = 1;
    /// SYSTEM_TIME.
    pub const SYSTEM_TIME: u32 = 2;
    /// GPS_RAW_INT.
    pub const GPS_RAW_INT: u32 = 24;
    /// ATTITUDE.
    pub const ATTITUDE: u32 = 30;
    /// ATTITUDE_QUATERNION.
    pub const ATTITUDE_QUATERNION: u32 = 31;
    /// LOCAL_POSITION_NED.
    pub const LOCAL_POSITION_NED: u32 = 32;
    /// GLOBAL_POSITION_INT.
    pub const GLOBAL_POSITION_INT: u32 = 33;
    /// MISSION_CURRENT.
    pub const MISSION_CURRENT: u32 = 42;
    /// GPS_GLOBAL_ORIGIN.
    pub const GPS_GLOBAL_ORIGIN: u32 = 49;
    /// VFR_HUD.
    pub const VFR_HUD: u32 = 74;
    /// AUTOPILOT_VERSION.
    pub const AUTOPILOT_VERSION: u32 = 148;
    /// BATTERY_STATUS.
    pub const BATTERY_STATUS: u32 = 147;
    /// ALTITUDE.
    pub const ALTITUDE: u32 = 141;
    /// HIGHRES_IMU.
    pub const HIGHRES_IMU: u32 = 105;
    /// HOME_POSITION.
    pub const HOME_POSITION: u32 = 242;
    /// EXTENDED_SYS_STATE.
    pub const EXTENDED_SYS_STATE: u32 = 245;
}

/// The streamed messages and their default rates, Hz (of simulated time).
pub const STREAMS: &[(u32, f64)] = &[
    (id::SYS_STATUS, 1.0),
    (id::EXTENDED_SYS_STATE, 1.0),
    (id::ATTITUDE, 15.0),
    (id::ATTITUDE_QUATERNION, 10.0),
    (id::LOCAL_POSITION_NED, 1.0),
    (id::GLOBAL_POSITION_INT, 5.0),
    (id::GPS_RAW_INT, 1.0),
    (id::GPS_GLOBAL_ORIGIN, 1.0),
    (id::HOME_POSITION, 0.5),
    (id::VFR_HUD, 4.0),
    (id::ALTITUDE, 1.0),
    (id::BATTERY_STATUS, 0.5),
    (id::SYSTEM_TIME, 1.0),
    (id::MISSION_CURRENT, 1.0),
    (id::HIGHRES_IMU, 50.0),
];

/// The messages this vehicle can send (streamed or on request).
#[must_use]
pub fn can_send(message_id: u32) -> bool {
    message_id == id::HEARTBEAT
        || message_id == id::AUTOPILOT_VERSION
        || STREAMS.iter().any(|(m, _)| *m == message_id)
}

/// One stream: its interval (`None`: off) and when it is next due, in
/// simulated s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stream {
    message_id: u32,
    interval: Option<f64>,
    next: f64,
}

/// The streams of one link.
#[derive(Debug, Clone, PartialEq)]
pub struct Streams {
    streams: Vec<Stream>,
}

impl Default for Streams {
    fn default() -> Self {
        Self {
            streams: STREAMS
                .iter()
                .map(|&(m, hz)| Stream {
                    message_id: m,
                    interval: (hz > 0.0).then(|| 1.0 / hz),
                    next: 0.0,
                })
                .collect(),
        }
    }
}

impl Streams {
    /// Sets `message_id`'s interval (`None`: off; the default rate when
    /// `default`). Returns false for a message that is not streamed.
    pub fn set(&mut self, message_id: u32, interval: Option<f64>, default: bool) -> bool {
        let Some(s) = self.streams.iter_mut().find(|s| s.message_id == message_id) else {
            return false;
        };
        s.interval = if default {
            STREAMS
                .iter()
                .find(|(m, _)| *m == message_id)
                .and_then(|&(_, hz)| (hz > 0.0).then(|| 1.0 / hz))
        } else {
            interval
        };
        s.next = 0.0;
        true
    }

    /// The interval of `message_id`, s (`None`: off or not streamed).
    #[must_use]
    pub fn interval(&self, message_id: u32) -> Option<f64> {
        self.streams
            .iter()
            .find(|s| s.message_id == message_id)
            .and_then(|s| s.interval)
    }

    /// The messages due at simulated time `t` (each at most once; a stream
    /// that fell behind waits a whole interval from now).
    pub fn due(&mut self, t: f64) -> Vec<u32> {
        let mut out = Vec::new();
        for s in &mut self.streams {
            let Some(dt) = s.interval else { continue };
            if t + 1e-9 >= s.next {
                out.push(s.message_id);
                s.next = if t - s.next < dt { s.next + dt } else { t + dt };
            }
        }
        out
    }

    /// The clock went back (a reset): every stream is due again.
    pub fn restart(&mut self) {
        for s in &mut self.streams {
            s.next = 0.0;
        }
    }
}

fn ms(t: f64) -> u32 {
    (t * 1e3).max(0.0) as u32
}

fn us(t: f64) -> u64 {
    (t * 1e6).max(0.0) as u64
}

/// The vehicle's attitude as MAVLink's quaternion and Euler angles.
fn attitude(s: &Snapshot) -> (UnitQuaternion<f64>, EulerNed, Vector3<f64>) {
    let [w, x, y, z] = s.vehicle.attitude_ib;
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let q_ned = frames::attitude_to_ned(&q);
    let rates = frames::flu_to_frd(&Vector3::from(s.vehicle.rates_b));
    (q_ned, frames::euler_ned(&q_ned), rates)
}

/// The vehicle's heading as MAVLink's, rad.
fn heading(s: &Snapshot) -> f64 {
    attitude(s).1.yaw
}

/// Whether the run still flies (not crashed, diverged or non-finite).
fn flying(s: &Snapshot) -> bool {
    s.status.name == "ok"
}

/// HEARTBEAT.
#[must_use]
pub fn heartbeat(s: &Snapshot, ctx: &Context) -> MavMessage {
    let mode = Px4Mode::of(&s.mode, ctx.selected);
    let mut base = mode.base_mode();
    if s.flight.armed {
        base |= MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED;
    }
    let status = if !flying(s) {
        MavState::MAV_STATE_EMERGENCY
    } else if s.flight.armed {
        MavState::MAV_STATE_ACTIVE
    } else {
        MavState::MAV_STATE_STANDBY
    };
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: mode.custom_mode(),
        mavtype: MavType::MAV_TYPE_QUADROTOR,
        autopilot: MavAutopilot::MAV_AUTOPILOT_PX4,
        base_mode: base,
        system_status: status,
        mavlink_version: 3,
    })
}

/// AUTOPILOT_VERSION.
#[must_use]
pub fn autopilot_version() -> MavMessage {
    MavMessage::AUTOPILOT_VERSION(AUTOPILOT_VERSION_DATA {
        capabilities: MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MISSION_INT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2,
        uid: UID,
        flight_sw_version: PX4_VERSION,
        middleware_sw_version: PX4_VERSION,
        os_sw_version: 0,
        board_version: 0,
        vendor_id: 0,
        product_id: 0,
        flight_custom_version: [0; 8],
        middleware_custom_version: [0; 8],
        os_custom_version: [0; 8],
        uid2: [0; 18],
    })
}

/// The message `message_id` for snapshot `s`, or `None` for one this
/// vehicle does not send.
#[must_use]
pub fn message(message_id: u32, s: &Snapshot, ctx: &Context) -> Option<MavMessage> {
    let t = s.time;
    let p = Vector3::from(s.vehicle.position_i);
    let v = Vector3::from(s.vehicle.velocity_i);
    let p_ned = frames::enu_to_ned(&p);
    let v_ned = frames::enu_to_ned(&v);
    let g = ctx.origin.to_geodetic(&p);
    let home = Vector3::from(s.flight.home_i);
    let home_g = ctx.origin.to_geodetic(&home);
    let cdeg = |rad: f64| -> u16 {
        let d = rad.to_degrees().rem_euclid(360.0);
        ((d * 100.0).round() as u16) % 36_000
    };
    Some(match message_id {
        id::HEARTBEAT => heartbeat(s, ctx),
        id::AUTOPILOT_VERSION => autopilot_version(),
        id::SYS_STATUS => {
            let sensors = MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_GYRO
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_ACCEL
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_MAG
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_GPS
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_YAW_POSITION
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
                | MavSysStatusSensor::MAV_SYS_STATUS_AHRS
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_BATTERY
                | MavSysStatusSensor::MAV_SYS_STATUS_PREARM_CHECK;
            let health = if flying(s) {
                sensors
            } else {
                sensors
                    - MavSysStatusSensor::MAV_SYS_STATUS_PREARM_CHECK
                    - MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
            };
            MavMessage::SYS_STATUS(SYS_STATUS_DATA {
                onboard_control_sensors_present: sensors,
                onboard_control_sensors_enabled: sensors,
                onboard_control_sensors_health: health,
                load: 0,
                voltage_battery: BATTERY_MV,
                current_battery: -1,
                drop_rate_comm: 0,
                errors_comm: 0,
                errors_count1: 0,
                errors_count2: 0,
                errors_count3: 0,
                errors_count4: 0,
                battery_remaining: 100,
                onboard_control_sensors_present_extended: MavSysStatusSensorExtended::empty(),
                onboard_control_sensors_enabled_extended: MavSysStatusSensorExtended::empty(),
                onboard_control_sensors_health_extended: MavSysStatusSensorExtended::empty(),
            })
        }
        id::SYSTEM_TIME => MavMessage::SYSTEM_TIME(SYSTEM_TIME_DATA {
            time_unix_usec: ctx.start_unix_us + us(t),
            time_boot_ms: ms(t),
        }),
        id::ATTITUDE => {
            let (_, e, w) = attitude(s);
            MavMessage::ATTITUDE(ATTITUDE_DATA {
                time_boot_ms: ms(t),
                roll: e.roll as f32,
                pitch: e.pitch as f32,
                yaw: e.yaw as f32,
                rollspeed: w.x as f32,
                pitchspeed: w.y as f32,
                yawspeed: w.z as f32,
            })
        }
        id::ATTITUDE_QUATERNION => {
            let (q, _, w) = attitude(s);
            MavMessage::ATTITUDE_QUATERNION(ATTITUDE_QUATERNION_DATA {
                time_boot_ms: ms(t),
                q1: q.w as f32,
                q2: q.i as f32,
                q3: q.j as f32,
                q4: q.k as f32,
                rollspeed: w.x as f32,
                pitchspeed: w.y as f32,
                yawspeed: w.z as f32,
                repr_offset_q: [0.0; 4],
            })
        }
        id::LOCAL_POSITION_NED => MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
            time_boot_ms: ms(t),
            x: p_ned.x as f32,
            y: p_ned.y as f32,
            z: p_ned.z as f32,
            vx: v_ned.x as f32,
            vy: v_ned.y as f32,
            vz: v_ned.z as f32,
        }),
        id::GLOBAL_POSITION_INT => MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
            time_boot_ms: ms(t),
            lat: to_e7(g.latitude),
            lon: to_e7(g.longitude),
            alt: (g.altitude * 1e3).round() as i32,
            relative_alt: ((p.z - home.z) * 1e3).round() as i32,
            vx: (v_ned.x * 100.0).round() as i16,
            vy: (v_ned.y * 100.0).round() as i16,
            vz: (v_ned.z * 100.0).round() as i16,
            hdg: cdeg(heading(s)),
        }),
        id::GPS_RAW_INT => {
            let ground = v_ned.xy();
            MavMessage::GPS_RAW_INT(GPS_RAW_INT_DATA {
                time_usec: us(t),
                lat: to_e7(g.latitude),
                lon: to_e7(g.longitude),
                alt: (g.altitude * 1e3).round() as i32,
                eph: 80,
                epv: 120,
                vel: (ground.norm() * 100.0).round() as u16,
                cog: if ground.norm() > 0.1 {
                    cdeg(ground.y.atan2(ground.x))
                } else {
                    u16::MAX
                },
                fix_type: GpsFixType::GPS_FIX_TYPE_3D_FIX,
                satellites_visible: 16,
                alt_ellipsoid: (g.altitude * 1e3).round() as i32,
                h_acc: 500,
                v_acc: 800,
                vel_acc: 100,
                hdg_acc: 0,
                yaw: 0,
            })
        }
        id::GPS_GLOBAL_ORIGIN => {
            let o = ctx.origin.point();
            MavMessage::GPS_GLOBAL_ORIGIN(GPS_GLOBAL_ORIGIN_DATA {
                latitude: to_e7(o.latitude),
                longitude: to_e7(o.longitude),
                altitude: (o.altitude * 1e3).round() as i32,
                time_usec: us(t),
            })
        }
        id::HOME_POSITION => {
            let h = frames::enu_to_ned(&home);
            MavMessage::HOME_POSITION(HOME_POSITION_DATA {
                latitude: to_e7(home_g.latitude),
                longitude: to_e7(home_g.longitude),
                altitude: (home_g.altitude * 1e3).round() as i32,
                x: h.x as f32,
                y: h.y as f32,
                z: h.z as f32,
                q: [1.0, 0.0, 0.0, 0.0],
                approach_x: 0.0,
                approach_y: 0.0,
                approach_z: 0.0,
                time_usec: us(t),
            })
        }
        id::EXTENDED_SYS_STATE => MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
            vtol_state: MavVtolState::MAV_VTOL_STATE_UNDEFINED,
            landed_state: match s.flight.landed {
                LandedState::OnGround => MavLandedState::MAV_LANDED_STATE_ON_GROUND,
                LandedState::TakingOff => MavLandedState::MAV_LANDED_STATE_TAKEOFF,
                LandedState::InAir => MavLandedState::MAV_LANDED_STATE_IN_AIR,
                LandedState::Landing => MavLandedState::MAV_LANDED_STATE_LANDING,
            },
        }),
        id::VFR_HUD => {
            let air = s.wind_i.map_or(v, |w| v - Vector3::from(w)).norm();
            MavMessage::VFR_HUD(VFR_HUD_DATA {
                airspeed: air as f32,
                groundspeed: v.xy().norm() as f32,
                alt: g.altitude as f32,
                climb: v.z as f32,
                heading: (heading(s).to_degrees().rem_euclid(360.0).round() as i16) % 360,
                throttle: (100.0 * s.flight.thrust_to_weight / s.flight.max_thrust_to_weight)
                    .clamp(0.0, 100.0)
                    .round() as u16,
            })
        }
        id::ALTITUDE => {
            // Above the ground plane when the scenario has one; MAVLink's
            // "unknown" (below −1000, and −1) when not.
            let (terrain, clearance) = if s.flight.ground {
                (p.z, p.z)
            } else {
                (-1001.0, -1.0)
            };
            MavMessage::ALTITUDE(ALTITUDE_DATA {
                time_usec: us(t),
                altitude_monotonic: g.altitude as f32,
                altitude_amsl: g.altitude as f32,
                altitude_local: p.z as f32,
                altitude_relative: (p.z - home.z) as f32,
                altitude_terrain: terrain as f32,
                bottom_clearance: clearance as f32,
            })
        }
        id::BATTERY_STATUS => {
            let mut voltages = [u16::MAX; 10];
            voltages[..4].copy_from_slice(&[BATTERY_MV / 4; 4]);
            MavMessage::BATTERY_STATUS(BATTERY_STATUS_DATA {
                current_consumed: -1,
                energy_consumed: -1,
                temperature: i16::MAX,
                voltages,
                current_battery: -1,
                id: 0,
                battery_function: MavBatteryFunction::MAV_BATTERY_FUNCTION_ALL,
                mavtype: MavBatteryType::MAV_BATTERY_TYPE_LIPO,
                battery_remaining: 100,
                time_remaining: 0,
                charge_state: MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_OK,
                voltages_ext: [0; 4],
                mode: MavBatteryMode::MAV_BATTERY_MODE_UNKNOWN,
                fault_bitmask: MavBatteryFault::empty(),
            })
        }
        id::MISSION_CURRENT => mission_current(s),
        id::HIGHRES_IMU => return highres_imu(s, ctx),
        _ => return None,
    })
}

/// HIGHRES_IMU from the virtual sensors (FRD), when the scenario has them:
/// the gyroscope and accelerometer, the barometer as `pressure_alt` (above
/// mean sea level, and the ISA pressure at it as `abs_pressure`).
fn highres_imu(s: &Snapshot, ctx: &Context) -> Option<MavMessage> {
    let r = s.flight.readings?;
    let (w, f) = (r.gyro_b?, r.specific_force_b?);
    let w = frames::flu_to_frd(&w);
    let f = frames::flu_to_frd(&f);
    let mut fields = HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_XACC
        | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_YACC
        | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_ZACC
        | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_XGYRO
        | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_YGYRO
        | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_ZGYRO;
    let (pressure_alt, abs_pressure) = match r.barometer_z {
        Some(z) => {
            fields |= HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_PRESSURE_ALT
                | HighresImuUpdatedFlags::HIGHRES_IMU_UPDATED_ABS_PRESSURE;
            let h = ctx.origin.point().altitude + z;
            // ISA troposphere: p = 1013.25 hPa (1 − 2.25577e-5 h)^5.25588.
            (h, 1013.25 * (1.0 - 2.255_77e-5 * h).powf(5.255_88))
        }
        None => (0.0, 0.0),
    };
    Some(MavMessage::HIGHRES_IMU(HIGHRES_IMU_DATA {
        time_usec: us(s.time),
        xacc: f.x as f32,
        yacc: f.y as f32,
        zacc: f.z as f32,
        xgyro: w.x as f32,
        ygyro: w.y as f32,
        zgyro: w.z as f32,
        xmag: 0.0,
        ymag: 0.0,
        zmag: 0.0,
        abs_pressure: abs_pressure as f32,
        diff_pressure: 0.0,
        pressure_alt: pressure_alt as f32,
        temperature: 15.0,
        fields_updated: fields,
        id: 0,
    }))
}

/// MISSION_CURRENT.
#[must_use]
pub fn mission_current(s: &Snapshot) -> MavMessage {
    let m = &s.flight.mission;
    let in_mission = matches!(s.mode, Mode::Mission { .. });
    let state = if m.count == 0 {
        MissionState::MISSION_STATE_NO_MISSION
    } else if m.finished {
        MissionState::MISSION_STATE_COMPLETE
    } else if in_mission {
        MissionState::MISSION_STATE_ACTIVE
    } else if m.reached_total > 0 || m.current > 0 {
        MissionState::MISSION_STATE_PAUSED
    } else {
        MissionState::MISSION_STATE_NOT_STARTED
    };
    MavMessage::MISSION_CURRENT(MISSION_CURRENT_DATA {
        seq: m.current as u16,
        total: m.count as u16,
        mission_state: state,
        mission_mode: u8::from(in_mission),
        mission_id: 0,
        fence_id: 0,
        rally_points_id: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_fire_at_their_rates_and_catch_up_once() {
        let mut s = Streams::default();
        let mut attitude = 0;
        let mut t = 0.0;
        while t < 10.0 - 1e-9 {
            attitude += s.due(t).iter().filter(|m| **m == id::ATTITUDE).count();
            t += 0.001;
        }
        assert_eq!(attitude, 150, "15 Hz over 10 s");
        // A jump of 5 s sends each once, not 5 s worth.
        let burst = s.due(15.0);
        assert_eq!(burst.iter().filter(|m| **m == id::ATTITUDE).count(), 1);
        assert!(s.set(id::ATTITUDE, Some(0.5), false));
        assert_eq!(s.interval(id::ATTITUDE), Some(0.5));
        assert!(s.set(id::ATTITUDE, None, true));
        assert_eq!(s.interval(id::ATTITUDE), Some(1.0 / 15.0));
        assert!(s.set(id::ATTITUDE, None, false));
        assert_eq!(s.interval(id::ATTITUDE), None);
        assert!(!s.set(9999, None, false));
    }
}
