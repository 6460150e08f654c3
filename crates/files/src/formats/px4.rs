//! PX4's messages as a run fills them: the uORB definitions (field names and
//! types as PX4-Autopilot's `msg/` declares them, constants left out), and
//! [`Px4Log`], which writes a run as PX4's logger would, in PX4's frames
//! (NED, FRD) through `quatcopter_core::math::frames`.
//!
//! Topics, per vehicle (its `multi_id`), every log row unless said:
//!
//! - `vehicle_local_position`, `vehicle_attitude`, `vehicle_angular_velocity`:
//!   the state the controller read (the estimate when the scenario flies
//!   sensors, else the true state), as PX4's estimator publishes them; their
//!   `_groundtruth` twins (PX4's simulation topics, same fields): the true
//!   state;
//! - `actuator_motors`: the motor commands `U` in PX4's quad-X numbering;
//! - `vehicle_local_position_setpoint`, `vehicle_attitude_setpoint`,
//!   `vehicle_rates_setpoint`: the cascade's references;
//! - `sensor_combined` (with `[sensors]`): the ideal IMU at the logged state
//!   ([`IdealImu`]);
//! - `battery_status`: from the battery columns when the log has them (every
//!   row), else PX4's "unknown" values once a simulated second;
//! - `vehicle_status`: armed, in offboard (or mission) mode, once a
//!   simulated second and at the first row.
//!
//! `docs/files.md` lists every field written and its source.
//!
//! (Over 500 lines: PX4's ten message definitions are tables of one field a
//! line, about 300 lines, kept beside the code that fills them.)

use std::io::{self, Write};

use quatcopter_core::math::frames;
use quatcopter_core::nalgebra::{UnitQuaternion, Vector3};
use quatcopter_core::trajectory::Trajectory;
use quatcopter_scenario::Scenario;

use super::track::{IdealImu, ImuReading, TrackColumns, TrackRow};
use super::ulog::{FieldValue, Layout, Record, Slot, UlogWriter};

/// A uORB message: its `.msg` fields, `(type, name)`, in the file's order.
pub type Definition = &'static [(&'static str, &'static str)];

/// `msg/versioned/VehicleLocalPosition.msg` (also `…_groundtruth`).
pub const VEHICLE_LOCAL_POSITION: Definition = &[
    ("uint64", "timestamp"),
    ("uint64", "timestamp_sample"),
    ("bool", "xy_valid"),
    ("bool", "z_valid"),
    ("bool", "v_xy_valid"),
    ("bool", "v_z_valid"),
    ("float32", "x"),
    ("float32", "y"),
    ("float32", "z"),
    ("float32[2]", "delta_xy"),
    ("uint8", "xy_reset_counter"),
    ("float32", "delta_z"),
    ("uint8", "z_reset_counter"),
    ("float32", "vx"),
    ("float32", "vy"),
    ("float32", "vz"),
    ("float32", "z_deriv"),
    ("float32[2]", "delta_vxy"),
    ("uint8", "vxy_reset_counter"),
    ("float32", "delta_vz"),
    ("uint8", "vz_reset_counter"),
    ("float32", "ax"),
    ("float32", "ay"),
    ("float32", "az"),
    ("float32", "heading"),
    ("float32", "heading_var"),
    ("float32", "unaided_heading"),
    ("float32", "delta_heading"),
    ("uint8", "heading_reset_counter"),
    ("bool", "heading_good_for_control"),
    ("float32", "tilt_var"),
    ("bool", "xy_global"),
    ("bool", "z_global"),
    ("uint64", "ref_timestamp"),
    ("float64", "ref_lat"),
    ("float64", "ref_lon"),
    ("float32", "ref_alt"),
    ("bool", "dist_bottom_valid"),
    ("float32", "dist_bottom"),
    ("float32", "dist_bottom_var"),
    ("float32", "delta_dist_bottom"),
    ("uint8", "dist_bottom_reset_counter"),
    ("uint8", "dist_bottom_sensor_bitfield"),
    ("float32", "eph"),
    ("float32", "epv"),
    ("float32", "evh"),
    ("float32", "evv"),
    ("bool", "dead_reckoning"),
    ("float32", "vxy_max"),
    ("float32", "vz_max"),
    ("float32", "hagl_min"),
    ("float32", "hagl_max_z"),
    ("float32", "hagl_max_xy"),
];

