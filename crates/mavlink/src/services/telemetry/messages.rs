//! The snapshot as MAVLink messages (pure functions of a [`View`]): the
//! streamed telemetry, HEARTBEAT and AUTOPILOT_VERSION.
//!
//! Times: `time_boot_ms` and `time_usec` are the simulated clock. GPS is a
//! perfect 3-D fix from the true state (16 satellites, HDOP 0.8, VDOP 1.2).
//! The battery is [`Battery::of`]'s. Frames: [`NedState`], positions on
//! Earth: [`Site`].

use mavlink::MessageData;
use mavlink::dialects::common::{
    ALTITUDE_DATA, ATTITUDE_DATA, ATTITUDE_QUATERNION_DATA, AUTOPILOT_VERSION_DATA,
    BATTERY_STATUS_DATA, EXTENDED_SYS_STATE_DATA, GLOBAL_POSITION_INT_DATA, GPS_GLOBAL_ORIGIN_DATA,
    GPS_RAW_INT_DATA, GpsFixType, HEARTBEAT_DATA, HIGHRES_IMU_DATA, HOME_POSITION_DATA,
    HighresImuUpdatedFlags, LOCAL_POSITION_NED_DATA, MISSION_CURRENT_DATA, MavAutopilot,
    MavBatteryChargeState, MavBatteryFault, MavBatteryFunction, MavBatteryMode, MavBatteryType,
    MavLandedState, MavMessage, MavModeFlag, MavProtocolCapability, MavState, MavSysStatusSensor,
    MavSysStatusSensorExtended, MavType, MavVtolState, SYS_STATUS_DATA, SYSTEM_TIME_DATA,
    VFR_HUD_DATA,
};
use nalgebra::Vector3;
use quatcopter_core::environment::geodetic::to_e7;
use quatcopter_core::math::frames;

use crate::ned::NedState;
use crate::px4::Px4Mode;
use crate::services::mission::progress;
use crate::services::telemetry::battery::Battery;
use crate::services::time;
use crate::site::Site;
use crate::world::{FailingSensor, FailureView, LandedState, Snapshot};

/// PX4 version reported in AUTOPILOT_VERSION (v1.15.0, official):
/// clients written for PX4 pick their code paths by it.
pub(crate) const PX4_VERSION: u32 = (1 << 24) | (15 << 16) | 0xFF;
/// AUTOPILOT_VERSION's `uid`: "QUATCOPT".
pub(crate) const UID: u64 = u64::from_be_bytes(*b"QUATCOPT");

/// What a message is built from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View<'a> {
    /// The snapshot.
    pub(crate) snap: &'a Snapshot,
    /// Where the world is on Earth.
    pub(crate) site: Site,
    /// The PX4 mode reported.
    pub(crate) mode: Px4Mode,
    /// Unix time of the vehicle's start, µs.
    pub(crate) start_unix_us: u64,
}

fn ms(t: f64) -> u32 {
    (t * 1e3).max(0.0) as u32
}

fn us(t: f64) -> u64 {
    (t * 1e6).max(0.0) as u64
}

/// Whether the run still flies (not crashed, diverged or non-finite).
fn flying(s: &Snapshot) -> bool {
    s.status.name == "ok"
}

