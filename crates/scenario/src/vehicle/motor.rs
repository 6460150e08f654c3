//! `[vehicle.motor]`: the paper's DC motor (eq. 6), by its idle speed and
//! time constant or by its passport values; or a measured command → thrust
//! curve behind an ESC, with its rise and fall time constants.

use quatcopter_core::vehicle::{Motor as CoreMotor, ThrustCurve};
use serde::{Deserialize, Serialize, Serializer};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `vehicle.motor.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MotorModelName {
    /// The paper's voltage-driven DC motor, eq. (6) (the default).
    #[default]
    Dc,
    /// A command → thrust curve with rise and fall time constants.
    Curve,
}

/// `[vehicle.motor]` as the file gives it: `model = "dc"` (the default)
/// with `idle_speed` and `time_constant` or the passport values `inertia`
/// and `starting_torque`; or `model = "curve"` with `thrust_curve`,
/// `rise_time_constant` and `fall_time_constant`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotor {
    /// `"dc"` or `"curve"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<MotorModelName>,
    /// `Ω_idle`, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_speed: Option<f64>,
    /// `t_c`, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_constant: Option<f64>,
    /// `I_m`, kg·m².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// `M_S`, N·m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starting_torque: Option<f64>,
    /// `[a₀, a₁, a₂]`: `T(u) = a₀ + a₁u + a₂u²`, N per rotor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_curve: Option<[f64; 3]>,
    /// `τ_rise`, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rise_time_constant: Option<f64>,
    /// `τ_fall`, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fall_time_constant: Option<f64>,
    /// `Ω_max`, rad/s (default: the speed at full command).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

impl RawMotor {
    /// `self` over `base` (a preset's motor): each key the file gives
    /// replaces the preset's; a motor of another `model` replaces the
    /// preset's whole, and so does a DC motor given in the other form
    /// (`time_constant` against `inertia` with `starting_torque`).
    #[must_use]
    pub(crate) fn over(&self, base: &RawMotor) -> RawMotor {
        let model = |m: &RawMotor| m.model.unwrap_or_default();
        if self.model.is_some() && model(self) != model(base) {
            return self.clone();
        }
        let mut out = base.clone();
        let given_form = self.time_constant.is_some()
            || self.inertia.is_some()
            || self.starting_torque.is_some();
        if given_form {
            out.time_constant = self.time_constant;
            out.inertia = self.inertia;
            out.starting_torque = self.starting_torque;
        }
        out.model = self.model.or(base.model);
        out.idle_speed = self.idle_speed.or(base.idle_speed);
        out.thrust_curve = self.thrust_curve.or(base.thrust_curve);
        out.rise_time_constant = self.rise_time_constant.or(base.rise_time_constant);
        out.fall_time_constant = self.fall_time_constant.or(base.fall_time_constant);
        out.max_speed = self.max_speed.or(base.max_speed);
        out
    }
}

/// How a DC motor is given.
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

/// The motor's law, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorModel {
    /// The paper's DC motor.
    Dc {
        /// `Ω_idle`, rad/s.
        idle_speed: f64,
        /// Time constant or passport values.
        form: MotorForm,
    },
    /// A thrust curve.
    Curve {
        /// `[a₀, a₁, a₂]`, N.
        thrust_curve: [f64; 3],
        /// `τ_rise`, s.
        rise_time_constant: f64,
        /// `τ_fall`, s.
        fall_time_constant: f64,
    },
}

/// `[vehicle.motor]`, resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// The law and its figures.
    pub model: MotorModel,
    /// `Ω_max`, rad/s, when the file caps it below the speed at full
    /// command.
    pub max_speed: Option<f64>,
}

impl Motor {
    /// The passport inertia `I_m`, kg·m², when the motor is given by it.
    #[must_use]
    pub fn passport_inertia(&self) -> Option<f64> {
        match self.model {
            MotorModel::Dc {
                form: MotorForm::Passport { inertia, .. },
                ..
            } => Some(inertia),
            _ => None,
        }
    }
}

impl Serialize for Motor {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut raw = RawMotor {
            max_speed: self.max_speed,
            ..RawMotor::default()
        };
        match self.model {
            MotorModel::Dc { idle_speed, form } => {
                raw.model = Some(MotorModelName::Dc);
                raw.idle_speed = Some(idle_speed);
                match form {
                    MotorForm::TimeConstant(t) => raw.time_constant = Some(t),
                    MotorForm::Passport {
                        inertia,
                        starting_torque,
                    } => {
                        raw.inertia = Some(inertia);
                        raw.starting_torque = Some(starting_torque);
                    }
                }
            }
            MotorModel::Curve {
                thrust_curve,
                rise_time_constant,
                fall_time_constant,
            } => {
                raw.model = Some(MotorModelName::Curve);
                raw.thrust_curve = Some(thrust_curve);
                raw.rise_time_constant = Some(rise_time_constant);
                raw.fall_time_constant = Some(fall_time_constant);
            }
        }
        raw.serialize(s)
    }
}