/// `msg/versioned/VehicleAttitude.msg` (also `…_groundtruth`).
pub const VEHICLE_ATTITUDE: Definition = &[
    ("uint64", "timestamp"),
    ("uint64", "timestamp_sample"),
    ("float32[4]", "q"),
    ("float32[4]", "delta_q_reset"),
    ("uint8", "quat_reset_counter"),
];

/// `msg/versioned/VehicleAngularVelocity.msg` (also `…_groundtruth`).
pub const VEHICLE_ANGULAR_VELOCITY: Definition = &[
    ("uint64", "timestamp"),
    ("uint64", "timestamp_sample"),
    ("float32[3]", "xyz"),
    ("float32[3]", "xyz_derivative"),
];

/// `msg/versioned/ActuatorMotors.msg`.
pub const ACTUATOR_MOTORS: Definition = &[
    ("uint64", "timestamp"),
    ("uint64", "timestamp_sample"),
    ("uint16", "reversible_flags"),
    ("float32[12]", "control"),
];

/// `msg/SensorCombined.msg`.
pub const SENSOR_COMBINED: Definition = &[
    ("uint64", "timestamp"),
    ("float32[3]", "gyro_rad"),
    ("uint32", "gyro_integral_dt"),
    ("int32", "accelerometer_timestamp_relative"),
    ("float32[3]", "accelerometer_m_s2"),
    ("uint32", "accelerometer_integral_dt"),
    ("uint8", "accelerometer_clipping"),
    ("uint8", "gyro_clipping"),
    ("uint8", "accel_calibration_count"),
    ("uint8", "gyro_calibration_count"),
];

/// `msg/VehicleLocalPositionSetpoint.msg`.
pub const VEHICLE_LOCAL_POSITION_SETPOINT: Definition = &[
    ("uint64", "timestamp"),
    ("float32", "x"),
    ("float32", "y"),
    ("float32", "z"),
    ("float32", "yaw"),
    ("float32", "yawspeed"),
    ("float32", "vx"),
    ("float32", "vy"),
    ("float32", "vz"),
    ("float32[3]", "acceleration"),
    ("float32[3]", "jerk"),
    ("float32[3]", "thrust"),
];

/// `msg/versioned/VehicleAttitudeSetpoint.msg`.
pub const VEHICLE_ATTITUDE_SETPOINT: Definition = &[
    ("uint64", "timestamp"),
    ("float32", "yaw_sp_move_rate"),
    ("float32[4]", "q_d"),
    ("float32[3]", "thrust_body"),
    ("bool", "reset_integral"),
    ("bool", "fw_control_yaw_wheel"),
];

/// `msg/versioned/VehicleRatesSetpoint.msg`.
pub const VEHICLE_RATES_SETPOINT: Definition = &[
    ("uint64", "timestamp"),
    ("float32", "roll"),
    ("float32", "pitch"),
    ("float32", "yaw"),
    ("float32[3]", "thrust_body"),
    ("bool", "reset_integral"),
];

/// `msg/versioned/BatteryStatus.msg`.
pub const BATTERY_STATUS: Definition = &[
    ("uint64", "timestamp"),
    ("uint8", "id"),
    ("bool", "connected"),
    ("float32", "voltage_v"),
    ("float32", "current_a"),
    ("float32", "current_average_a"),
    ("float32", "discharged_mah"),
    ("float32", "remaining"),
    ("float32", "scale"),
    ("float32", "time_remaining_s"),
    ("float32", "temperature"),
    ("uint8", "priority"),
    ("uint16", "interface_error"),
    ("float32[14]", "voltage_cell_v"),
    ("float32", "max_cell_voltage_delta"),
    ("bool", "is_powering_off"),
    ("bool", "is_required"),
    ("uint8", "warning"),
    ("uint16", "faults"),
    ("float32", "ocv_estimate"),
    ("float32", "ocv_estimate_filtered"),
    ("float32", "volt_based_soc_estimate"),
    ("float32", "voltage_prediction"),
    ("float32", "prediction_error"),
    ("float32", "estimation_covariance_norm"),
    ("uint8", "cell_count"),
    ("uint8", "source"),
    ("uint16", "capacity"),
    ("uint16", "cycle_count"),
    ("uint16", "average_time_to_empty"),
    ("char[32]", "serial_number"),
    ("uint16", "manufacture_date"),
    ("uint16", "state_of_health"),
    ("uint16", "max_error"),
    ("float32", "design_capacity_wh"),
    ("float32", "full_charge_capacity_wh"),
    ("float32", "remaining_capacity_wh"),
    ("uint16", "over_discharge_count"),
    ("float32", "nominal_voltage"),
    ("float32", "internal_resistance_estimate"),
];

