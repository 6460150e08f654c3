//! `kind = "loop"`: the paper's example 2, an approach, a full turn about
//! body x and a recovery to level hover.

use core::f64::consts::{FRAC_PI_2, PI};

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::trajectory::{LoopManeuver, Trajectory as CoreTrajectory};
use serde::{Deserialize, Serialize};

use super::Built;
use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::{approx, short};
use crate::scene::SceneObject;

/// `kind = "loop"` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoop {
    /// Roll held during the approach, rad (default [`Loop::APPROACH_ROLL`],
    /// the paper's `−π/9`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approach_roll: Option<f64>,
    /// `T1`, s.
    pub approach_time: f64,
    /// Thrust during the approach, as a multiple of the weight (default
    /// `1/cos(approach_roll)`: level flight).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approach_thrust: Option<f64>,
    /// `T2`, s.
    pub turn_end: f64,
    /// Thrust during the turn, as a multiple of the weight (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_thrust: Option<f64>,
    /// Level hover point after the turn, m.
    pub recovery: [f64; 3],
    /// Heading, rad (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
}

/// `kind = "loop"`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Loop {
    /// rad.
    pub approach_roll: f64,
    /// s.
    pub approach_time: f64,
    /// × the weight.
    pub approach_thrust: f64,
    /// s.
    pub turn_end: f64,
    /// × the weight.
    pub turn_thrust: f64,
    /// m.
    pub recovery: [f64; 3],
    /// rad.
    pub yaw: f64,
}

impl Loop {
    /// Default `trajectory.approach_roll`, rad: the paper's `−π/9`.
    pub const APPROACH_ROLL: f64 = -PI / 9.0;
}

/// The loop, resolved and built for a vehicle whose thrust at full speed is
/// `thrust_to_weight` times its weight.
pub(crate) fn resolve(
    l: &RawLoop,
    thrust_to_weight: f64,
    cx: &Ctx<'_>,
) -> Result<(Loop, Built), ScenarioError> {
    let approach_roll = cx.finite(
        "trajectory.approach_roll",
        l.approach_roll.unwrap_or(Loop::APPROACH_ROLL),
    )?;
    let approach_thrust = match l.approach_thrust {
        Some(t) => cx.non_negative("trajectory.approach_thrust", t)?,
        None => {
            // Level flight at roll φ needs 1/cos φ times the weight.
            let level = 1.0 / approach_roll.cos();
            if !(approach_roll.abs() < FRAC_PI_2 && level <= thrust_to_weight) {
                return Err(cx.error(
                    "trajectory.approach_roll",
                    format!(
                        "{} rad: level flight at this roll needs 1/cos(roll) = {} times the weight, more than the vehicle's thrust-to-weight ratio {}; give a smaller roll, or approach_thrust",
                        short(approach_roll),
                        approx(level),
                        approx(thrust_to_weight)
                    ),
                ));
            }
            level
        }
    };
    let lp = Loop {
        approach_roll,
        approach_time: cx.non_negative("trajectory.approach_time", l.approach_time)?,
        approach_thrust,
        turn_end: cx.positive("trajectory.turn_end", l.turn_end)?,
        turn_thrust: cx.non_negative("trajectory.turn_thrust", l.turn_thrust.unwrap_or(1.0))?,
        recovery: cx.each("trajectory.recovery", l.recovery, Ctx::finite)?,
        yaw: cx.finite("trajectory.yaw", l.yaw.unwrap_or(0.0))?,
    };
    let core = LoopManeuver::new(
        lp.approach_roll,
        lp.approach_time,
        lp.approach_thrust,
        lp.turn_end,
        lp.turn_thrust,
        Vector3::from(lp.recovery),
        lp.yaw,
    )
    .map_err(|e| cx.param("", e))?;
    let recovery = Vector3::from(lp.recovery);
    let built = Built {
        trajectory: CoreTrajectory::Loop(core),
        objects: vec![SceneObject::Marker {
            position: recovery,
            label: "recovery".into(),
        }],
        // The loop starts with an attitude schedule: at its recovery
        // altitude, above the origin.
        start: Vector3::new(0.0, 0.0, recovery.z),
        start_key: "trajectory.recovery".into(),
    };
    Ok((lp, built))
}
