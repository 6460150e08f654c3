//! The paper's example 2: a loop (a full turn about the body x axis).

use core::f64::consts::TAU;

use nalgebra::Vector3;

use super::{AttitudePoint, PathPoint, Reference};
use crate::math::EulerZyx;
use crate::params::{ParamError, non_negative, positive};

/// The loop, in three phases (`docs/conventions.md`, the paper's example 2
/// with its misprint corrected):
///
/// 1. **Approach**, `0 ≤ t < T1`: hold roll `φ_d = approach_roll` (the
///    paper's `−π/9`) at heading `yaw` with thrust `approach_thrust · m g`.
///    The tilted thrust accelerates the vehicle along its body y axis; a
///    thrust above `m g / cos φ_d` also makes it climb.
/// 2. **Turn**, `T1 ≤ t ≤ T2`: `φ_d = 2π (t − T1)/(T2 − T1)` with the
///    matching body rate `ω_d = (2π/(T2 − T1), 0, 0)` fed forward, and the
///    collective thrust held at `turn_thrust · m g` (1.0 = hover thrust:
///    the rotors keep their full symmetric range for the roll torque).
///    Over a uniform turn the thrust's vertical push averages to zero, so
///    the vehicle is ballistic on average: it loses `g (T2 − T1)` of
///    vertical speed. Entering the turn climbing at half that makes the turn
///    end at the altitude it began.
/// 3. **Recovery**, `t > T2`: the full cascade flies to a level hover at
///    `recovery` with heading `yaw`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopManeuver {
    approach_roll: f64,
    approach_time: f64,
    approach_thrust: f64,
    turn_end: f64,
    turn_thrust: f64,
    recovery: Vector3<f64>,
    yaw: f64,
}

impl LoopManeuver {
    /// See the type's documentation for the phases. Times in s, angles in rad,
    /// positions in m, thrusts as ratios to the weight.
    ///
    /// # Errors
    /// The `trajectory.*` field that is out of range: times must satisfy
    /// `0 ≤ T1 < T2`, thrusts must be finite and ≥ 0, the rest finite.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        approach_roll: f64,
        approach_time: f64,
        approach_thrust: f64,
        turn_end: f64,
        turn_thrust: f64,
        recovery: Vector3<f64>,
        yaw: f64,
    ) -> Result<Self, ParamError> {
        finite("trajectory.approach_roll", approach_roll)?;
        finite("trajectory.yaw", yaw)?;
        non_negative("trajectory.approach_thrust", approach_thrust)?;
        non_negative("trajectory.turn_thrust", turn_thrust)?;
        if !recovery.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("trajectory.recovery", "must be finite"));
        }
        non_negative("trajectory.approach_time", approach_time)?;
        positive("trajectory.turn_end", turn_end)?;
        if turn_end <= approach_time {
            return Err(ParamError::new(
                "trajectory.turn_end",
                format!("{turn_end} s must be after approach_time {approach_time} s"),
            ));
        }
        Ok(Self {
            approach_roll,
            approach_time,
            approach_thrust,
            turn_end,
            turn_thrust,
            recovery,
            yaw,
        })
    }

    /// `T1`, s: the end of the approach.
    #[must_use]
    pub fn approach_time(&self) -> f64 {
        self.approach_time
    }

    /// `T2`, s: the end of the turn.
    #[must_use]
    pub fn turn_end(&self) -> f64 {
        self.turn_end
    }

    /// The level hover point the vehicle recovers to, m.
    #[must_use]
    pub fn recovery(&self) -> Vector3<f64> {
        self.recovery
    }

    /// The reference at `t`.
    #[must_use]
    pub fn sample(&self, t: f64) -> Reference {
        if t < self.approach_time {
            self.rolled(self.approach_roll, 0.0, self.approach_thrust)
        } else if t <= self.turn_end {
            let rate = TAU / (self.turn_end - self.approach_time);
            self.rolled(rate * (t - self.approach_time), rate, self.turn_thrust)
        } else {
            Reference::Path(PathPoint::hold(self.recovery, self.yaw))
        }
    }

    /// `q_d = q_z(yaw) ⊗ q_x(roll)`, rolling at `rate` [rad/s] about body x.
    fn rolled(&self, roll: f64, rate: f64, thrust_to_weight: f64) -> Reference {
        let euler = EulerZyx {
            roll,
            pitch: 0.0,
            yaw: self.yaw,
        };
        Reference::Attitude(AttitudePoint {
            attitude: euler.to_quaternion(),
            rates_b: Vector3::new(rate, 0.0, 0.0),
            thrust_to_weight,
            euler: Some(euler),
        })
    }
}

fn finite(field: &'static str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParamError::new(field, format!("must be finite, got {v}")))
    }
}
