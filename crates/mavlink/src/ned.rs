//! The vehicle of a snapshot in MAVLink's frames: positions and velocities
//! in NED, the attitude FRD → NED with its Euler angles (heading from
//! north, clockwise), body rates in FRD. Every conversion is core's
//! ([`quatcopter_core::math::frames`]); this is where the services take
//! them from, so none converts on its own.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quatcopter_core::math::frames::{self, EulerNed};

use crate::world::Snapshot;

/// A snapshot's vehicle, in NED / FRD.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NedState {
    /// m from the local origin, NED.
    pub(crate) position_ned: Vector3<f64>,
    /// m/s, NED.
    pub(crate) velocity_ned: Vector3<f64>,
    /// FRD → NED.
    pub(crate) attitude_ned: UnitQuaternion<f64>,
    /// Roll, pitch, heading of `attitude_ned`, rad.
    pub(crate) euler: EulerNed,
    /// rad/s, FRD.
    pub(crate) rates_frd: Vector3<f64>,
}

/// The vehicle's attitude as the snapshot has it: FLU → ENU.
pub(crate) fn attitude_ib(s: &Snapshot) -> UnitQuaternion<f64> {
    let [w, x, y, z] = s.vehicle.attitude_ib;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
}

impl NedState {
    /// The vehicle of `s`.
    pub(crate) fn of(s: &Snapshot) -> Self {
        let attitude_ned = frames::attitude_to_ned(&attitude_ib(s));
        Self {
            position_ned: frames::enu_to_ned(&Vector3::from(s.vehicle.position_i)),
            velocity_ned: frames::enu_to_ned(&Vector3::from(s.vehicle.velocity_i)),
            attitude_ned,
            euler: frames::euler_ned(&attitude_ned),
            rates_frd: frames::flu_to_frd(&Vector3::from(s.vehicle.rates_b)),
        }
    }

    /// The heading as quatcopter's yaw (from east, counter-clockwise), rad.
    pub(crate) fn yaw(&self) -> f64 {
        frames::yaw_from_heading(self.euler.yaw)
    }
}