const KEY: &str = "vehicle.motor";

/// The motor `m` on rotors of thrust coefficient `k` (N/(rad/s)²),
/// resolved and built.
pub(crate) fn resolve(
    m: &RawMotor,
    k: f64,
    cx: &Ctx<'_>,
) -> Result<(Motor, CoreMotor), ScenarioError> {
    let model = m.model.unwrap_or_default();
    let foreign: &[(&str, bool)] = match model {
        MotorModelName::Dc => &[
            ("thrust_curve", m.thrust_curve.is_some()),
            ("rise_time_constant", m.rise_time_constant.is_some()),
            ("fall_time_constant", m.fall_time_constant.is_some()),
        ],
        MotorModelName::Curve => &[
            ("idle_speed", m.idle_speed.is_some()),
            ("time_constant", m.time_constant.is_some()),
            ("inertia", m.inertia.is_some()),
            ("starting_torque", m.starting_torque.is_some()),
        ],
    };
    if let Some((key, _)) = foreign.iter().find(|(_, given)| *given) {
        let (this, other) = match model {
            MotorModelName::Dc => ("dc", "curve"),
            MotorModelName::Curve => ("curve", "dc"),
        };
        return Err(cx.error(
            format!("{KEY}.{key}"),
            format!(
                "is a key of a motor of model = \"{other}\", not of this one (model = \"{this}\"{})",
                if model == MotorModelName::Dc {
                    ", the default"
                } else {
                    ""
                }
            ),
        ));
    }
    let (resolved, core) = match model {
        MotorModelName::Dc => dc(m, cx)?,
        MotorModelName::Curve => curve(m, k, cx)?,
    };
    let core = match m.max_speed {
        Some(s) => core
            .with_max_speed(cx.positive("vehicle.motor.max_speed", s)?)
            .map_err(|e| cx.param("vehicle", e))?,
        None => core,
    };
    let motor = Motor {
        model: resolved,
        max_speed: m.max_speed,
    };
    Ok((motor, core))
}

/// The paper's motor.
fn dc(m: &RawMotor, cx: &Ctx<'_>) -> Result<(MotorModel, CoreMotor), ScenarioError> {
    let Some(idle_speed) = m.idle_speed else {
        return Err(cx.error(KEY, "missing key `idle_speed` (a number)"));
    };
    let idle_speed = cx.positive("vehicle.motor.idle_speed", idle_speed)?;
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
    if !core.time_constant().is_finite() {
        return Err(cx.error(
            "vehicle.motor.starting_torque",
            "is too small for the inertia: the time constant I_m Ω_idle / M_S overflows",
        ));
    }
    Ok((MotorModel::Dc { idle_speed, form }, core))
}

/// A thrust curve.
fn curve(m: &RawMotor, k: f64, cx: &Ctx<'_>) -> Result<(MotorModel, CoreMotor), ScenarioError> {
    let need = |key: &str, x: Option<f64>, what: &str| {
        x.ok_or_else(|| {
            cx.error(
                KEY,
                format!("missing key `{key}` ({what}): a motor of model = \"curve\" needs thrust_curve, rise_time_constant and fall_time_constant"),
            )
        })
    };
    let Some(thrust) = m.thrust_curve else {
        return Err(cx.error(
            KEY,
            "missing key `thrust_curve` ([a0, a1, a2], N): a motor of model = \"curve\" needs thrust_curve, rise_time_constant and fall_time_constant",
        ));
    };
    let rise = need("rise_time_constant", m.rise_time_constant, "s")?;
    let fall = need("fall_time_constant", m.fall_time_constant, "s")?;
    cx.each("vehicle.motor.thrust_curve", thrust, Ctx::finite)?;
    let rise = cx.positive("vehicle.motor.rise_time_constant", rise)?;
    let fall = cx.positive("vehicle.motor.fall_time_constant", fall)?;
    let curve = ThrustCurve::new(thrust, k, rise, fall).map_err(|e| cx.param("vehicle", e))?;
    Ok((
        MotorModel::Curve {
            thrust_curve: thrust,
            rise_time_constant: rise,
            fall_time_constant: fall,
        },
        CoreMotor::from_thrust_curve(curve),
    ))
}
