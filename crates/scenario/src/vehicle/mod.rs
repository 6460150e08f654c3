//! `[vehicle]`: the rigid body and the rotors of the paper's eqs. (3)–(5),
//! with its motor (`[vehicle.motor]`, eq. 6 or a thrust curve) and its
//! battery (`[vehicle.battery]`, off when absent); or a preset vehicle
//! (`presets.rs`) whose figures the file's keys override.

mod battery;
mod motor;
mod presets;

pub use battery::{Battery, DEFAULT_EMPTY_VOLTAGE, RawBattery};
pub use motor::{Motor, MotorForm, MotorModel, MotorModelName, RawMotor};
pub use presets::{DEFAULT_PRESET, PRESETS, Preset, names as preset_names, preset};

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::vehicle::{RotorGeometry, Vehicle as CoreVehicle};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::{approx, short};
use crate::read::MAX_MAGNITUDE;

/// `[vehicle]` as the file gives it: a `preset` and the keys that override
/// its figures, or every key of a vehicle of its own.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// The preset vehicle the other keys override.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// `m`, kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Diagonal of `I`, kg·m².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[f64; 3]>,
    /// `[lx, ly]`, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<[f64; 2]>,
    /// `k`, N/(rad/s)².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_coefficient: Option<f64>,
    /// `b`, N·m/(rad/s)².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_coefficient: Option<f64>,
    /// `[vehicle.motor]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<RawMotor>,
    /// `[vehicle.battery]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<RawBattery>,
}

impl RawVehicle {
    /// Whether the file gives no key at all (the default preset then).
    fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// `self` over `base` (a preset's table): each key the file gives
    /// replaces the preset's ([`RawMotor::over`] for the motor); the
    /// preset's battery is used only when the file asks for one.
    fn over(&self, base: &RawVehicle) -> RawVehicle {
        RawVehicle {
            preset: self.preset.clone(),
            mass: self.mass.or(base.mass),
            inertia: self.inertia.or(base.inertia),
            arm: self.arm.or(base.arm),
            thrust_coefficient: self.thrust_coefficient.or(base.thrust_coefficient),
            drag_coefficient: self.drag_coefficient.or(base.drag_coefficient),
            motor: match (&self.motor, &base.motor) {
                (Some(m), Some(b)) => Some(m.over(b)),
                (m, b) => m.clone().or_else(|| b.clone()),
            },
            battery: self.battery.as_ref().map(|b| match &base.battery {
                Some(p) => b.over(p),
                None => b.clone(),
            }),
        }
    }

    /// Whether the file itself gives `key` (`vehicle.motor.max_speed`).
    fn gives(&self, key: &str) -> bool {
        let Ok(value) = toml::Value::try_from(self) else {
            return false;
        };
        let mut v = &value;
        for part in key
            .trim_start_matches("vehicle")
            .split('.')
            .filter(|p| !p.is_empty())
        {
            let part = part.split('[').next().unwrap_or(part);
            match v.get(part) {
                Some(next) => v = next,
                None => return false,
            }
        }
        true
    }
}

/// `[vehicle]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
    /// The preset it was built from, when the file names one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// kg.
    pub mass: f64,
    /// kg·m².
    pub inertia: [f64; 3],
    /// m.
    pub arm: [f64; 2],
    /// N/(rad/s)².
    pub thrust_coefficient: f64,
    /// N·m/(rad/s)².
    pub drag_coefficient: f64,
    /// `[vehicle.motor]`.
    pub motor: Motor,
    /// `[vehicle.battery]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<Battery>,
}

/// The vehicle, resolved and built (without `[aero]`), and checked to hover
/// in `gravity` [m/s²] with finite rotor speeds: the hover speed
/// `√(m g / 4k)` and the thrust-to-weight ratio `(Ω_max / Ω_hover)²` must be
/// finite and positive. A preset's figures fill the keys the file leaves
/// out; an error about one of them says so.
pub(crate) fn resolve(
    v: &RawVehicle,
    gravity: f64,
    cx: &Ctx<'_>,
) -> Result<(Vehicle, CoreVehicle), ScenarioError> {
    let name = match &v.preset {
        Some(n) => Some(n.as_str()),
        None if v.is_empty() => Some(DEFAULT_PRESET),
        None => None,
    };
    let Some(name) = name else {
        return build(v, false, gravity, cx);
    };
    let Some(p) = preset(name) else {
        return Err(cx.error(
            "vehicle.preset",
            format!(
                "no preset vehicle named \"{name}\"; the presets are {} (`quatcopter vehicles` lists them)",
                preset_names()
            ),
        ));
    };
    let base = p
        .raw()
        .map_err(|e| cx.error("vehicle.preset", format!("the preset \"{name}\": {e}")))?;
    let mut merged = v.over(&base);
    merged.preset = Some(name.to_owned());
    build(&merged, true, gravity, cx).map_err(|mut e| {
        if let Some(key) = &e.key
            && key.starts_with("vehicle")
            && !v.gives(key)
        {
            e.message = format!(
                "{} (the figures of preset \"{name}\"; give the key in [vehicle] to change it)",
                e.message
            );
        }
        e
    })
}