/// `msg/versioned/VehicleStatus.msg`.
pub const VEHICLE_STATUS: Definition = &[
    ("uint64", "timestamp"),
    ("uint64", "armed_time"),
    ("uint64", "takeoff_time"),
    ("uint8", "arming_state"),
    ("uint8", "latest_arming_reason"),
    ("uint8", "latest_disarming_reason"),
    ("uint64", "nav_state_timestamp"),
    ("uint8", "nav_state_user_intention"),
    ("uint8", "nav_state"),
    ("uint8", "executor_in_charge"),
    ("uint32", "valid_nav_states_mask"),
    ("uint32", "can_set_nav_states_mask"),
    ("uint16", "failure_detector_status"),
    ("uint8", "hil_state"),
    ("uint8", "vehicle_type"),
    ("bool", "failsafe"),
    ("bool", "failsafe_and_user_took_over"),
    ("uint8", "failsafe_defer_state"),
    ("bool", "gcs_connection_lost"),
    ("uint8", "gcs_connection_lost_counter"),
    ("bool", "high_latency_data_link_lost"),
    ("bool", "is_vtol"),
    ("bool", "is_vtol_tailsitter"),
    ("bool", "in_transition_mode"),
    ("bool", "in_transition_to_fw"),
    ("uint8", "system_type"),
    ("uint8", "system_id"),
    ("uint8", "component_id"),
    ("bool", "safety_button_available"),
    ("bool", "safety_off"),
    ("bool", "power_input_valid"),
    ("bool", "usb_connected"),
    ("bool", "open_drone_id_system_present"),
    ("bool", "open_drone_id_system_healthy"),
    ("bool", "parachute_system_present"),
    ("bool", "parachute_system_healthy"),
    ("bool", "avoidance_system_required"),
    ("bool", "avoidance_system_valid"),
    ("bool", "rc_calibration_in_progress"),
    ("bool", "calibration_enabled"),
    ("bool", "pre_flight_checks_pass"),
];

/// `vehicle_status.arming_state`: armed.
pub const ARMING_STATE_ARMED: u8 = 2;
/// `vehicle_status.nav_state`: mission.
pub const NAVIGATION_STATE_AUTO_MISSION: u8 = 3;
/// `vehicle_status.nav_state`: offboard (a reference given from outside).
pub const NAVIGATION_STATE_OFFBOARD: u8 = 14;
/// `vehicle_status.vehicle_type`: rotary wing.
pub const VEHICLE_TYPE_ROTARY_WING: u8 = 1;
/// MAVLink's `MAV_TYPE_QUADROTOR` (`vehicle_status.system_type`).
pub const MAV_TYPE_QUADROTOR: u8 = 2;

/// PX4's quad-X motor `i + 1` is quatcopter's rotor `PX4_MOTOR_ORDER[i] + 1`
/// (PX4: 1 front right, 2 rear left, 3 front left, 4 rear right; quatcopter:
/// 1 front left, 2 rear left, 3 rear right, 4 front right).
pub const PX4_MOTOR_ORDER: [usize; 4] = [3, 1, 0, 2];

/// The topics of one vehicle, in the order their subscriptions are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Topic {
    LocalPosition,
    LocalPositionTruth,
    Attitude,
    AttitudeTruth,
    AngularVelocity,
    AngularVelocityTruth,
    Motors,
    PositionSetpoint,
    AttitudeSetpoint,
    RatesSetpoint,
    SensorCombined,
    Battery,
    Status,
}

impl Topic {
    const ALL: [Topic; 13] = [
        Topic::LocalPosition,
        Topic::LocalPositionTruth,
        Topic::Attitude,
        Topic::AttitudeTruth,
        Topic::AngularVelocity,
        Topic::AngularVelocityTruth,
        Topic::Motors,
        Topic::PositionSetpoint,
        Topic::AttitudeSetpoint,
        Topic::RatesSetpoint,
        Topic::SensorCombined,
        Topic::Battery,
        Topic::Status,
    ];

