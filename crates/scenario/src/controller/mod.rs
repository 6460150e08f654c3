//! `[controller]`: the paper's preset cascade (its gains and options), or a
//! block-diagram scheme (`[controller.scheme]`, in [`scheme`]).

pub mod scheme;

pub use scheme::{KINDS as SCHEME_BLOCK_KINDS, RawBlock, RawScheme, RawWire};

use quatcopter_core::control::{
    Allocation, AttitudeError, CascadeConfig, Gains as CoreGains, PositionLimits,
};
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::sim::{Clock, ControllerChoice};
use quatcopter_core::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::values::Axes;

/// `[controller]` as the file gives it; every key defaults to the paper's
/// preset.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    /// `K_pt, K_vt` (eq. 9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_gains: Option<RawGains>,
    /// `K_pr, K_vr` (eq. 8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude_gains: Option<RawGains>,
    /// `k_m`, 1/s (eq. 13).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_gain: Option<f64>,
    /// `"geodesic"` or `"paper"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude_error: Option<AttitudeErrorName>,
    /// Add `r̈_d` to eq. (9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_feedforward: Option<bool>,
    /// `"clamp"` or `"prioritized"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allocation: Option<AllocationName>,
    /// Control rate, Hz (default: every physics step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// `[controller.limits]`: a real vehicle's position-control limits
    /// (PX4's), between eq. (9) and eqs. (10)–(12); none without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<RawLimits>,
    /// A block-diagram scheme instead of the preset cascade (whose keys
    /// above it then ignores).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheme: Option<RawScheme>,
}

/// `{ kp = ..., kv = ... }` as the file gives it; each a number or
/// `[x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGains {
    /// Proportional gain, per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Axes>,
    /// Derivative gain, per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kv: Option<Axes>,
}

/// `[controller.limits]` as the file gives it; each key defaults to PX4's
/// ([`PositionLimits::px4`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLimits {
    /// The most the thrust tilts from the vertical, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tilt: Option<f64>,
    /// The horizontal speed asked for at most, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_horizontal: Option<f64>,
    /// The climb speed asked for at most, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_up: Option<f64>,
    /// The descent speed asked for at most, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_down: Option<f64>,
    /// The most collective thrust, × full thrust.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_max: Option<f64>,
    /// The least collective thrust, × full thrust.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_min: Option<f64>,
}

/// `[controller.limits]` resolved: PX4's defaults for what it leaves out,
/// each checked (the core's ranges, named by their keys).
fn limits(raw: &RawLimits, cx: &Ctx<'_>) -> Result<PositionLimits, ScenarioError> {
    let px4 = PositionLimits::px4();
    let l = PositionLimits {
        tilt: raw.tilt.unwrap_or(px4.tilt),
        speed_horizontal: raw.speed_horizontal.unwrap_or(px4.speed_horizontal),
        speed_up: raw.speed_up.unwrap_or(px4.speed_up),
        speed_down: raw.speed_down.unwrap_or(px4.speed_down),
        thrust_max: raw.thrust_max.unwrap_or(px4.thrust_max),
        thrust_min: raw.thrust_min.unwrap_or(px4.thrust_min),
    };
    l.check().map_err(|e| cx.param("controller.limits", e))?;
    Ok(l)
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

/// `[controller]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Controller {
    /// `k_m`, 1/s.
    pub motor_gain: f64,
    /// The attitude error law.
    pub attitude_error: AttitudeErrorName,
    /// `+ r̈_d` in eq. (9).
    pub acceleration_feedforward: bool,
    /// The mixer's allocation.
    pub allocation: AllocationName,
    /// Hz; `None`: every physics step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// The position-control limits, when the cascade flies with them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<PositionLimits>,
    /// `K_pt, K_vt`.
    pub position_gains: Gains,
    /// `K_pr, K_vr`.
    pub attitude_gains: Gains,
    /// The scheme, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scheme: Option<RawScheme>,
}

