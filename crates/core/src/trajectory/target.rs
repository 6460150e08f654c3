//! A [`Reference`] as the cascade reads it over any scalar: the stage it
//! enters at as masks, every stage's values as fields (those of the other
//! stages unused), so that the lanes of a block may each fly their own kind.

use nalgebra::{UnitQuaternion, Vector3};

use super::{PathPoint, Reference};
use crate::math::lanes::lanes_fields;
use crate::math::real::Real;

/// A reference per lane (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Target<T: Real> {
    /// [`Reference::Path`].
    pub path: T::Mask,
    /// [`Reference::Velocity`].
    pub velocity_only: T::Mask,
    /// [`Reference::Attitude`].
    pub attitude: T::Mask,
    /// [`Reference::Rates`].
    pub rates: T::Mask,
    /// `r_d`, `ṙ_d`, `r̈_d` (m, m/s, m/s², inertial), `ψ_d` (rad): paths and
    /// velocities (`r_d` unused for these).
    pub point: PathPoint<T>,
    /// `q_d` (attitudes), `ω_d` (rad/s, body: attitudes and rates), thrust
    /// over weight (both).
    pub attitude_d: UnitQuaternion<T>,
    pub rates_d: Vector3<T>,
    pub thrust_to_weight: T,
}

lanes_fields!(Target {
    path,
    velocity_only,
    attitude,
    rates,
    point,
    attitude_d,
    rates_d,
    thrust_to_weight
});

impl From<&Reference> for Target<f64> {
    #[inline]
    fn from(r: &Reference) -> Self {
        let mut t = Self {
            path: false,
            velocity_only: false,
            attitude: false,
            rates: false,
            point: PathPoint::hold(Vector3::zeros(), 0.0),
            attitude_d: UnitQuaternion::identity(),
            rates_d: Vector3::zeros(),
            thrust_to_weight: 0.0,
        };
        match r {
            Reference::Path(p) => {
                t.path = true;
                t.point = *p;
            }
            Reference::Velocity(v) => {
                t.velocity_only = true;
                t.point.velocity = v.velocity;
                t.point.acceleration = v.acceleration;
                t.point.yaw = v.yaw;
            }
            Reference::Attitude(a) => {
                t.attitude = true;
                t.attitude_d = a.attitude;
                t.rates_d = a.rates_b;
                t.thrust_to_weight = a.thrust_to_weight;
            }
            Reference::Rates(r) => {
                t.rates = true;
                t.rates_d = r.rates_b;
                t.thrust_to_weight = r.thrust_to_weight;
            }
        }
        t
    }
}