    fn name(self) -> &'static str {
        match self {
            Topic::LocalPosition => "vehicle_local_position",
            Topic::LocalPositionTruth => "vehicle_local_position_groundtruth",
            Topic::Attitude => "vehicle_attitude",
            Topic::AttitudeTruth => "vehicle_attitude_groundtruth",
            Topic::AngularVelocity => "vehicle_angular_velocity",
            Topic::AngularVelocityTruth => "vehicle_angular_velocity_groundtruth",
            Topic::Motors => "actuator_motors",
            Topic::PositionSetpoint => "vehicle_local_position_setpoint",
            Topic::AttitudeSetpoint => "vehicle_attitude_setpoint",
            Topic::RatesSetpoint => "vehicle_rates_setpoint",
            Topic::SensorCombined => "sensor_combined",
            Topic::Battery => "battery_status",
            Topic::Status => "vehicle_status",
        }
    }

    fn definition(self) -> Definition {
        match self {
            Topic::LocalPosition | Topic::LocalPositionTruth => VEHICLE_LOCAL_POSITION,
            Topic::Attitude | Topic::AttitudeTruth => VEHICLE_ATTITUDE,
            Topic::AngularVelocity | Topic::AngularVelocityTruth => VEHICLE_ANGULAR_VELOCITY,
            Topic::Motors => ACTUATOR_MOTORS,
            Topic::PositionSetpoint => VEHICLE_LOCAL_POSITION_SETPOINT,
            Topic::AttitudeSetpoint => VEHICLE_ATTITUDE_SETPOINT,
            Topic::RatesSetpoint => VEHICLE_RATES_SETPOINT,
            Topic::SensorCombined => SENSOR_COMBINED,
            Topic::Battery => BATTERY_STATUS,
            Topic::Status => VEHICLE_STATUS,
        }
    }
}

/// A topic's layout and its fields' slots, looked up once.
struct Message {
    layout: Layout,
    record: Record,
}

impl Message {
    fn new(topic: Topic) -> Self {
        // The definitions above use basic types only (tested).
        let layout =
            Layout::new(topic.name(), topic.definition()).unwrap_or_else(|e| unreachable!("{e}"));
        let record = layout.record();
        Self { layout, record }
    }

    fn slot(&self, field: &str) -> Slot {
        self.layout
            .slot(field)
            .unwrap_or_else(|| unreachable!("{} has no field {field}", self.layout.name()))
    }

    /// Starts a message: every field zero, `timestamp` (and
    /// `timestamp_sample` where there is one) at `us`.
    fn begin(&mut self, us: u64) -> &mut Self {
        self.record = self.layout.record();
        let t = self.slot("timestamp");
        self.record.set(t, FieldValue::U64(us));
        if let Some(s) = self.layout.slot("timestamp_sample") {
            self.record.set(s, FieldValue::U64(us));
        }
        self
    }

    fn num(&mut self, field: &str, x: f64) -> &mut Self {
        let s = self.slot(field);
        self.record.set(s, FieldValue::Number(x));
        self
    }

    fn nums(&mut self, field: &str, xs: &[f64]) -> &mut Self {
        let s = self.slot(field);
        self.record.set_all(s, xs);
        self
    }
}

/// What the ULog file says about the run besides its log.
#[derive(Debug, Clone, Copy)]
pub struct RunInfo<'a> {
    /// The scenario flown (its parameters, its vehicle's geometry).
    pub scenario: &'a Scenario,
    /// The scenario's name or file, as summary.json's `scenario`.
    pub label: &'a str,
    /// The quatcopter version that flew it, as summary.json's
    /// `quatcopter_version`.
    pub version: &'a str,
}

/// One vehicle of the log.
struct Vehicle {
    columns: TrackColumns,
    /// `msg_id` of each topic (`None`: not logged for this vehicle).
    ids: Vec<Option<u16>>,
    last_second: Option<u64>,
}

/// A run written as PX4's logger writes a flight, row by row into `W`.
pub struct Px4Log<W: Write> {
    out: UlogWriter<W>,
    vehicles: Vec<Vehicle>,
    messages: Vec<Message>,
    imu: IdealImu,
    full_thrust: f64,
    nav_state: u8,
    imu_period_us: f64,
}

