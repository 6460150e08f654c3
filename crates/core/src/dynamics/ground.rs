//! The ground plane `z = 0` as a contact constraint (not a spring).
//!
//! After each RK4 step the state is projected onto the admissible set, an
//! inelastic velocity-level contact (the time-stepping scheme of
//! Stewart–Trinkle and Anitescu, reduced to one plane): when the step would
//! end below the plane (`z < 0`) the vehicle is in contact:
//!
//! - the normal impulse (per unit mass) `p_n = max(0, −v_z)` cancels the
//!   downward velocity, `z = 0`, `v_z = max(v_z, 0)`;
//! - Coulomb friction bounds the tangential impulse by `μ p_n`: a horizontal
//!   velocity below it is cancelled (sticking; the vehicle keeps the
//!   horizontal position it had on the ground), a larger one is reduced by
//!   `μ p_n` (sliding);
//! - while pressed (`p_n > 0`) the legs hold the body: the rates are zeroed
//!   and the attitude is levelled, keeping the heading (as RotorPy's
//!   `_handle_vehicle_on_ground` does).
//!
//! A vehicle at rest on the ground whose thrust is below its weight thus
//! stays exactly where it is (no sinking, no jitter); once its thrust exceeds
//! the weight the step ends above the plane and it lifts off. Crossing the
//! plane from above is a touchdown: its speed is the velocity interpolated
//! to the crossing. A touchdown faster than `crash_speed`, or contact with a
//! tilt above `crash_tilt`, is a crash.

use nalgebra::{UnitQuaternion, Vector3};

use super::State;
use crate::environment::Ground;
use crate::math::quaternion::body_z_up_component;

/// What happened at the plane over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Speed at the crossing, m/s, when the step crossed the plane from above.
    pub touchdown_speed: Option<f64>,
    /// Tilt of the body z axis from vertical at contact, rad.
    pub tilt: f64,
}

/// The contact law of the plane (see the module docs).
pub trait Contacts {
    /// Whether a contact is a crash.
    fn crashed(&self, contact: &Contact) -> bool;
    /// Projects the state `after` one step from `before` onto `z ≥ 0`; the
    /// contact, or `None` when the vehicle is airborne.
    fn constrain(&self, before: &State, after: &mut State) -> Option<Contact>;
}

impl Contacts for Ground {
    fn crashed(&self, contact: &Contact) -> bool {
        contact.tilt > self.crash_tilt()
            || contact
                .touchdown_speed
                .is_some_and(|s| s > self.crash_speed())
    }

    fn constrain(&self, before: &State, after: &mut State) -> Option<Contact> {
        if after.position_i.z > 0.0 {
            return None;
        }
        let touchdown_speed = (before.position_i.z > 0.0).then(|| {
            let s = before.position_i.z / (before.position_i.z - after.position_i.z);
            (before.velocity_i + (after.velocity_i - before.velocity_i) * s).norm()
        });
        let tilt = body_z_up_component(&after.attitude_ib)
            .clamp(-1.0, 1.0)
            .acos();
        let impulse = (-after.velocity_i.z).max(0.0);
        after.position_i.z = 0.0;
        after.velocity_i.z = after.velocity_i.z.max(0.0);
        if impulse > 0.0 {
            let tangential = Vector3::new(after.velocity_i.x, after.velocity_i.y, 0.0);
            let speed = tangential.norm();
            let limit = self.friction() * impulse;
            if speed <= limit {
                after.velocity_i.x = 0.0;
                after.velocity_i.y = 0.0;
                if before.position_i.z <= 0.0 {
                    after.position_i.x = before.position_i.x;
                    after.position_i.y = before.position_i.y;
                }
            } else {
                let kept = 1.0 - limit / speed;
                after.velocity_i.x *= kept;
                after.velocity_i.y *= kept;
            }
            after.rates_b = Vector3::zeros();
            if tilt > 0.0 && tilt < core::f64::consts::FRAC_PI_2 {
                let z_i = after.attitude_ib * Vector3::z();
                if let Some(level) = UnitQuaternion::rotation_between(&z_i, &Vector3::z()) {
                    after.attitude_ib = level * after.attitude_ib;
                }
            }
        }
        Some(Contact {
            touchdown_speed,
            tilt,
        })
    }
}
