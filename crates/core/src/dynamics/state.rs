//! The vehicle's state and its time derivative, with frame-named fields,
//! over any [`Real`]: `State` (`f64`) is one vehicle, `State<V>` the
//! vehicles of a batch block side by side.

use core::ops::{Add, Mul};

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

use super::integrator::OdeState;
use crate::math::lanes::lanes_fields;
use crate::math::real::{PerLane, Real, select_fields};
use crate::math::vector::normalize;

/// Everything the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<T: Real = f64> {
    /// `r`: centre of mass in the inertial frame, m.
    pub position_i: Vector3<T>,
    /// `v = ṙ`: velocity in the inertial frame, m/s.
    pub velocity_i: Vector3<T>,
    /// `q`: attitude, rotates body vectors into the inertial frame.
    pub attitude_ib: UnitQuaternion<T>,
    /// `ω`: angular velocity of the body, in the body frame, rad/s.
    pub rates_b: Vector3<T>,
    /// `Ω1..Ω4`: rotor speeds, rad/s (magnitudes; the spin sense is fixed by
    /// the rotor numbering).
    pub rotor_speeds: Vector4<T>,
}

select_fields!(State {
    position_i,
    velocity_i,
    attitude_ib,
    rates_b,
    rotor_speeds
});
lanes_fields!(State {
    position_i,
    velocity_i,
    attitude_ib,
    rates_b,
    rotor_speeds
});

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
        self.finite()
    }
}

impl<T: Real> State<T> {
    /// Whether every component is finite, per lane.
    #[must_use]
    #[inline(always)]
    #[allow(clippy::eq_op)]
    pub fn finite(&self) -> T::Mask {
        // `x − x` is 0 for a finite `x` and NaN otherwise; so is their sum.
        let mut probe = T::splat(0.0);
        let q = &self.attitude_ib.as_ref().coords;
        for i in 0..3 {
            probe += (self.position_i[i] - self.position_i[i])
                + (self.velocity_i[i] - self.velocity_i[i])
                + (self.rates_b[i] - self.rates_b[i]);
        }
        for i in 0..4 {
            probe += (q[i] - q[i]) + (self.rotor_speeds[i] - self.rotor_speeds[i]);
        }
        probe.equals(T::splat(0.0))
    }
}

impl<T: Real> PerLane<T> for State<T> {
    type One = State;
    #[inline(always)]
    fn pick(&self, i: usize) -> State {
        State {
            position_i: self.position_i.pick(i),
            velocity_i: self.velocity_i.pick(i),
            attitude_ib: self.attitude_ib.pick(i),
            rates_b: self.rates_b.pick(i),
            rotor_speeds: self.rotor_speeds.pick(i),
        }
    }
    #[inline(always)]
    fn place(&mut self, i: usize, v: &State) {
        self.position_i.place(i, &v.position_i);
        self.velocity_i.place(i, &v.velocity_i);
        self.attitude_ib.place(i, &v.attitude_ib);
        self.rates_b.place(i, &v.rates_b);
        self.rotor_speeds.place(i, &v.rotor_speeds);
    }
}

/// The time derivative of [`State`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDot<T: Real = f64> {
    /// `ṙ`, m/s.
    pub velocity_i: Vector3<T>,
    /// `r̈`, m/s².
    pub acceleration_i: Vector3<T>,
    /// `q̇ = ½ q ⊗ (0, ω)`, 1/s.
    pub attitude_dot: Quaternion<T>,
    /// `ω̇`, rad/s², body frame.
    pub angular_acceleration_b: Vector3<T>,
    /// `Ω̇`, rad/s².
    pub rotor_accelerations: Vector4<T>,
}

impl<T: Real> Add for StateDot<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            velocity_i: self.velocity_i + o.velocity_i,
            acceleration_i: self.acceleration_i + o.acceleration_i,
            attitude_dot: Quaternion::from(self.attitude_dot.coords + o.attitude_dot.coords),
            angular_acceleration_b: self.angular_acceleration_b + o.angular_acceleration_b,
            rotor_accelerations: self.rotor_accelerations + o.rotor_accelerations,
        }
    }
}

impl<T: Real> Mul<f64> for StateDot<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, h: f64) -> Self {
        let h = T::splat(h);
        Self {
            velocity_i: self.velocity_i * h,
            acceleration_i: self.acceleration_i * h,
            attitude_dot: Quaternion::from(self.attitude_dot.coords * h),
            angular_acceleration_b: self.angular_acceleration_b * h,
            rotor_accelerations: self.rotor_accelerations * h,
        }
    }
}

impl<T: Real> OdeState for State<T> {
    type Derivative = StateDot<T>;

    /// `x + h ẋ`. Within an RK4 step (the stages) the attitude is then off
    /// unit by `O((h|ω|)²)`, as in the classical method on `q̇ = ½ q ⊗ (0, ω)`:
    /// [`projected`](OdeState::projected) renormalises it once the step is
    /// taken.
    #[inline(always)]
    fn advanced(&self, d: &StateDot<T>, h: f64) -> Self {
        let k = T::splat(h);
        let q = self.attitude_ib.as_ref().coords + d.attitude_dot.coords * k;
        Self {
            position_i: self.position_i + d.velocity_i * k,
            velocity_i: self.velocity_i + d.acceleration_i * k,
            attitude_ib: UnitQuaternion::new_unchecked(Quaternion::from(q)),
            rates_b: self.rates_b + d.angular_acceleration_b * k,
            rotor_speeds: self.rotor_speeds + d.rotor_accelerations * k,
        }
    }

    /// The attitude renormalised: "the quaternion renormalised after every
    /// step" (`docs/conventions.md`).
    #[inline(always)]
    fn projected(mut self) -> Self {
        self.attitude_ib = normalize(self.attitude_ib.as_ref());
        self
    }
}