/// `0xAABBCCTT` of a `major.minor.patch` version, TT = 255 (a release).
#[must_use]
pub fn release_number(version: &str) -> u32 {
    let mut parts = version
        .split(['.', '-', '+'])
        .map(|p| p.parse::<u32>().unwrap_or(0).min(255));
    let (a, b, c) = (
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
    );
    (a << 24) | (b << 16) | (c << 8) | 0xFF
}

impl<W: Write> Px4Log<W> {
    /// Writes the definitions (information, formats, parameters) and the
    /// subscriptions of `tracks` (one per vehicle: its name, which goes into
    /// the information `vehicle_names`, and its columns in the rows
    /// [`Px4Log::push`] gets).
    ///
    /// # Errors
    /// The writer's.
    pub fn new(
        out: W,
        info: &RunInfo<'_>,
        tracks: Vec<(String, TrackColumns)>,
    ) -> io::Result<Self> {
        let s = info.scenario;
        let mut out = UlogWriter::new(out, 0)?;
        out.info("sys_name", "quatcopter")?;
        out.info("ver_hw", "quatcopter-sim")?;
        out.info("ver_sw", info.version)?;
        out.info_u32("ver_sw_release", release_number(info.version))?;
        out.info("sys_os_name", std::env::consts::OS)?;
        out.info("scenario", info.label)?;
        out.info_u64("seed", s.seed())?;
        let names: Vec<&str> = tracks.iter().map(|(n, _)| n.as_str()).collect();
        out.info("vehicle_names", &names.join(","))?;
        out.info_multiple("scenario_toml", &s.to_toml())?;
        let messages: Vec<Message> = Topic::ALL.iter().map(|t| Message::new(*t)).collect();
        for m in &messages {
            out.format(&m.layout)?;
        }
        for (name, value) in parameters(s) {
            match value {
                Param::Int(i) => out.parameter_i32(&name, i)?,
                Param::Float(f) => out.parameter_f32(&name, f)?,
            }
        }
        let sensors = s.simulation().sensing().is_some();
        let mut next = 0u16;
        let mut vehicles = Vec::with_capacity(tracks.len());
        for (multi_id, (_, columns)) in tracks.into_iter().enumerate() {
            let multi_id = u8::try_from(multi_id).map_err(|_| {
                io::Error::new(
                    io::ErrorKind::InvalidInput,
                    "ULog holds at most 256 instances of a topic",
                )
            })?;
            let mut ids = Vec::with_capacity(Topic::ALL.len());
            for t in Topic::ALL {
                if t == Topic::SensorCombined && !sensors {
                    ids.push(None);
                    continue;
                }
                out.add_logged(multi_id, next, t.name())?;
                ids.push(Some(next));
                next += 1;
            }
            vehicles.push(Vehicle {
                columns,
                ids,
                last_second: None,
            });
        }
        let vehicle = s.simulation().vehicle();
        let full_thrust =
            4.0 * vehicle.rotors().thrust_coefficient() * vehicle.motor().max_speed().powi(2);
        let nav_state = match s.simulation().trajectory() {
            Trajectory::Mission(_) => NAVIGATION_STATE_AUTO_MISSION,
            _ => NAVIGATION_STATE_OFFBOARD,
        };
        // The simulator's IMU period (the readings are at the log's rows).
        let imu_period_us = s
            .simulation()
            .sensing()
            .map_or(0.0, |x| x.ticks().imu_every as f64 * x.dt() * 1e6);
        Ok(Self {
            out,
            vehicles,
            messages,
            imu: IdealImu::new(s),
            full_thrust,
            nav_state,
            imu_period_us,
        })
    }

    /// Writes the data messages of one log row of vehicle `vehicle`.
    ///
    /// # Errors
    /// The writer's.
    pub fn push(&mut self, vehicle: usize, row: &[f64]) -> io::Result<()> {
        let Some(v) = self.vehicles.get_mut(vehicle) else {
            return Ok(());
        };
        let r = v.columns.read(row);
        let us = r.micros();
        let second = us / 1_000_000;
        let slow = v.last_second != Some(second);
        v.last_second = Some(second);
        let battery = v.columns.has_battery();
        let imu = self.imu.read(&r);
        for (i, topic) in Topic::ALL.iter().enumerate() {
            let Some(id) = self.vehicles[vehicle].ids[i] else {
                continue;
            };
            let due = match topic {
                Topic::Status => slow,
                Topic::Battery => battery || slow,
                _ => true,
            };
            if !due {
                continue;
            }
            let m = &mut self.messages[i];
            m.begin(us);
            fill(
                *topic,
                m,
                &r,
                &imu,
                &Context {
                    full_thrust: self.full_thrust,
                    nav_state: self.nav_state,
                    vehicle,
                    imu_period_us: self.imu_period_us,
                },
            );
            self.out.data(id, &self.messages[i].record)?;
        }
        Ok(())
    }

