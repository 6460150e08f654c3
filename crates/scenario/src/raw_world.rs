//! The optional world sections of a scenario file: `[wind]`, `[aero]`,
//! `[ground]`, `[[disturbance]]`, `[mission]` (each off when absent).

use serde::{Deserialize, Serialize};

use crate::raw::Axes;

/// `[wind]`: the mean wind, gusts and turbulence, inertial frame.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWind {
    /// Mean wind, m/s, inertial.
    #[serde(default)]
    pub constant: [f64; 3],
    /// `[wind.dryden]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dryden: Option<RawDryden>,
    /// `[[wind.gust]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gust: Vec<RawGust>,
}

/// `[wind.dryden]`: MIL-F-8785C low-altitude Dryden turbulence.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDryden {
    /// `W20`, the wind speed at 20 ft (6 m), m/s.
    #[serde(alias = "w20")]
    pub wind_speed_6m: f64,
    /// Altitude of the scale lengths and intensities, m (default: the
    /// vehicle's, each step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Heading of the turbulence `u` axis, rad from +x counter-clockwise
    /// (default: the mean wind's, or 0 in calm air).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<f64>,
    /// Advection speed of the frozen field, m/s (default: the mean wind
    /// speed, at least 1 m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<f64>,
}

/// `[[wind.gust]]`: a `1 − cos` gust.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGust {
    /// s.
    pub start: f64,
    /// s.
    pub duration: f64,
    /// Peak, m/s, inertial.
    pub amplitude: [f64; 3],
    /// `false`: up and back down over `duration`; `true`: MIL-F-8785C's
    /// rise over `duration`, then hold.
    #[serde(default)]
    pub hold: bool,
}

/// `[aero]`: loads beyond eq. (3).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawAero {
    /// `c₁`, N/(m/s), body axes.
    #[serde(default = "zero_axes")]
    pub body_drag_linear: Axes,
    /// `c₂`, N/(m/s)², body axes.
    #[serde(default = "zero_axes")]
    pub body_drag_quadratic: Axes,
    /// `k_d`, in-plane rotor drag, N/((rad/s)(m/s)).
    #[serde(default)]
    pub rotor_drag: f64,
    /// `k_z`, axial rotor drag, N/((rad/s)(m/s)).
    #[serde(default)]
    pub rotor_drag_axial: f64,
    /// Rotor gyroscopic torque.
    #[serde(default)]
    pub gyroscopic: bool,
    /// Motor reaction torque from rotor acceleration.
    #[serde(default)]
    pub reaction: bool,
    /// `J_r`, kg·m² (default: `vehicle.motor.inertia`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_inertia: Option<f64>,
}

fn zero_axes() -> Axes {
    Axes([0.0; 3])
}

/// `[ground]`: the plane `z = 0`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGround {
    /// Coulomb `μ`.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// m/s.
    #[serde(default = "default_crash_speed")]
    pub crash_speed: f64,
    /// rad.
    #[serde(default = "default_crash_tilt")]
    pub crash_tilt: f64,
}

fn default_friction() -> f64 {
    quatcopter_core::dynamics::Ground::DEFAULT_FRICTION
}
fn default_crash_speed() -> f64 {
    quatcopter_core::dynamics::Ground::DEFAULT_CRASH_SPEED
}
fn default_crash_tilt() -> f64 {
    quatcopter_core::dynamics::Ground::DEFAULT_CRASH_TILT
}

/// `disturbance[].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceKindName {
    /// N.
    Force,
    /// N·m.
    Torque,
}

/// `disturbance[].frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceFrameName {
    /// Fixed in the world.
    #[default]
    Inertial,
    /// Turns with the body.
    Body,
}

/// `[[disturbance]]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDisturbance {
    /// `"force"` or `"torque"`.
    pub kind: DisturbanceKindName,
    /// `"inertial"` (default) or `"body"`.
    #[serde(default)]
    pub frame: DisturbanceFrameName,
    /// s.
    pub start: f64,
    /// s (absent: a step that stays on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// N or N·m.
    pub value: [f64; 3],
}

/// `[mission]`: take-off from and landing on the ground around the
/// trajectory.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMission {
    /// Climb time from the ground below the trajectory's start, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub takeoff: Option<f64>,
    /// When the descent starts, s of simulated time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub land_at: Option<f64>,
    /// Descent time to the ground, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing: Option<f64>,
    /// How far below the ground the descent aims, m.
    #[serde(default = "default_landing_depth")]
    pub landing_depth: f64,
}

fn default_landing_depth() -> f64 {
    0.1
}
