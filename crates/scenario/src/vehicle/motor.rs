//! `[vehicle.motor]`: the paper's eq. (6), by its idle speed and time
//! constant or by its passport values.

use quatcopter_core::vehicle::Motor as CoreMotor;
use serde::{Deserialize, Serialize, Serializer};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `[vehicle.motor]` as the file gives it: `idle_speed` with
/// `time_constant`, or with the passport values `inertia` and
/// `starting_torque`.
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

/// How the motor is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorForm {
    /// `t_c`, s.
    TimeConstant(f64),
    /// The passport values.
    Passport {
        /// `I_m`, kg·m².
        inertia: f64,
        /// `M_S`, N·m.
        starting_torque: f64,
    },
}

/// `[vehicle.motor]`, resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// `Ω_idle`, rad/s.
    pub idle_speed: f64,
    /// Time constant or passport values.
    pub form: MotorForm,
    /// `Ω_max`, rad/s, when the file caps it below `idle_speed`.
    pub max_speed: Option<f64>,
}

impl Serialize for Motor {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (time_constant, inertia, starting_torque) = match self.form {
            MotorForm::TimeConstant(t) => (Some(t), None, None),
            MotorForm::Passport {
                inertia,
                starting_torque,
            } => (None, Some(inertia), Some(starting_torque)),
        };
        RawMotor {
            idle_speed: self.idle_speed,
            time_constant,
            inertia,
            starting_torque,
            max_speed: self.max_speed,
        }
        .serialize(s)
    }
}

/// The motor, resolved and built.
pub(crate) fn resolve(m: &RawMotor, cx: &Ctx<'_>) -> Result<(Motor, CoreMotor), ScenarioError> {
    const KEY: &str = "vehicle.motor";
    let idle_speed = cx.positive("vehicle.motor.idle_speed", m.idle_speed)?;
    let form = match (m.time_constant, m.inertia, m.starting_torque) {
        (Some(tc), None, None) => {
            MotorForm::TimeConstant(cx.positive("vehicle.motor.time_constant", tc)?)
        }
        (None, Some(i), Some(s)) => MotorForm::Passport {
            inertia: cx.positive("vehicle.motor.inertia", i)?,
            starting_torque: cx.positive("vehicle.motor.starting_torque", s)?,
        },
        (Some(_), _, _) => {
            return Err(cx.error(
                "vehicle.motor.time_constant",
                "give either time_constant or the passport values inertia and starting_torque, not both",
            ));
        }
        (None, Some(_), None) | (None, None, Some(_)) => {
            let missing = if m.inertia.is_none() {
                "inertia"
            } else {
                "starting_torque"
            };
            return Err(cx.error(
                KEY,
                format!(
                    "missing key `{missing}`: the passport form needs inertia and starting_torque"
                ),
            ));
        }
        (None, None, None) => {
            return Err(cx.error(
                KEY,
                "missing key `time_constant` (s), or the passport values `inertia` (kg m²) and `starting_torque` (N m)",
            ));
        }
    };
    let core = match form {
        MotorForm::TimeConstant(tc) => CoreMotor::from_time_constant(idle_speed, tc),
        MotorForm::Passport {
            inertia,
            starting_torque,
        } => CoreMotor::from_passport(inertia, starting_torque, idle_speed),
    }
    .map_err(|e| cx.param("vehicle", e))?;
    let core = match m.max_speed {
        Some(s) => core
            .with_max_speed(cx.positive("vehicle.motor.max_speed", s)?)
            .map_err(|e| cx.param("vehicle", e))?,
        None => core,
    };
    if !core.time_constant().is_finite() {
        return Err(cx.error(
            "vehicle.motor.starting_torque",
            "is too small for the inertia: the time constant I_m Ω_idle / M_S overflows",
        ));
    }
    let motor = Motor {
        idle_speed,
        form,
        max_speed: m.max_speed,
    };
    Ok((motor, core))
}
