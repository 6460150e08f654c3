//! The autopilot's flight settings: the speeds and heights its automatic
//! modes (take-off, land, return, missions) fly with, and how long an
//! offboard setpoint lasts. Read and set like the controller's parameters
//! ([`crate::Command::Parameters`], [`crate::Command::SetParameter`]); the
//! MAVLink front end shows them under PX4's names (`MIS_TAKEOFF_ALT`, ...).
//!
//! The defaults are PX4's multicopter defaults where PX4 has the setting
//! (named in each field's doc), so scripts written for PX4 see the numbers
//! they expect.

use crate::error::{CommandError, MAX_TIMEOUT};
use crate::params::{ParamValue, Parameter};

/// The settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotSettings {
    /// Take-off height above home, m (PX4 `MIS_TAKEOFF_ALT`, 2.5).
    pub takeoff_altitude: f64,
    /// Peak climb speed of a take-off, m/s (PX4 `MPC_TKO_SPEED`, 1.5).
    pub takeoff_speed: f64,
    /// Peak descent speed of a landing, m/s (PX4 `MPC_LAND_SPEED`, 0.7).
    pub land_speed: f64,
    /// Peak speed between mission waypoints and on the way home, m/s
    /// (PX4 `MPC_XY_CRUISE`, 5).
    pub cruise_speed: f64,
    /// Peak climb speed of a return's climb, m/s (PX4 `MPC_Z_VEL_MAX_UP`, 3).
    pub climb_speed: f64,
    /// A return first climbs to this height above home when lower, m
    /// (PX4 `RTL_RETURN_ALT`, 60).
    pub return_altitude: f64,
    /// A mission waypoint that gives no acceptance radius is reached
    /// within this distance, m (PX4 `NAV_ACC_RAD`, 2).
    pub acceptance_radius: f64,
    /// An offboard setpoint is flown for this long without a new one, then
    /// the vehicle holds, simulated s (PX4 `COM_OF_LOSS_T`, 1).
    pub setpoint_timeout: f64,
    /// After a landing the vehicle disarms after this long on the ground,
    /// simulated s; 0 never (PX4 `COM_DISARM_LAND`, 2).
    pub disarm_after_landing: f64,
}

impl Default for AutopilotSettings {
    fn default() -> Self {
        Self {
            takeoff_altitude: 2.5,
            takeoff_speed: 1.5,
            land_speed: 0.7,
            cruise_speed: 5.0,
            climb_speed: 3.0,
            return_altitude: 60.0,
            acceptance_radius: 2.0,
            setpoint_timeout: 1.0,
            disarm_after_landing: 2.0,
        }
    }
}

/// One setting: its name, the range it may take (`min` exclusive when
/// `positive`), what it is.
struct Spec {
    name: &'static str,
    min: f64,
    max: f64,
    positive: bool,
    description: &'static str,
    field: fn(&mut AutopilotSettings) -> &mut f64,
}

const SPECS: [Spec; 9] = [
    Spec {
        name: "takeoff_altitude",
        min: 0.0,
        max: 1000.0,
        positive: true,
        description: "take-off height above home, m",
        field: |s| &mut s.takeoff_altitude,
    },
    Spec {
        name: "takeoff_speed",
        min: 0.0,
        max: 20.0,
        positive: true,
        description: "peak climb speed of a take-off, m/s",
        field: |s| &mut s.takeoff_speed,
    },
    Spec {
        name: "land_speed",
        min: 0.0,
        max: 5.0,
        positive: true,
        description: "peak descent speed of a landing, m/s",
        field: |s| &mut s.land_speed,
    },
    Spec {
        name: "cruise_speed",
        min: 0.0,
        max: 20.0,
        positive: true,
        description: "peak speed between mission waypoints and on the way home, m/s",
        field: |s| &mut s.cruise_speed,
    },
    Spec {
        name: "climb_speed",
        min: 0.0,
        max: 20.0,
        positive: true,
        description: "peak climb speed of a return, m/s",
        field: |s| &mut s.climb_speed,
    },
    Spec {
        name: "return_altitude",
        min: 0.0,
        max: 1000.0,
        positive: false,
        description: "a return first climbs to this height above home, m",
        field: |s| &mut s.return_altitude,
    },
    Spec {
        name: "acceptance_radius",
        min: 0.0,
        max: 1000.0,
        positive: true,
        description: "a waypoint without its own radius is reached this close, m",
        field: |s| &mut s.acceptance_radius,
    },
    Spec {
        name: "setpoint_timeout",
        min: 0.0,
        max: MAX_TIMEOUT,
        positive: true,
        description: "an offboard setpoint lapses (and the vehicle holds) after this long, s",
        field: |s| &mut s.setpoint_timeout,
    },
    Spec {
        name: "disarm_after_landing",
        min: 0.0,
        max: 3600.0,
        positive: false,
        description: "disarm after this long landed, s; 0 never",
        field: |s| &mut s.disarm_after_landing,
    },
];

impl AutopilotSettings {
    /// The settings as parameters.
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        let mut s = *self;
        SPECS
            .iter()
            .map(|spec| Parameter {
                name: spec.name.into(),
                value: ParamValue::Number(*(spec.field)(&mut s)),
                range: Some([spec.min, spec.max]),
                choices: None,
                description: format!(
                    "{}; {}",
                    spec.description,
                    if spec.positive { "> 0" } else { ">= 0" }
                ),
            })
            .collect()
    }

    /// Whether `name` is one of the settings.
    #[must_use]
    pub fn has(name: &str) -> bool {
        SPECS.iter().any(|s| s.name == name)
    }

    /// Sets `name` to `value`; returns it read back.
    ///
    /// # Errors
    /// An unknown name, a value that is not a number in its range.
    pub fn set(&mut self, name: &str, value: &ParamValue) -> Result<Parameter, CommandError> {
        const C: &str = "set_parameter";
        let Some(spec) = SPECS.iter().find(|s| s.name == name) else {
            return Err(CommandError::new(C, name, "is not a flight setting"));
        };
        let range = if spec.positive {
            format!("({}, {}]", spec.min, spec.max)
        } else {
            format!("[{}, {}]", spec.min, spec.max)
        };
        let v = match value {
            ParamValue::Number(v)
                if v.is_finite()
                    && *v <= spec.max
                    && (*v > spec.min || (!spec.positive && *v == spec.min)) =>
            {
                *v
            }
            other => {
                return Err(CommandError::new(
                    C,
                    name,
                    format!("must be a number in {range}, got {other:?}"),
                ));
            }
        };
        *(spec.field)(self) = v;
        Ok(self
            .parameters()
            .into_iter()
            .find(|p| p.name == name)
            .expect("a known setting"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_reads_back_and_refuses_out_of_range() {
        let mut s = AutopilotSettings::default();
        let p = s.set("takeoff_altitude", &ParamValue::Number(5.0)).unwrap();
        assert_eq!(p.value, ParamValue::Number(5.0));
        assert_eq!(s.takeoff_altitude, 5.0);
        let e = s
            .set("takeoff_altitude", &ParamValue::Number(0.0))
            .unwrap_err();
        assert!(e.message.contains("(0, 1000]"), "{e}");
        assert!(s.set("return_altitude", &ParamValue::Number(0.0)).is_ok());
        assert!(s.set("land_speed", &ParamValue::Number(f64::NAN)).is_err());
        assert!(s.set("nope", &ParamValue::Number(1.0)).is_err());
        assert_eq!(s.takeoff_altitude, 5.0);
        assert_eq!(s.parameters().len(), SPECS.len());
    }
}