/// A missing key's error: for a vehicle of its own, with the presets.
fn missing(cx: &Ctx<'_>, key: &str, what: &str, preset: bool) -> ScenarioError {
    let hint = if preset {
        String::new()
    } else {
        format!(
            " (or start from a preset vehicle: preset = one of {})",
            preset_names()
        )
    };
    cx.error("vehicle", format!("missing key `{key}` ({what}){hint}"))
}

/// The vehicle whose keys are `v` (a preset's figures merged in when
/// `preset`), resolved and built.
pub(crate) fn build(
    v: &RawVehicle,
    preset: bool,
    gravity: f64,
    cx: &Ctx<'_>,
) -> Result<(Vehicle, CoreVehicle), ScenarioError> {
    let mass = v
        .mass
        .ok_or_else(|| missing(cx, "mass", "a number", preset))?;
    let inertia = v
        .inertia
        .ok_or_else(|| missing(cx, "inertia", "an array of 3 numbers", preset))?;
    let arm = v
        .arm
        .ok_or_else(|| missing(cx, "arm", "an array of 2 numbers", preset))?;
    let k = v
        .thrust_coefficient
        .ok_or_else(|| missing(cx, "thrust_coefficient", "a number", preset))?;
    let b = v
        .drag_coefficient
        .ok_or_else(|| missing(cx, "drag_coefficient", "a number", preset))?;
    let Some(raw_motor) = &v.motor else {
        return Err(missing(cx, "motor", "the table [vehicle.motor]", preset));
    };
    let mass = cx.positive("vehicle.mass", mass)?;
    let inertia = cx.each("vehicle.inertia", inertia, Ctx::positive)?;
    let arm = cx.each("vehicle.arm", arm, Ctx::positive)?;
    let k = cx.positive("vehicle.thrust_coefficient", k)?;
    let b = cx.positive("vehicle.drag_coefficient", b)?;
    let (motor, core_motor) = motor::resolve(raw_motor, k, cx)?;
    let rotors = RotorGeometry::new(arm[0], arm[1], k, b).map_err(|e| cx.param("vehicle", e))?;
    let mut core = CoreVehicle::new(mass, Vector3::from(inertia), rotors, core_motor)
        .map_err(|e| cx.param("vehicle", e))?;
    let hover = core.hover_speed(gravity);
    if !(hover.is_finite() && hover > 0.0 && hover <= MAX_MAGNITUDE) {
        return Err(cx.error(
            "vehicle.thrust_coefficient",
            format!(
                "k = {} N/(rad/s)² cannot carry m = {} kg: the hover rotor speed √(m g / 4k) would be {} rad/s, beyond any rotor (at most {} rad/s)",
                short(k),
                short(mass),
                approx(hover),
                short(MAX_MAGNITUDE)
            ),
        ));
    }
    let ratio = core.thrust_to_weight(gravity);
    if !(ratio.is_finite() && ratio > 0.0) {
        let key = if core.motor().thrust_curve().is_some() {
            "vehicle.motor.thrust_curve"
        } else {
            "vehicle.motor.idle_speed"
        };
        return Err(cx.error(
            key,
            format!(
                "the thrust-to-weight ratio (Ω_max / Ω_hover)² = {} is not a finite, positive number (hover speed {} rad/s)",
                approx(ratio),
                approx(hover)
            ),
        ));
    }
    let battery = match &v.battery {
        None => None,
        Some(raw) => {
            let (resolved, pack) = battery::resolve(raw, cx)?;
            core = core.with_battery(pack);
            Some(resolved)
        }
    };
    let vehicle = Vehicle {
        preset: v.preset.clone(),
        mass,
        inertia,
        arm,
        thrust_coefficient: k,
        drag_coefficient: b,
        motor,
        battery,
    };
    Ok((vehicle, core))
}
