//! Vehicle parameters: rigid body, rotors, motors and battery, validated once.
//!
//! Values are checked when built ([`Vehicle::new`], [`Motor::from_time_constant`],
//! [`Motor::from_passport`], [`Motor::from_thrust_curve`], [`Battery::new`]);
//! a [`ParamError`] names the offending field. Derived quantities (inverse
//! inertia, hover speed) are computed here, once.

mod aero;
mod battery;
mod motor;
mod rotors;

pub use aero::Aero;
pub use battery::{Battery, BatterySpec, BatteryState, LIPO_CELL_CURVE, LIPO_NOMINAL_VOLTAGE};
pub use motor::{Motor, MotorLaw, ThrustCurve};
pub(crate) use motor::{curve_command, curve_speed};
pub use rotors::{RotorGeometry, Wrench, rotor_squares, rotor_wrench};

/// Also reachable here, where it was first defined: see [`crate::params`].
pub use crate::params::ParamError;
use crate::params::positive;

use nalgebra::Vector3;

/// A quad-X vehicle: rigid body, four rotors, four identical motors, and a
/// battery when it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    mass: f64,
    inertia: Vector3<f64>,
    inverse_inertia: Vector3<f64>,
    rotors: RotorGeometry,
    motor: Motor,
    aero: Option<Aero>,
    battery: Option<Battery>,
}

impl Vehicle {
    /// Builds a vehicle from its mass `m` (kg), the diagonal of its inertia
    /// matrix `I` in the body frame [kg·m²], its rotors and its motors.
    ///
    /// # Errors
    /// A [`ParamError`] naming `mass` or `inertia` when one is not finite and
    /// positive, or when the principal moments break the triangle inequality
    /// (`Ixx + Iyy ≥ Izz` and permutations: no rigid body has them).
    pub fn new(
        mass: f64,
        inertia: Vector3<f64>,
        rotors: RotorGeometry,
        motor: Motor,
    ) -> Result<Self, ParamError> {
        positive("mass", mass)?;
        for i in 0..3 {
            positive("inertia", inertia[i])?;
        }
        let (a, b, c) = (inertia.x, inertia.y, inertia.z);
        // A small slack: flat vehicles sit on the boundary (Izz = Ixx + Iyy).
        let slack = 1e-9 * (a + b + c);
        if a + b + slack < c || b + c + slack < a || a + c + slack < b {
            return Err(ParamError::new(
                "inertia",
                format!(
                    "principal moments [{a}, {b}, {c}] break the triangle inequality (each must be <= the sum of the other two)"
                ),
            ));
        }
        if let Some(c) = motor.thrust_curve()
            && c.thrust_coefficient().to_bits() != rotors.thrust_coefficient().to_bits()
        {
            return Err(ParamError::new(
                "motor.thrust_curve",
                format!(
                    "was made for a rotor of k = {} N/(rad/s)², these rotors have k = {}",
                    c.thrust_coefficient(),
                    rotors.thrust_coefficient()
                ),
            ));
        }
        Ok(Self {
            mass,
            inertia,
            inverse_inertia: inertia.map(|v| 1.0 / v),
            rotors,
            motor,
            aero: None,
            battery: None,
        })
    }

    /// Fed by `battery` (its voltage sags under load and its motors see it);
    /// without one the motors get their reference voltage throughout.
    #[must_use]
    pub fn with_battery(mut self, battery: Battery) -> Self {
        self.battery = Some(battery);
        self
    }

    /// The battery, when the vehicle has one.
    #[must_use]
    pub fn battery(&self) -> Option<&Battery> {
        self.battery.as_ref()
    }

    /// With aerodynamic loads beyond eq. (3) (body and rotor drag, rotor
    /// inertia); off by default.
    #[must_use]
    pub fn with_aero(mut self, aero: Aero) -> Self {
        self.aero = Some(aero);
        self
    }

    /// The aerodynamic coefficients, when the vehicle has them.
    #[must_use]
    pub fn aero(&self) -> Option<&Aero> {
        self.aero.as_ref()
    }

    /// Mass `m`, kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Diagonal of the body-frame inertia matrix `I`, kg·m².
    #[must_use]
    pub fn inertia(&self) -> &Vector3<f64> {
        &self.inertia
    }

    /// Diagonal of `I⁻¹`, 1/(kg·m²).
    #[must_use]
    pub fn inverse_inertia(&self) -> &Vector3<f64> {
        &self.inverse_inertia
    }

    /// Rotor geometry and aerodynamic coefficients (eq. 3).
    #[must_use]
    pub fn rotors(&self) -> &RotorGeometry {
        &self.rotors
    }

    /// The motor shared by the four rotors (eq. 6, or a thrust curve).
    #[must_use]
    pub fn motor(&self) -> &Motor {
        &self.motor
    }

    /// Rotor speed at which the four rotors together carry the weight,
    /// `√(m g / 4k)`, rad/s.
    #[must_use]
    pub fn hover_speed(&self, gravity: f64) -> f64 {
        (self.mass * gravity / (4.0 * self.rotors.thrust_coefficient())).sqrt()
    }

    /// The command that holds the hover speed in steady state (at the
    /// motor's reference voltage): `Ω_hover / Ω_idle` for eq. (6), the
    /// curve's inverse otherwise.
    #[must_use]
    pub fn hover_command(&self, gravity: f64) -> f64 {
        self.motor.command_for(self.hover_speed(gravity))
    }

    /// The thrust-to-weight ratio `(Ω_max / Ω_hover)²`.
    #[must_use]
    pub fn thrust_to_weight(&self, gravity: f64) -> f64 {
        (self.motor.max_speed() / self.hover_speed(gravity)).powi(2)
    }
}
