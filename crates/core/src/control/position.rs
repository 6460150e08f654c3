//! Trajectory control, the paper's eq. (9).

use nalgebra::Vector3;

use super::Gains;
use crate::math::real::{Real, select};
use crate::trajectory::{PathPoint, VelocityPoint};

/// Eq. (9): the commanded acceleration `a = −K_pt (r − r_d) − K_vt (ṙ − ṙ_d)`,
/// plus `r̈_d` when `feedforward` is set (not in the paper), m/s², inertial.
///
/// ```
/// # use quatcopter_core::control::{Gains, acceleration_command};
/// # use quatcopter_core::trajectory::PathPoint;
/// # use nalgebra::Vector3;
/// let reference = PathPoint::hold(Vector3::new(1.0, 0.0, 2.0), 0.0);
/// let a = acceleration_command(&Gains::uniform(0.2, 0.75), &Vector3::new(0.0, 0.0, 2.0),
///                              &Vector3::zeros(), &reference, false);
/// assert!((a - Vector3::new(0.2, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[must_use]
#[inline(always)]
pub fn acceleration_command<T: Real>(
    gains: &Gains<T>,
    position_i: &Vector3<T>,
    velocity_i: &Vector3<T>,
    reference: &PathPoint<T>,
    feedforward: T::Mask,
) -> Vector3<T> {
    let a = -gains.kp.component_mul(&(position_i - reference.position))
        - gains.kv.component_mul(&(velocity_i - reference.velocity));
    select(feedforward, a + reference.acceleration, a)
}

/// Eq. (9) with its velocity term only, for a [`VelocityPoint`]:
/// `a = −K_vt (ṙ − ṙ_d)`, plus `r̈_d` when `feedforward` is set, m/s²,
/// inertial.
///
/// ```
/// # use quatcopter_core::control::{Gains, velocity_command};
/// # use quatcopter_core::trajectory::VelocityPoint;
/// # use nalgebra::Vector3;
/// let reference = VelocityPoint { velocity: Vector3::new(1.0, 0.0, 0.0),
///                                 acceleration: Vector3::zeros(), yaw: 0.0 };
/// let a = velocity_command(&Gains::uniform(0.2, 0.75), &Vector3::zeros(), &reference, false);
/// assert!((a - Vector3::new(0.75, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[must_use]
#[inline(always)]
pub fn velocity_command<T: Real>(
    gains: &Gains<T>,
    velocity_i: &Vector3<T>,
    reference: &VelocityPoint<T>,
    feedforward: T::Mask,
) -> Vector3<T> {
    let a = -gains.kv.component_mul(&(velocity_i - reference.velocity));
    select(feedforward, a + reference.acceleration, a)
}