    /// The writer, flushed.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(self) -> io::Result<W> {
        self.out.finish()
    }
}

struct Context {
    full_thrust: f64,
    nav_state: u8,
    vehicle: usize,
    imu_period_us: f64,
}

fn ned(v: &Vector3<f64>) -> [f64; 3] {
    frames::enu_to_ned(v).into()
}

fn frd(v: &Vector3<f64>) -> [f64; 3] {
    frames::flu_to_frd(v).into()
}

fn ned_quaternion(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = frames::attitude_to_ned(q);
    [q.w, q.i, q.j, q.k]
}

/// Fills `m` (begun at the row's time) with `topic`'s values at `r`.
fn fill(topic: Topic, m: &mut Message, r: &TrackRow, imu: &ImuReading, cx: &Context) {
    let nan = f64::NAN;
    match topic {
        Topic::LocalPosition | Topic::LocalPositionTruth => {
            let s = if topic == Topic::LocalPosition {
                r.sensed()
            } else {
                &r.state
            };
            let [x, y, z] = ned(&s.position_i);
            let [vx, vy, vz] = ned(&s.velocity_i);
            let [ax, ay, az] = ned(&imu.acceleration_i);
            let heading = frames::euler_ned(&frames::attitude_to_ned(&s.attitude_ib)).yaw;
            m.num("xy_valid", 1.0)
                .num("z_valid", 1.0)
                .num("v_xy_valid", 1.0)
                .num("v_z_valid", 1.0)
                .num("x", x)
                .num("y", y)
                .num("z", z)
                .num("vx", vx)
                .num("vy", vy)
                .num("vz", vz)
                .num("z_deriv", vz)
                .num("ax", ax)
                .num("ay", ay)
                .num("az", az)
                .num("heading", heading)
                .num("unaided_heading", heading)
                .num("heading_good_for_control", 1.0)
                .num("dist_bottom", -z)
                .num("vxy_max", f64::INFINITY)
                .num("vz_max", f64::INFINITY)
                .num("hagl_min", f64::INFINITY)
                .num("hagl_max_z", f64::INFINITY)
                .num("hagl_max_xy", f64::INFINITY);
        }
        Topic::Attitude | Topic::AttitudeTruth => {
            let s = if topic == Topic::Attitude {
                r.sensed()
            } else {
                &r.state
            };
            m.nums("q", &ned_quaternion(&s.attitude_ib));
        }
        Topic::AngularVelocity | Topic::AngularVelocityTruth => {
            let s = if topic == Topic::AngularVelocity {
                r.sensed()
            } else {
                &r.state
            };
            m.nums("xyz", &frd(&s.rates_b))
                .nums("xyz_derivative", &frd(&imu.angular_acceleration_b));
        }
        Topic::Motors => {
            let mut control = [nan; 12];
            for (i, rotor) in PX4_MOTOR_ORDER.iter().enumerate() {
                control[i] = r.voltages[*rotor];
            }
            m.nums("control", &control);
        }
        Topic::PositionSetpoint => {
            let p = r.position_d.map_or([nan; 3], |p| ned(&p));
            let yaw = if r.yaw_d.is_nan() {
                nan
            } else {
                frames::heading_from_yaw(r.yaw_d)
            };
            let [vx, vy, vz] = ned(&r.velocity_d);
            let thrust_i = r.attitude_d * Vector3::new(0.0, 0.0, r.thrust_d / cx.full_thrust);
            m.num("x", p[0])
                .num("y", p[1])
                .num("z", p[2])
                .num("yaw", yaw)
                .num("yawspeed", nan)
                .num("vx", vx)
                .num("vy", vy)
                .num("vz", vz)
                .nums("acceleration", &ned(&r.acceleration_d))
                .nums("jerk", &[nan; 3])
                .nums("thrust", &ned(&thrust_i));
        }
        Topic::AttitudeSetpoint => {
            m.nums("q_d", &ned_quaternion(&r.attitude_d))
                .nums("thrust_body", &[0.0, 0.0, -r.thrust_d / cx.full_thrust]);
        }
        Topic::RatesSetpoint => {
            let [p, q, w] = frd(&r.rates_d);
            m.num("roll", p)
                .num("pitch", q)
                .num("yaw", w)
                .nums("thrust_body", &[0.0, 0.0, -r.thrust_d / cx.full_thrust]);
        }
        Topic::SensorCombined => {
            m.nums("gyro_rad", &frd(&imu.rates_b))
                .num("gyro_integral_dt", cx.imu_period_us)
                .nums("accelerometer_m_s2", &frd(&imu.specific_force_b))
                .num("accelerometer_integral_dt", cx.imu_period_us);
        }
        Topic::Battery => {
            m.num("id", 1.0)
                .num("time_remaining_s", nan)
                .num("temperature", nan)
                .num("scale", -1.0)
                .num("discharged_mah", -1.0);
            match r.battery {
                Some(b) => m
                    .num("connected", 1.0)
                    .num("voltage_v", b.voltage)
                    .num("current_a", b.current)
                    .num("current_average_a", b.current)
                    .num("remaining", b.state_of_charge),
                None => m
                    .num("voltage_v", 0.0)
                    .num("current_a", -1.0)
                    .num("current_average_a", -1.0)
                    .num("remaining", -1.0),
            };
        }
        Topic::Status => {
            let mask =
                (1u32 << NAVIGATION_STATE_OFFBOARD) | (1u32 << NAVIGATION_STATE_AUTO_MISSION);
            m.num("arming_state", f64::from(ARMING_STATE_ARMED))
                .num("nav_state", f64::from(cx.nav_state))
                .num("nav_state_user_intention", f64::from(cx.nav_state))
                .num("valid_nav_states_mask", f64::from(mask))
                .num("can_set_nav_states_mask", f64::from(mask))
                .num("vehicle_type", f64::from(VEHICLE_TYPE_ROTARY_WING))
                .num("system_type", f64::from(MAV_TYPE_QUADROTOR))
                .num("system_id", (cx.vehicle + 1) as f64)
                .num("component_id", 1.0)
                .num("safety_off", 1.0)
                .num("power_input_valid", 1.0)
                .num("pre_flight_checks_pass", 1.0);
        }
    }
}

