//! `[initial]`: the state at `t = 0`; every key optional.

use quatcopter_core::dynamics::State;
use quatcopter_core::nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::short;

/// `[initial]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    /// m (default: the trajectory's start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
    /// m/s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// `[qw, qx, qy, qz]`, normalised, not zero (default the identity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<[f64; 4]>,
    /// Body rates, rad/s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<[f64; 3]>,
    /// rad/s (default: the hover speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_speeds: Option<[f64; 4]>,
}

/// `[initial]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Initial {
    /// m.
    pub position: [f64; 3],
    /// m/s.
    pub velocity: [f64; 3],
    /// `[qw, qx, qy, qz]` as given (the state holds it normalised).
    pub attitude: [f64; 4],
    /// rad/s.
    pub angular_velocity: [f64; 3],
    /// rad/s.
    pub rotor_speeds: [f64; 4],
}

/// What the defaults of `[initial]` come from.
pub(crate) struct Defaults<'a> {
    /// The trajectory's start, m, and the key it comes from.
    pub(crate) position: (Vector3<f64>, &'a str),
    /// The hover rotor speed, rad/s.
    pub(crate) hover_speed: f64,
    /// Whether `[ground]` is on (the start must be on or above it).
    pub(crate) ground: bool,
}

/// `[initial]`, resolved, and the state it gives.
pub(crate) fn resolve(
    raw: Option<&RawInitial>,
    d: &Defaults<'_>,
    cx: &Ctx<'_>,
) -> Result<(Initial, State), ScenarioError> {
    let i = raw.cloned().unwrap_or_default();
    let (start, start_key) = d.position;
    let initial = Initial {
        position: i.position.unwrap_or(start.into()),
        velocity: i.velocity.unwrap_or([0.0; 3]),
        attitude: i.attitude.unwrap_or([1.0, 0.0, 0.0, 0.0]),
        angular_velocity: i.angular_velocity.unwrap_or([0.0; 3]),
        rotor_speeds: i.rotor_speeds.unwrap_or([d.hover_speed; 4]),
    };
    let position_key = if i.position.is_some() {
        "initial.position"
    } else {
        start_key
    };
    if i.position.is_some() {
        cx.each("initial.position", initial.position, Ctx::finite)?;
    }
    cx.each("initial.velocity", initial.velocity, Ctx::finite)?;
    cx.each("initial.attitude", initial.attitude, Ctx::finite)?;
    cx.each(
        "initial.angular_velocity",
        initial.angular_velocity,
        Ctx::finite,
    )?;
    cx.each(
        "initial.rotor_speeds",
        initial.rotor_speeds,
        Ctx::non_negative,
    )?;
    let [w, x, y, z] = initial.attitude;
    let q = Quaternion::new(w, x, y, z);
    if q.norm() < 1e-9 {
        return Err(cx.error(
            "initial.attitude",
            "quaternion [qw, qx, qy, qz] has zero norm; the identity is [1, 0, 0, 0]",
        ));
    }
    if d.ground && initial.position[2] < 0.0 {
        let from = if i.position.is_some() {
            String::new()
        } else {
            " (the trajectory's start, where the vehicle starts without initial.position)"
                .to_owned()
        };
        return Err(cx.error(
            position_key,
            format!(
                "z = {} m{from} is below the ground (z = 0 with [ground])",
                short(initial.position[2])
            ),
        ));
    }
    let state = State {
        position_i: Vector3::from(initial.position),
        velocity_i: Vector3::from(initial.velocity),
        attitude_ib: UnitQuaternion::new_normalize(q),
        rates_b: Vector3::from(initial.angular_velocity),
        rotor_speeds: Vector4::from(initial.rotor_speeds),
    };
    Ok((initial, state))
}
