//! `[vehicle]`: the rigid body and the rotors of the paper's eqs. (3)–(5),
//! with its motor (`[vehicle.motor]`, eq. 6).

mod motor;

pub use motor::{Motor, MotorForm, RawMotor};

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::vehicle::{RotorGeometry, Vehicle as CoreVehicle};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::{approx, short};
use crate::read::MAX_MAGNITUDE;

/// `[vehicle]` as the file gives it (every key required).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// `m`, kg.
    pub mass: f64,
    /// Diagonal of `I`, kg·m².
    pub inertia: [f64; 3],
    /// `[lx, ly]`, m.
    pub arm: [f64; 2],
    /// `k`, N/(rad/s)².
    pub thrust_coefficient: f64,
    /// `b`, N·m/(rad/s)².
    pub drag_coefficient: f64,
    /// `[vehicle.motor]`.
    pub motor: RawMotor,
}

/// `[vehicle]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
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
}

/// The vehicle, resolved and built (without `[aero]`), and checked to hover
/// in `gravity` [m/s²] with finite rotor speeds: the hover speed
/// `√(m g / 4k)` and the thrust-to-weight ratio `(Ω_max / Ω_hover)²` must be
/// finite and positive.
pub(crate) fn resolve(
    v: &RawVehicle,
    gravity: f64,
    cx: &Ctx<'_>,
) -> Result<(Vehicle, CoreVehicle), ScenarioError> {
    let mass = cx.positive("vehicle.mass", v.mass)?;
    let inertia = cx.each("vehicle.inertia", v.inertia, Ctx::positive)?;
    let arm = cx.each("vehicle.arm", v.arm, Ctx::positive)?;
    let k = cx.positive("vehicle.thrust_coefficient", v.thrust_coefficient)?;
    let b = cx.positive("vehicle.drag_coefficient", v.drag_coefficient)?;
    let (motor, core_motor) = motor::resolve(&v.motor, cx)?;
    let rotors = RotorGeometry::new(arm[0], arm[1], k, b).map_err(|e| cx.param("vehicle", e))?;
    let core = CoreVehicle::new(mass, Vector3::from(inertia), rotors, core_motor)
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
    let ratio = (core.motor().max_speed() / hover).powi(2);
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(cx.error(
            "vehicle.motor.idle_speed",
            format!(
                "the thrust-to-weight ratio (Ω_max / Ω_hover)² = {} is not a finite, positive number (hover speed {} rad/s)",
                approx(ratio),
                approx(hover)
            ),
        ));
    }
    let vehicle = Vehicle {
        mass,
        inertia,
        arm,
        thrust_coefficient: k,
        drag_coefficient: b,
        motor,
    };
    Ok((vehicle, core))
}
