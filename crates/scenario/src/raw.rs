//! The file's structure, as serde reads it (and as `check` prints it back,
//! every default filled in).

use core::f64::consts::PI;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::ScenarioError;
use crate::raw_world::{RawAero, RawDisturbance, RawGround, RawMission, RawWind};

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RawScenario {
    /// `[sim]`.
    pub sim: RawSim,
    /// `[environment]`.
    pub environment: RawEnvironment,
    /// `[vehicle]`.
    pub vehicle: RawVehicle,
    /// `[controller]`.
    pub controller: RawController,
    /// `[trajectory]`.
    pub trajectory: RawTrajectory,
    /// `[initial]`.
    pub initial: RawInitial,
    /// `[sensors]`; absent: the controller reads the true state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<crate::raw_sensors::RawSensors>,
    /// `[estimator]` (needs `[sensors]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator: Option<crate::raw_sensors::RawEstimator>,
    /// `[wind]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind: Option<RawWind>,
    /// `[aero]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aero: Option<RawAero>,
    /// `[ground]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground: Option<RawGround>,
    /// `[[disturbance]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub disturbance: Vec<RawDisturbance>,
    /// `[mission]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission: Option<RawMission>,
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSim {
    /// Physics step, s.
    pub dt: f64,
    /// s.
    pub duration: f64,
    /// Log rows per simulated second.
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Seed of every random source.
    #[serde(default)]
    pub seed: u64,
    /// A run stops as diverged when `‖r − r_d‖` exceeds this, m.
    #[serde(default = "default_divergence")]
    pub divergence_distance: f64,
}

fn default_log_rate() -> f64 {
    100.0
}
fn default_divergence() -> f64 {
    50.0
}

/// `[environment]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnvironment {
    /// m/s².
    #[serde(default = "default_gravity")]
    pub gravity: f64,
}

impl Default for RawEnvironment {
    fn default() -> Self {
        Self {
            gravity: default_gravity(),
        }
    }
}

fn default_gravity() -> f64 {
    quatcopter_core::environment::STANDARD_GRAVITY
}

/// `[vehicle]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// kg.
    pub mass: f64,
    /// Diagonal, kg·m².
    pub inertia: [f64; 3],
    /// `[lx, ly]`, m.
    pub arm: [f64; 2],
    /// `k`, N/(rad/s)².
    pub thrust_coefficient: f64,
    /// `b`, N·m/(rad/s)².
    pub drag_coefficient: f64,
    /// `[vehicle.motor]`.
    pub motor: RawMotor,
}

/// `[vehicle.motor]`: `idle_speed` with `time_constant`, or with the
/// passport values `inertia` and `starting_torque`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotor {
    /// `Ω_idle`, rad/s.
    pub idle_speed: f64,
    /// `t_c`, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_constant: Option<f64>,
    /// `I_m`, kg·m².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// `M_S`, N·m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starting_torque: Option<f64>,
    /// `Ω_max`, rad/s (default: `idle_speed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

/// A per-axis value: one number for all three axes, or `[x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes(pub [f64; 3]);

impl<'de> Deserialize<'de> for Axes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            One(f64),
            Three([f64; 3]),
        }
        match Form::deserialize(d) {
            Ok(Form::One(v)) => Ok(Axes([v; 3])),
            Ok(Form::Three(v)) => Ok(Axes(v)),
            Err(_) => Err(serde::de::Error::custom(
                "expected a number or an array of 3 numbers [x, y, z]",
            )),
        }
    }
}

impl Serialize for Axes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [x, y, z] = self.0;
        if x == y && y == z {
            s.serialize_f64(x)
        } else {
            self.0.serialize(s)
        }
    }
}

/// `{ kp = ..., kv = ... }`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGains {
    /// Proportional gain, per axis.
    pub kp: Axes,
    /// Derivative gain, per axis.
    pub kv: Axes,
}

/// `[controller]`; every key defaults to the paper's preset.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    /// `K_pt, K_vt`.
    #[serde(default = "paper_position_gains")]
    pub position_gains: RawGains,
    /// `K_pr, K_vr`.
    #[serde(default = "paper_attitude_gains")]
    pub attitude_gains: RawGains,
    /// `k_m`, 1/s.
    #[serde(default = "default_motor_gain")]
    pub motor_gain: f64,
    /// `"geodesic"` or `"paper"`.
    #[serde(default)]
    pub attitude_error: AttitudeErrorName,
    /// Add `r̈_d` to eq. (9).
    #[serde(default)]
    pub acceleration_feedforward: bool,
    /// `"clamp"` or `"prioritized"`.
    #[serde(default)]
    pub allocation: AllocationName,
    /// Control rate, Hz (default: every physics step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// A block-diagram scheme instead of the preset cascade (whose keys
    /// above it then ignores).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheme: Option<crate::scheme::RawScheme>,
}