/// A gain pair, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gains {
    /// 1/s² (acceleration form).
    pub kp: Axes,
    /// 1/s.
    pub kv: Axes,
}

impl Gains {
    /// The paper's `K_pt = 0.2`, `K_vt = 0.75` on every axis.
    pub const PAPER_POSITION: Self = Self {
        kp: Axes([0.2; 3]),
        kv: Axes([0.75; 3]),
    };
    /// The paper's `K_pr = 100`, `K_vr = 20` on every axis.
    pub const PAPER_ATTITUDE: Self = Self {
        kp: Axes([100.0; 3]),
        kv: Axes([20.0; 3]),
    };
}

impl Controller {
    /// Default `controller.motor_gain`, 1/s.
    pub const MOTOR_GAIN: f64 = 100.0;
}

fn gains(
    raw: Option<&RawGains>,
    paper: Gains,
    key: &str,
    cx: &Ctx<'_>,
) -> Result<Gains, ScenarioError> {
    let r = raw.copied().unwrap_or_default();
    let kp = r.kp.unwrap_or(paper.kp);
    let kv = r.kv.unwrap_or(paper.kv);
    cx.each(&format!("{key}.kp"), kp.0, Ctx::positive)?;
    cx.each(&format!("{key}.kv"), kv.0, Ctx::positive)?;
    Ok(Gains { kp, kv })
}

/// `[controller]` resolved (the scheme is built by [`build`]).
pub(crate) fn resolve(
    raw: Option<&RawController>,
    cx: &Ctx<'_>,
) -> Result<Controller, ScenarioError> {
    let c = raw.cloned().unwrap_or_default();
    Ok(Controller {
        position_gains: gains(
            c.position_gains.as_ref(),
            Gains::PAPER_POSITION,
            "controller.position_gains",
            cx,
        )?,
        attitude_gains: gains(
            c.attitude_gains.as_ref(),
            Gains::PAPER_ATTITUDE,
            "controller.attitude_gains",
            cx,
        )?,
        motor_gain: cx.positive(
            "controller.motor_gain",
            c.motor_gain.unwrap_or(Controller::MOTOR_GAIN),
        )?,
        attitude_error: c.attitude_error.unwrap_or_default(),
        acceleration_feedforward: c.acceleration_feedforward.unwrap_or(false),
        allocation: c.allocation.unwrap_or_default(),
        rate: c.rate,
        limits: c.limits.as_ref().map(|l| limits(l, cx)).transpose()?,
        scheme: c.scheme,
    })
}

/// The core's controller: the preset cascade for `vehicle` in
/// `environment`, or the scheme, stepped at the clock's control period.
pub(crate) fn build(
    c: &Controller,
    vehicle: &Vehicle,
    environment: &Environment,
    clock: &Clock,
    cx: &Ctx<'_>,
) -> Result<ControllerChoice, ScenarioError> {
    if let Some(s) = &c.scheme {
        #[allow(clippy::cast_precision_loss)]
        let dt = clock.dt() * clock.control_every() as f64;
        let scheme = scheme::build(s, cx, vehicle, environment, dt)?;
        return Ok(ControllerChoice::Scheme(Box::new(scheme)));
    }
    let core = |g: &Gains| CoreGains {
        kp: Vector3::from(g.kp.0),
        kv: Vector3::from(g.kv.0),
    };
    let config = CascadeConfig {
        position_gains: core(&c.position_gains),
        attitude_gains: core(&c.attitude_gains),
        motor_gain: c.motor_gain,
        attitude_error: match c.attitude_error {
            AttitudeErrorName::Geodesic => AttitudeError::Geodesic,
            AttitudeErrorName::Paper => AttitudeError::Paper,
        },
        acceleration_feedforward: c.acceleration_feedforward,
        allocation: match c.allocation {
            AllocationName::Clamp => Allocation::Clamp,
            AllocationName::Prioritized => Allocation::Prioritized,
        },
        limits: c.limits,
    };
    Ok(ControllerChoice::Preset(config))
}