/// A ULog parameter's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Param {
    /// `int32_t`: integers within its range, and booleans (0, 1).
    Int(i32),
    /// `float`: every other number.
    Float(f32),
}

/// The scenario's numbers (every default filled in) as ULog parameters:
/// each key path with `/` between its parts (`vehicle/mass`,
/// `vehicle/inertia/0`), in the order of `quatcopter check`'s output.
/// Texts are left out (the whole scenario is the information
/// `scenario_toml`).
#[must_use]
pub fn parameters(scenario: &Scenario) -> Vec<(String, Param)> {
    let mut out = Vec::new();
    if let Ok(value) = serde_json::to_value(scenario.resolved()) {
        flatten("", &value, &mut out);
    }
    out
}

fn flatten(path: &str, v: &serde_json::Value, out: &mut Vec<(String, Param)>) {
    use serde_json::Value as J;
    let join = |key: &str| {
        let key: String = key
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if path.is_empty() {
            key
        } else {
            format!("{path}/{key}")
        }
    };
    match v {
        J::Object(map) => {
            for (k, v) in map {
                flatten(&join(k), v, out);
            }
        }
        J::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                flatten(&join(&i.to_string()), v, out);
            }
        }
        J::Bool(b) => out.push((path.to_owned(), Param::Int(i32::from(*b)))),
        J::Number(n) => {
            let p = match n.as_i64().and_then(|i| i32::try_from(i).ok()) {
                Some(i) if n.is_i64() || n.is_u64() => Param::Int(i),
                _ => Param::Float(n.as_f64().unwrap_or(f64::NAN) as f32),
            };
            // ULog keys are at most 255 bytes with their type.
            if path.len() <= 240 {
                out.push((path.to_owned(), p));
            }
        }
        J::String(_) | J::Null => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_definition_lays_out_with_timestamp_first() {
        for t in Topic::ALL {
            let l = Layout::new(t.name(), t.definition()).unwrap();
            assert_eq!(l.fields()[0].name, "timestamp", "{}", t.name());
            assert!(l.format().len() < 2096, "PX4's format buffer");
        }
    }

    #[test]
    fn motor_order_is_a_permutation_matching_positions() {
        let mut seen = PX4_MOTOR_ORDER;
        seen.sort_unstable();
        assert_eq!(seen, [0, 1, 2, 3]);
        // PX4 motor 1 is front right: forward (+x) and right (−y in FLU).
        let g = quatcopter_core::vehicle::RotorGeometry::new(0.2, 0.1, 1e-5, 1e-7).unwrap();
        let p = g.positions_b();
        let expect = [(1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (-1.0, -1.0)];
        for (i, (sx, sy)) in expect.iter().enumerate() {
            let r = p[PX4_MOTOR_ORDER[i]];
            assert_eq!(
                (r.x.signum(), r.y.signum()),
                (*sx, *sy),
                "PX4 motor {}",
                i + 1
            );
        }
    }

    /// The data messages of `topic` in a ULog file, parsed back.
    fn data_of(bytes: &[u8], topic: &str) -> Vec<Vec<u8>> {
        let mut at = 16;
        let mut id = None;
        let mut out = Vec::new();
        while at + 3 <= bytes.len() {
            let size = usize::from(u16::from_le_bytes([bytes[at], bytes[at + 1]]));
            let body = &bytes[at + 3..at + 3 + size];
            match bytes[at + 2] {
                b'A' if &body[3..] == topic.as_bytes() => {
                    id = Some([body[1], body[2]]);
                }
                b'D' if Some([body[0], body[1]]) == id => out.push(body[2..].to_vec()),
                _ => {}
            }
            at += 3 + size;
        }
        out
    }

    #[test]
    fn the_attitude_is_the_quaternion_mavlink_reports() {
        // ATTITUDE_QUATERNION's q1..q4 are frames::attitude_to_ned(q) as
        // float32 (crates/mavlink/src/telemetry.rs): the same bits here.
        let text = crate::builtin::get("paper-loop").unwrap();
        let s = quatcopter_scenario::parse(text, "paper-loop").unwrap();
        let names = crate::log::columns(s.simulation());
        let mut rows: Vec<Vec<f64>> = Vec::new();
        s.simulation()
            .run(s.initial(), &mut |x: &quatcopter_core::sim::Sample<'_>| {
                let mut r = Vec::new();
                crate::log::row(x, &mut r);
                rows.push(r.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect());
            });
        let info = RunInfo {
            scenario: &s,
            label: "paper-loop",
            version: "0.1.0",
        };
        let bytes =
            crate::formats::ulog_bytes(&info, &names, rows.iter().map(Vec::as_slice)).unwrap();
        let layout = Layout::new("vehicle_attitude_groundtruth", VEHICLE_ATTITUDE).unwrap();
        let q_at = layout
            .fields()
            .iter()
            .find(|f| f.name == "q")
            .unwrap()
            .offset;
        let data = data_of(&bytes, "vehicle_attitude_groundtruth");
        assert_eq!(data.len(), rows.len());
        let cols = TrackColumns::find(&names).unwrap();
        for (d, row) in data.iter().zip(&rows) {
            let q = cols.read(row).state.attitude_ib;
            let n = frames::attitude_to_ned(&q);
            for (i, want) in [n.w, n.i, n.j, n.k].iter().enumerate() {
                let got = f32::from_le_bytes(d[q_at + 4 * i..q_at + 4 * i + 4].try_into().unwrap());
                assert_eq!(got.to_bits(), (*want as f32).to_bits());
            }
        }
    }

    #[test]
    fn release_numbers_are_px4s() {
        assert_eq!(release_number("1.4.2"), 0x0104_02FF);
        assert_eq!(release_number("0.1.0"), 0x0001_00FF);
    }

    #[test]
    fn parameters_are_the_scenarios_numbers() {
        let text = crate::builtin::get("paper-circle").unwrap();
        let s = quatcopter_scenario::parse(text, "paper-circle").unwrap();
        let p = parameters(&s);
        let find = |k: &str| p.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        let mass = s.simulation().vehicle().mass();
        assert_eq!(find("vehicle/mass"), Some(Param::Float(mass as f32)));
        assert!(matches!(find("sim/seed"), Some(Param::Int(_))));
        assert!(p.iter().all(|(n, _)| {
            n.chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-/".contains(c))
        }));
    }
}