/// HEARTBEAT.
pub(crate) fn heartbeat(s: &Snapshot, mode: Px4Mode) -> MavMessage {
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
pub(crate) fn autopilot_version() -> MavMessage {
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
pub(crate) fn message(message_id: u32, view: &View<'_>) -> Option<MavMessage> {
    let s = view.snap;
    let t = s.time;
    let ned = NedState::of(s);
    let p = Vector3::from(s.vehicle.position_i);
    let v = Vector3::from(s.vehicle.velocity_i);
    let (p_ned, v_ned) = (ned.position_ned, ned.velocity_ned);
    let g = view.site.origin().to_geodetic(&p);
    let home = view.site.home_i();
    let home_g = view.site.home();
    let cdeg = |rad: f64| -> u16 {
        let d = rad.to_degrees().rem_euclid(360.0);
        ((d * 100.0).round() as u16) % 36_000
    };
    Some(match message_id {
        HEARTBEAT_DATA::ID => heartbeat(s, view.mode),
        AUTOPILOT_VERSION_DATA::ID => autopilot_version(),
        SYS_STATUS_DATA::ID => {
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
            let mut health = if flying(s) {
                sensors
            } else {
                sensors
                    - MavSysStatusSensor::MAV_SYS_STATUS_PREARM_CHECK
                    - MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
            };
            for f in &s.vehicle.failures {
                health -= failed_part(f);
            }
            let battery = Battery::of(s);
            MavMessage::SYS_STATUS(SYS_STATUS_DATA {
                onboard_control_sensors_present: sensors,
                onboard_control_sensors_enabled: sensors,
                onboard_control_sensors_health: health,
                load: 0,
                voltage_battery: battery.millivolts(),
                current_battery: battery.centiamps(),
                drop_rate_comm: 0,
                errors_comm: 0,
                errors_count1: 0,
                errors_count2: 0,
                errors_count3: 0,
                errors_count4: 0,
                battery_remaining: battery.percent(),
                onboard_control_sensors_present_extended: MavSysStatusSensorExtended::empty(),
                onboard_control_sensors_enabled_extended: MavSysStatusSensorExtended::empty(),
                onboard_control_sensors_health_extended: MavSysStatusSensorExtended::empty(),
            })
        }
        SYSTEM_TIME_DATA::ID => time::system_time(s, view.start_unix_us),
        ATTITUDE_DATA::ID => {
            let (e, w) = (ned.euler, ned.rates_frd);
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
        ATTITUDE_QUATERNION_DATA::ID => {
            let (q, w) = (ned.attitude_ned, ned.rates_frd);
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
        LOCAL_POSITION_NED_DATA::ID => MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
            time_boot_ms: ms(t),
            x: p_ned.x as f32,
            y: p_ned.y as f32,
            z: p_ned.z as f32,
            vx: v_ned.x as f32,
            vy: v_ned.y as f32,
            vz: v_ned.z as f32,
        }),
        GLOBAL_POSITION_INT_DATA::ID => MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
            time_boot_ms: ms(t),
            lat: to_e7(g.latitude),
            lon: to_e7(g.longitude),
            alt: (g.altitude * 1e3).round() as i32,
            relative_alt: ((p.z - home.z) * 1e3).round() as i32,
            vx: (v_ned.x * 100.0).round() as i16,
            vy: (v_ned.y * 100.0).round() as i16,
            vz: (v_ned.z * 100.0).round() as i16,
            hdg: cdeg(ned.euler.yaw),
        }),
        GPS_RAW_INT_DATA::ID => {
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
        GPS_GLOBAL_ORIGIN_DATA::ID => {
            let o = view.site.origin().point();
            MavMessage::GPS_GLOBAL_ORIGIN(GPS_GLOBAL_ORIGIN_DATA {
                latitude: to_e7(o.latitude),
                longitude: to_e7(o.longitude),
                altitude: (o.altitude * 1e3).round() as i32,
                time_usec: us(t),
            })
        }
        HOME_POSITION_DATA::ID => {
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
        EXTENDED_SYS_STATE_DATA::ID => MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
            vtol_state: MavVtolState::MAV_VTOL_STATE_UNDEFINED,
            landed_state: match s.flight.landed {
                LandedState::OnGround => MavLandedState::MAV_LANDED_STATE_ON_GROUND,
                LandedState::TakingOff => MavLandedState::MAV_LANDED_STATE_TAKEOFF,
                LandedState::InAir => MavLandedState::MAV_LANDED_STATE_IN_AIR,
                LandedState::Landing => MavLandedState::MAV_LANDED_STATE_LANDING,
            },
        }),
        VFR_HUD_DATA::ID => {
            let air = s.wind_i.map_or(v, |w| v - Vector3::from(w)).norm();
            MavMessage::VFR_HUD(VFR_HUD_DATA {
                airspeed: air as f32,
                groundspeed: v.xy().norm() as f32,
                alt: g.altitude as f32,
                climb: v.z as f32,
                heading: (ned.euler.yaw.to_degrees().rem_euclid(360.0).round() as i16) % 360,
                throttle: (100.0 * s.flight.thrust_to_weight / s.flight.max_thrust_to_weight)
                    .clamp(0.0, 100.0)
                    .round() as u16,
            })
        }
        ALTITUDE_DATA::ID => {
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
        BATTERY_STATUS_DATA::ID => {
            let battery = Battery::of(s);
            let cell_failed = s.vehicle.failures.iter().any(|f| f.battery);
            MavMessage::BATTERY_STATUS(BATTERY_STATUS_DATA {
                current_consumed: battery.consumed_mah(),
                energy_consumed: battery.consumed_hectojoules(),
                temperature: i16::MAX,
                voltages: battery.cell_millivolts(),
                current_battery: battery.centiamps(),
                id: 0,
                battery_function: MavBatteryFunction::MAV_BATTERY_FUNCTION_ALL,
                mavtype: MavBatteryType::MAV_BATTERY_TYPE_LIPO,
                battery_remaining: battery.percent(),
                time_remaining: 0,
                charge_state: charge_state(&battery, cell_failed),
                voltages_ext: [0; 4],
                mode: MavBatteryMode::MAV_BATTERY_MODE_UNKNOWN,
                fault_bitmask: if cell_failed {
                    MavBatteryFault::MAV_BATTERY_FAULT_CELL_FAIL
                } else {
                    MavBatteryFault::empty()
                },
            })
        }
        MISSION_CURRENT_DATA::ID => progress::current(s),
        HIGHRES_IMU_DATA::ID => return highres_imu(view),
        _ => return None,
    })
}

/// The SYS_STATUS sensor bit a failure makes unhealthy: a stopped or
/// damaged motor the motor outputs, a failed cell the battery, a sensor
/// its own.
fn failed_part(f: &FailureView) -> MavSysStatusSensor {
    let mut bits = MavSysStatusSensor::empty();
    if f.motor.is_some() {
        bits |= MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS;
    }
    if f.battery {
        bits |= MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_BATTERY;
    }
    bits |= match f.sensor {
        None => MavSysStatusSensor::empty(),
        Some(FailingSensor::Gyro) => MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_GYRO,
        Some(FailingSensor::Accelerometer) => MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_ACCEL,
        Some(FailingSensor::Position) => MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_GPS,
        Some(FailingSensor::Barometer) => {
            MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
        }
        Some(FailingSensor::Magnetometer) => MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_MAG,
    };
    bits
}

/// BATTERY_STATUS's charge state: emergency once the run stopped on it,
/// unhealthy with a failed cell (the message's definition asks it of a
/// fault bit), else by the charge left (PX4's default thresholds
/// `BAT_LOW_THR` 15 %, `BAT_CRIT_THR` 7 %).
fn charge_state(b: &Battery, cell_failed: bool) -> MavBatteryChargeState {
    if b.empty {
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_EMERGENCY
    } else if cell_failed {
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_UNHEALTHY
    } else if b.remaining < 0.07 {
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_CRITICAL
    } else if b.remaining < 0.15 {
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_LOW
    } else {
        MavBatteryChargeState::MAV_BATTERY_CHARGE_STATE_OK
    }
}

/// HIGHRES_IMU from the virtual sensors (FRD), when the scenario has them:
/// the gyroscope and accelerometer, the barometer as `pressure_alt` (above
/// mean sea level, and the ISA pressure at it as `abs_pressure`).
fn highres_imu(view: &View<'_>) -> Option<MavMessage> {
    let s = view.snap;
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
            let h = view.site.amsl(z);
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
