//! The vehicle's state and its time derivative, with frame-named fields.

use core::ops::{Add, Mul};

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

use super::integrator::OdeState;

/// Everything the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// `r`: centre of mass in the inertial frame, m.
    pub position_i: Vector3<f64>,
    /// `v = ṙ`: velocity in the inertial frame, m/s.
    pub velocity_i: Vector3<f64>,
    /// `q`: attitude, rotates body vectors into the inertial frame.
    pub attitude_ib: UnitQuaternion<f64>,
    /// `ω`: angular velocity of the body, in the body frame, rad/s.
    pub rates_b: Vector3<f64>,
    /// `Ω1..Ω4`: rotor speeds, rad/s (magnitudes; the spin sense is fixed by
    /// the rotor numbering).
    pub rotor_speeds: Vector4<f64>,
}

impl State {
    /// At rest at `position_i`, level, rotors at `rotor_speed`.
    #[must_use]
    pub fn at_rest(position_i: Vector3<f64>, rotor_speed: f64) -> Self {
        Self {
            position_i,
            velocity_i: Vector3::zeros(),
            attitude_ib: UnitQuaternion::identity(),
            rates_b: Vector3::zeros(),
            rotor_speeds: Vector4::repeat(rotor_speed),
        }
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.position_i.iter().all(|v| v.is_finite())
            && self.velocity_i.iter().all(|v| v.is_finite())
            && self.attitude_ib.coords.iter().all(|v| v.is_finite())
            && self.rates_b.iter().all(|v| v.is_finite())
            && self.rotor_speeds.iter().all(|v| v.is_finite())
    }
}

/// The time derivative of [`State`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDot {
    /// `ṙ`, m/s.
    pub velocity_i: Vector3<f64>,
    /// `r̈`, m/s².
    pub acceleration_i: Vector3<f64>,
    /// `q̇ = ½ q ⊗ (0, ω)`, 1/s.
    pub attitude_dot: Quaternion<f64>,
    /// `ω̇`, rad/s², body frame.
    pub angular_acceleration_b: Vector3<f64>,
    /// `Ω̇`, rad/s².
    pub rotor_accelerations: Vector4<f64>,
}

impl Add for StateDot {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            velocity_i: self.velocity_i + o.velocity_i,
            acceleration_i: self.acceleration_i + o.acceleration_i,
            attitude_dot: self.attitude_dot + o.attitude_dot,
            angular_acceleration_b: self.angular_acceleration_b + o.angular_acceleration_b,
            rotor_accelerations: self.rotor_accelerations + o.rotor_accelerations,
        }
    }
}

impl Mul<f64> for StateDot {
    type Output = Self;
    #[inline]
    fn mul(self, h: f64) -> Self {
        Self {
            velocity_i: self.velocity_i * h,
            acceleration_i: self.acceleration_i * h,
            attitude_dot: self.attitude_dot * h,
            angular_acceleration_b: self.angular_acceleration_b * h,
            rotor_accelerations: self.rotor_accelerations * h,
        }
    }
}

impl OdeState for State {
    type Derivative = StateDot;

    /// `x + h ẋ`, with the quaternion renormalised (the derivative is always
    /// evaluated at a unit attitude).
    #[inline]
    fn advanced(&self, d: &StateDot, h: f64) -> Self {
        Self {
            position_i: self.position_i + d.velocity_i * h,
            velocity_i: self.velocity_i + d.acceleration_i * h,
            attitude_ib: UnitQuaternion::new_normalize(
                self.attitude_ib.into_inner() + d.attitude_dot * h,
            ),
            rates_b: self.rates_b + d.angular_acceleration_b * h,
            rotor_speeds: self.rotor_speeds + d.rotor_accelerations * h,
        }
    }
}
