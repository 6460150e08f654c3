//! The plant's parameters as the derivative reads them: derived once from a
//! vehicle and its world, for one vehicle (`f64`) or a block of lanes.

use nalgebra::Vector3;

use crate::environment::Environment;
use crate::math::lanes::lanes_fields;
use crate::math::{Mask, Real};
use crate::vehicle::Vehicle;

/// Everything eqs. (3)–(6) and the aerodynamic loads read, derived from a
/// [`Vehicle`] and the gravity of an [`Environment`] (products such as
/// `k·ly` formed once, here, for `f64` and lanes alike).
///
/// ```
/// # use quatcopter_core::dynamics::{Plant, State};
/// # use quatcopter_core::environment::Environment;
/// # use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
/// # use nalgebra::{Vector3, Vector4};
/// let vehicle = Vehicle::new(1.0, Vector3::new(0.02, 0.02, 0.03),
///     RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap(),
///     Motor::from_time_constant(1000.0, 0.05).unwrap()).unwrap();
/// let earth = Environment::default();
/// let plant = Plant::new(&vehicle, &earth);
/// // At the hover speed, with the voltage that holds it, nothing moves.
/// let hover = vehicle.hover_speed(earth.gravity());
/// let state = State::at_rest(Vector3::new(0.0, 0.0, 2.0), hover);
/// let d = plant.derivative(&state, &Vector4::repeat(hover / 1000.0), None);
/// assert!(d.acceleration_i.norm() < 1e-12 && d.rotor_accelerations.norm() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<T: Real = f64> {
    /// `m`, kg, and `1/m`.
    pub(crate) mass: T,
    pub(crate) inverse_mass: T,
    /// `g`, m/s².
    pub(crate) gravity: T,
    /// Diagonal of `I`, kg·m².
    pub(crate) inertia: Vector3<T>,
    /// Diagonal of `I⁻¹`.
    pub(crate) inverse_inertia: Vector3<T>,
    /// `k`, N/(rad/s)².
    pub(crate) k: T,
    /// `k·ly`, `k·lx`.
    pub(crate) k_ly: T,
    pub(crate) k_lx: T,
    /// `b`, N·m/(rad/s)².
    pub(crate) b: T,
    /// `lx`, `ly`, m (the rotor hubs, for the rotor drag).
    pub(crate) lx: T,
    pub(crate) ly: T,
    /// The motors ([`crate::vehicle::MotorLaw`]): `Ω_idle`, rad/s, of eq.
    /// (6); the lanes whose motor is a thrust curve instead, and its
    /// `s = a/k`, (rad/s)²; `1/τ` rising and falling, 1/s (`1/t_c` both for
    /// eq. 6).
    pub(crate) idle: T,
    pub(crate) curve: T::Mask,
    pub(crate) squares: Vector3<T>,
    pub(crate) inverse_rise: T,
    pub(crate) inverse_fall: T,
    /// Whether the vehicle has aerodynamic loads, and their coefficients
    /// ([`crate::vehicle::Aero`]); each optional term with its own mask.
    pub(crate) aero: T::Mask,
    pub(crate) body_drag_linear: Vector3<T>,
    pub(crate) body_drag_quadratic: Vector3<T>,
    pub(crate) rotor_drag_on: T::Mask,
    pub(crate) rotor_drag: T,
    pub(crate) rotor_drag_axial: T,
    pub(crate) gyroscopic_on: T::Mask,
    pub(crate) gyroscopic_inertia: T,
    pub(crate) reaction_on: T::Mask,
    pub(crate) reaction_inertia: T,
}

lanes_fields!(Plant {
    mass,
    inverse_mass,
    gravity,
    inertia,
    inverse_inertia,
    k,
    k_ly,
    k_lx,
    b,
    lx,
    ly,
    idle,
    curve,
    squares,
    inverse_rise,
    inverse_fall,
    aero,
    body_drag_linear,
    body_drag_quadratic,
    rotor_drag_on,
    rotor_drag,
    rotor_drag_axial,
    gyroscopic_on,
    gyroscopic_inertia,
    reaction_on,
    reaction_inertia,
});

impl Plant {
    /// The plant of `vehicle` under the gravity of `environment`.
    #[must_use]
    pub fn new(vehicle: &Vehicle, environment: &Environment) -> Self {
        let r = vehicle.rotors();
        let k = r.thrust_coefficient();
        let motor = vehicle.motor();
        let aero = vehicle.aero();
        let a = aero.copied().unwrap_or(crate::vehicle::Aero {
            body_drag_linear: Vector3::zeros(),
            body_drag_quadratic: Vector3::zeros(),
            rotor_drag: 0.0,
            rotor_drag_axial: 0.0,
            gyroscopic_inertia: None,
            reaction_inertia: None,
        });
        Self {
            mass: vehicle.mass(),
            inverse_mass: 1.0 / vehicle.mass(),
            gravity: environment.gravity(),
            inertia: *vehicle.inertia(),
            inverse_inertia: *vehicle.inverse_inertia(),
            k,
            k_ly: k * r.ly(),
            k_lx: k * r.lx(),
            b: r.drag_coefficient(),
            lx: r.lx(),
            ly: r.ly(),
            idle: motor.idle_speed(),
            curve: motor.thrust_curve().is_some(),
            squares: motor
                .thrust_curve()
                .map_or_else(Vector3::zeros, |c| Vector3::from(c.squares())),
            inverse_rise: 1.0 / motor.rise_time_constant(),
            inverse_fall: 1.0 / motor.fall_time_constant(),
            aero: aero.is_some(),
            body_drag_linear: a.body_drag_linear,
            body_drag_quadratic: a.body_drag_quadratic,
            rotor_drag_on: a.rotor_drag > 0.0 || a.rotor_drag_axial > 0.0,
            rotor_drag: a.rotor_drag,
            rotor_drag_axial: a.rotor_drag_axial,
            gyroscopic_on: a.gyroscopic_inertia.is_some(),
            gyroscopic_inertia: a.gyroscopic_inertia.unwrap_or(0.0),
            reaction_on: a.reaction_inertia.is_some(),
            reaction_inertia: a.reaction_inertia.unwrap_or(0.0),
        }
    }
}

impl<T: Real> Plant<T> {
    /// `m`, kg.
    #[must_use]
    pub fn mass(&self) -> T {
        self.mass
    }

    /// `g`, m/s².
    #[must_use]
    pub fn gravity(&self) -> T {
        self.gravity
    }

    /// `b`, N·m/(rad/s)².
    #[must_use]
    pub(crate) fn drag_coefficient(&self) -> T {
        self.b
    }

    /// Whether some lane has aerodynamic loads.
    #[must_use]
    pub(crate) fn any_aero(&self) -> bool {
        self.aero.any()
    }
}