impl Default for RawController {
    fn default() -> Self {
        Self {
            position_gains: paper_position_gains(),
            attitude_gains: paper_attitude_gains(),
            motor_gain: default_motor_gain(),
            attitude_error: AttitudeErrorName::default(),
            acceleration_feedforward: false,
            allocation: AllocationName::default(),
            rate: None,
            scheme: None,
        }
    }
}

fn paper_position_gains() -> RawGains {
    RawGains {
        kp: Axes([0.2; 3]),
        kv: Axes([0.75; 3]),
    }
}
fn paper_attitude_gains() -> RawGains {
    RawGains {
        kp: Axes([100.0; 3]),
        kv: Axes([20.0; 3]),
    }
}
fn default_motor_gain() -> f64 {
    100.0
}

/// `controller.attitude_error`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AttitudeErrorName {
    /// Shortest rotation (default).
    #[default]
    Geodesic,
    /// The paper's `2 ln q − 2 ln q_d`.
    Paper,
}

/// `controller.allocation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AllocationName {
    /// Clamp each rotor (default).
    #[default]
    Clamp,
    /// Roll/pitch first, then yaw, then thrust.
    Prioritized,
}

/// `[trajectory]`, by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum RawTrajectory {
    /// `kind = "hover"`.
    Hover(RawHover),
    /// `kind = "circle"`.
    Circle(RawCircle),
    /// `kind = "loop"`.
    Loop(RawLoop),
    /// `kind = "waypoints"`.
    Waypoints(RawWaypoints),
}

/// The trajectory kinds, for messages.
pub(crate) const TRAJECTORY_KINDS: &str = "hover, circle, loop, waypoints";

/// `kind = "hover"`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawHover {
    /// m.
    pub position: [f64; 3],
    /// rad.
    #[serde(default)]
    pub yaw: f64,
}

/// `kind = "circle"`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCircle {
    /// `[Cx, Cy]`, m.
    #[serde(default)]
    pub center: [f64; 2],
    /// `R`, m.
    pub radius: f64,
    /// `H`, m.
    pub altitude: f64,
    /// `T`, s.
    pub period: f64,
    /// `"follow"` or a fixed angle, rad.
    #[serde(default)]
    pub yaw: RawYaw,
}

/// `trajectory.yaw` of a circle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RawYaw {
    /// `ψ_d = 2πt/T`.
    #[default]
    Follow,
    /// rad.
    Fixed(f64),
}

impl<'de> Deserialize<'de> for RawYaw {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Angle(f64),
            Name(String),
        }
        match Form::deserialize(d) {
            Ok(Form::Angle(a)) => Ok(Self::Fixed(a)),
            Ok(Form::Name(n)) if n == "follow" => Ok(Self::Follow),
            Ok(Form::Name(n)) => Err(serde::de::Error::custom(format!(
                "unknown yaw `{n}`, expected \"follow\" or an angle in rad"
            ))),
            Err(_) => Err(serde::de::Error::custom(
                "expected \"follow\" or an angle in rad",
            )),
        }
    }
}

impl Serialize for RawYaw {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Follow => s.serialize_str("follow"),
            Self::Fixed(a) => s.serialize_f64(*a),
        }
    }
}

/// `kind = "loop"`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoop {
    /// Roll held during the approach, rad (the paper's `−π/9`).
    #[serde(default = "default_approach_roll")]
    pub approach_roll: f64,
    /// `T1`, s.
    pub approach_time: f64,
    /// Thrust during the approach, as a multiple of the weight (default
    /// `1/cos(approach_roll)`: level flight).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approach_thrust: Option<f64>,
    /// `T2`, s.
    pub turn_end: f64,
    /// Thrust during the turn, as a multiple of the weight.
    #[serde(default = "default_turn_thrust")]
    pub turn_thrust: f64,
    /// Level hover point after the turn, m.
    pub recovery: [f64; 3],
    /// Heading, rad.
    #[serde(default)]
    pub yaw: f64,
}

fn default_approach_roll() -> f64 {
    -PI / 9.0
}
fn default_turn_thrust() -> f64 {
    1.0
}

/// `kind = "waypoints"`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWaypoints {
    /// `[{ time, position, yaw }, ...]`.
    pub points: Vec<RawWaypoint>,
}

/// One waypoint.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWaypoint {
    /// s.
    pub time: f64,
    /// m.
    pub position: [f64; 3],
    /// rad.
    #[serde(default)]
    pub yaw: f64,
}

/// `[initial]`; every key optional.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    /// m (default: the trajectory's start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
    /// m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// `[qw, qx, qy, qz]` (normalised; must not be zero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<[f64; 4]>,
    /// Body rates, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<[f64; 3]>,
    /// rad/s (default: hover speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_speeds: Option<[f64; 4]>,
}

