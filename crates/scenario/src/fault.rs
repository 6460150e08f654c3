//! `[[fault]]`: scheduled failures (a motor that stops or loses part of
//! its thrust, a battery cell, a sensor that freezes or drops out); the
//! core's `sim/faults.rs` says what each does.

use quatcopter_core::sim::{
    FailingSensor, Fault as CoreFault, FaultKind as CoreKind, SensorFailure, Simulation,
};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `fault[].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKindName {
    /// A motor stops.
    MotorStop,
    /// A rotor loses a fraction of its thrust.
    ThrustLoss,
    /// A battery cell fails short.
    BatteryCell,
    /// A sensor keeps its last reading.
    SensorFreeze,
    /// A sensor reports nothing.
    SensorDropout,
}

/// `fault[].sensor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SensorName {
    /// The gyroscope.
    Gyro,
    /// The accelerometer.
    Accelerometer,
    /// The position fixes.
    Position,
    /// The barometer.
    Barometer,
    /// The magnetometer.
    Magnetometer,
}

impl SensorName {
    fn core(self) -> FailingSensor {
        match self {
            Self::Gyro => FailingSensor::Gyro,
            Self::Accelerometer => FailingSensor::Accelerometer,
            Self::Position => FailingSensor::Position,
            Self::Barometer => FailingSensor::Barometer,
            Self::Magnetometer => FailingSensor::Magnetometer,
        }
    }
}

/// One `[[fault]]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawFault {
    /// What fails.
    pub kind: FaultKindName,
    /// When, s.
    pub at: f64,
    /// Which motor, 1 to 4 (`motor_stop`, `thrust_loss`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<i64>,
    /// The share of the thrust lost, in `(0, 1]` (`thrust_loss`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
    /// Which sensor (`sensor_freeze`, `sensor_dropout`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<SensorName>,
    /// How long, s (`sensor_*`; absent: to the end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
}

/// One `[[fault]]`, resolved (the keys its kind takes).
pub type Fault = RawFault;

/// Fault `i` as the file gives it, checked, and the core's.
pub(crate) fn resolve(
    f: &RawFault,
    i: usize,
    cx: &Ctx<'_>,
) -> Result<(Fault, CoreFault), ScenarioError> {
    let key = format!("fault[{i}]");
    let at = cx.non_negative(&format!("{key}.at"), f.at)?;
    let takes: &[&str] = match f.kind {
        FaultKindName::MotorStop => &["motor"],
        FaultKindName::ThrustLoss => &["motor", "fraction"],
        FaultKindName::BatteryCell => &[],
        FaultKindName::SensorFreeze | FaultKindName::SensorDropout => &["sensor", "duration"],
    };
    let given = [
        ("motor", f.motor.is_some()),
        ("fraction", f.fraction.is_some()),
        ("sensor", f.sensor.is_some()),
        ("duration", f.duration.is_some()),
    ];
    let kind_name = serde_name(f.kind);
    if let Some((k, _)) = given.iter().find(|(k, g)| *g && !takes.contains(k)) {
        return Err(cx.error(
            format!("{key}.{k}"),
            format!(
                "is not a key of a fault of kind = \"{kind_name}\" (it takes {})",
                if takes.is_empty() {
                    "only `at`".to_owned()
                } else {
                    takes
                        .iter()
                        .map(|t| format!("`{t}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ),
        ));
    }
    let missing = |k: &str, what: &str| {
        cx.error(
            key.clone(),
            format!("missing key `{k}` ({what}) for a fault of kind = \"{kind_name}\""),
        )
    };
    let motor = || -> Result<usize, ScenarioError> {
        let m = f.motor.ok_or_else(|| missing("motor", "1 to 4"))?;
        if !(1..=4).contains(&m) {
            return Err(cx.error(
                format!("{key}.motor"),
                format!(
                    "a quad-X has motors 1 to 4 (rotor 1 front left, then counter-clockwise seen from above), got {m}"
                ),
            ));
        }
        Ok((m - 1) as usize)
    };
    let kind = match f.kind {
        FaultKindName::MotorStop => CoreKind::MotorStop { motor: motor()? },
        FaultKindName::ThrustLoss => {
            let fraction = f
                .fraction
                .ok_or_else(|| missing("fraction", "the share of thrust lost, in (0, 1]"))?;
            if !(fraction > 0.0 && fraction <= 1.0) {
                return Err(cx.error(
                    format!("{key}.fraction"),
                    format!("the share of thrust lost must be in (0, 1], got {fraction}"),
                ));
            }
            CoreKind::ThrustLoss {
                motor: motor()?,
                fraction,
            }
        }
        FaultKindName::BatteryCell => CoreKind::BatteryCell,
        FaultKindName::SensorFreeze | FaultKindName::SensorDropout => {
            let sensor = f.sensor.ok_or_else(|| {
                missing(
                    "sensor",
                    "\"gyro\", \"accelerometer\", \"position\", \"barometer\" or \"magnetometer\"",
                )
            })?;
            if let Some(d) = f.duration {
                cx.positive(&format!("{key}.duration"), d)?;
            }
            CoreKind::Sensor {
                sensor: sensor.core(),
                failure: if f.kind == FaultKindName::SensorFreeze {
                    SensorFailure::Freeze
                } else {
                    SensorFailure::Dropout
                },
                duration: f.duration,
            }
        }
    };
    let core = CoreFault::new(kind, at).map_err(|e| cx.param(&key, e))?;
    Ok((f.clone(), core))
}

/// `simulation` with the faults `core` (`faults` as the file gives them,
/// to place the errors).
pub(crate) fn attach(
    simulation: Simulation,
    core: Vec<CoreFault>,
    faults: &[Fault],
    cx: &Ctx<'_>,
) -> Result<Simulation, ScenarioError> {
    let why = |i: usize, message: String| cx.error(format!("fault[{i}].kind"), message);
    for (i, f) in faults.iter().enumerate() {
        if f.kind == FaultKindName::BatteryCell && simulation.vehicle().battery().is_none() {
            return Err(why(
                i,
                "a battery cell cannot fail: the vehicle has no battery (add [vehicle.battery])"
                    .to_owned(),
            ));
        }
        if let Some(sensor) = f.sensor {
            let table = match sensor {
                SensorName::Gyro | SensorName::Accelerometer => None,
                SensorName::Position => Some("position"),
                SensorName::Barometer => Some("barometer"),
                SensorName::Magnetometer => Some("magnetometer"),
            };
            let flies = simulation.sensing().is_some_and(|s| {
                let c = s.sensors();
                match sensor {
                    SensorName::Gyro | SensorName::Accelerometer => true,
                    SensorName::Position => c.position.is_some(),
                    SensorName::Barometer => c.barometer.is_some(),
                    SensorName::Magnetometer => c.magnetometer.is_some(),
                }
            });
            if !flies {
                return Err(cx.error(
                    format!("fault[{i}].sensor"),
                    format!(
                        "the {} cannot fail: the run does not fly it (add [sensors]{})",
                        sensor.core().name(),
                        table.map_or_else(String::new, |t| format!(" with [sensors.{t}]"))
                    ),
                ));
            }
        }
    }
    simulation
        .with_faults(core)
        .map_err(|e| cx.error("fault", e.reason))
}

fn serde_name(kind: FaultKindName) -> &'static str {
    match kind {
        FaultKindName::MotorStop => "motor_stop",
        FaultKindName::ThrustLoss => "thrust_loss",
        FaultKindName::BatteryCell => "battery_cell",
        FaultKindName::SensorFreeze => "sensor_freeze",
        FaultKindName::SensorDropout => "sensor_dropout",
    }
}