/// Everything but `[trajectory]`, read first.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Rest {
    sim: RawSim,
    #[serde(default)]
    environment: RawEnvironment,
    vehicle: RawVehicle,
    #[serde(default)]
    controller: RawController,
    #[serde(default)]
    initial: RawInitial,
    #[serde(default)]
    sensors: Option<crate::raw_sensors::RawSensors>,
    #[serde(default)]
    estimator: Option<crate::raw_sensors::RawEstimator>,
    wind: Option<RawWind>,
    aero: Option<RawAero>,
    ground: Option<RawGround>,
    #[serde(default)]
    disturbance: Vec<RawDisturbance>,
    mission: Option<RawMission>,
}

impl RawScenario {
    /// Reads the file's structure: syntax, keys, types, required keys, enum
    /// values. Values are not range-checked here.
    ///
    /// # Errors
    /// A [`ScenarioError`] with the key path and the line of the problem.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        use toml::de::{DeTable, DeValue, Deserializer, ValueDeserializer};

        let syntax = |e: toml::de::Error| {
            ScenarioError::at(text, file, None, e.span(), e.message().to_owned())
        };
        let mut root = DeTable::parse(text).map_err(syntax)?;
        let root_span = root.span();

        // `[trajectory]` is read on its own, by its `kind`, so that errors in
        // it keep their key path and line (serde's tagged enums lose both).
        let trajectory = root.get_mut().remove("trajectory");
        let rest: Rest = read(Deserializer::from(root), text, file, "")?;

        let Some(trajectory) = trajectory else {
            return Err(ScenarioError::at(
                text,
                file,
                Some("trajectory".into()),
                Some(root_span),
                "missing section [trajectory]",
            ));
        };
        let t_span = trajectory.span();
        let DeValue::Table(mut table) = trajectory.into_inner() else {
            return Err(ScenarioError::at(
                text,
                file,
                Some("trajectory".into()),
                Some(t_span),
                "must be a table",
            ));
        };
        let kind = match table.remove("kind") {
            None => {
                return Err(ScenarioError::at(
                    text,
                    file,
                    Some("trajectory.kind".into()),
                    Some(t_span),
                    format!("missing key `kind` (one of {TRAJECTORY_KINDS})"),
                ));
            }
            Some(k) => match k.get_ref().as_str() {
                Some(s) => (s.to_owned(), k.span()),
                None => {
                    return Err(ScenarioError::at(
                        text,
                        file,
                        Some("trajectory.kind".into()),
                        Some(k.span()),
                        format!("must be a string, one of {TRAJECTORY_KINDS}"),
                    ));
                }
            },
        };
        let value = toml::Spanned::new(t_span, DeValue::Table(table));
        let de = || ValueDeserializer::from(value.clone());
        let trajectory = match kind.0.as_str() {
            "hover" => RawTrajectory::Hover(read(de(), text, file, "trajectory")?),
            "circle" => RawTrajectory::Circle(read(de(), text, file, "trajectory")?),
            "loop" => RawTrajectory::Loop(read(de(), text, file, "trajectory")?),
            "waypoints" => RawTrajectory::Waypoints(read(de(), text, file, "trajectory")?),
            other => {
                return Err(ScenarioError::at(
                    text,
                    file,
                    Some("trajectory.kind".into()),
                    Some(kind.1),
                    format!(
                        "unknown trajectory kind `{other}`, expected one of {TRAJECTORY_KINDS}"
                    ),
                ));
            }
        };
        Ok(Self {
            sim: rest.sim,
            environment: rest.environment,
            vehicle: rest.vehicle,
            controller: rest.controller,
            trajectory,
            initial: rest.initial,
            sensors: rest.sensors,
            estimator: rest.estimator,
            wind: rest.wind,
            aero: rest.aero,
            ground: rest.ground,
            disturbance: rest.disturbance,
            mission: rest.mission,
        })
    }

    /// The scenario as TOML, every default filled in.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# could not print the scenario: {e}\n"))
    }
}

/// Deserializes with the key path tracked; `prefix` is prepended to it.
fn read<'de, T: Deserialize<'de>>(
    de: impl Deserializer<'de, Error = toml::de::Error>,
    text: &str,
    file: &str,
    prefix: &str,
) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let key = match (prefix.is_empty(), path == ".") {
            (true, _) => path,
            (false, true) => prefix.to_owned(),
            (false, false) => format!("{prefix}.{path}"),
        };
        let span = inner.span().or_else(|| crate::locate::span_of(text, &key));
        ScenarioError::at(text, file, Some(key), span, inner.message().to_owned())
    })
}
