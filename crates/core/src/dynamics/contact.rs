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
//!
//! The plane's parameters are world data ([`Ground`]); this is its law, over
//! any [`Real`] (each lane its own contact).

use nalgebra::Vector3;

use super::State;
use crate::environment::Ground;
use crate::math::real::{Mask, Real, select};
use crate::math::trig::acos;
use crate::math::vector::{norm, normalize, qmul, quaternion, up_component};

/// What happened at the plane over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Speed at the crossing, m/s, when the step crossed the plane from above.
    pub touchdown_speed: Option<f64>,
    /// Tilt of the body z axis from vertical at contact, rad.
    pub tilt: f64,
}

/// The contact of each lane over one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch<T: Real> {
    /// The lanes whose step ended on or below the plane.
    pub contact: T::Mask,
    /// Those of them that crossed it from above, and at what speed (m/s).
    pub touchdown: T::Mask,
    pub touchdown_speed: T,
    /// Tilt at contact, rad.
    pub tilt: T,
    /// The contacts that are crashes.
    pub crashed: T::Mask,
}

impl Ground {
    /// Whether a contact is a crash.
    #[must_use]
    pub fn crashed(&self, contact: &Contact) -> bool {
        contact.tilt > self.crash_tilt
            || contact
                .touchdown_speed
                .is_some_and(|s| s > self.crash_speed)
    }

    /// Projects the state `after` one step from `before` onto `z ≥ 0`; the
    /// contact, or `None` when the vehicle is airborne.
    pub fn constrain(&self, before: &State, after: &mut State) -> Option<Contact> {
        let t = self.touch(true, before, after);
        t.contact.then(|| Contact {
            touchdown_speed: t.touchdown.then_some(t.touchdown_speed),
            tilt: t.tilt,
        })
    }
}

impl<T: Real> Ground<T> {
    /// The contact law (see the module docs) in the lanes `lanes`; the
    /// others' `after` is left as it is.
    #[inline(always)]
    pub(crate) fn touch(
        &self,
        lanes: T::Mask,
        before: &State<T>,
        after: &mut State<T>,
    ) -> Touch<T> {
        let c = T::splat;
        let zero = c(0.0);
        let contact = lanes & !after.position_i.z.gt(zero);
        let mut touch = Touch {
            contact,
            touchdown: T::Mask::splat(false),
            touchdown_speed: zero,
            tilt: zero,
            crashed: T::Mask::splat(false),
        };
        if !contact.any() {
            return touch;
        }
        let (zb, za) = (before.position_i.z, after.position_i.z);
        let touchdown = contact & zb.gt(zero);
        let s = zb / (zb - za);
        let crossing = before.velocity_i + (after.velocity_i - before.velocity_i) * s;
        let speed = norm(&crossing);
        let tilt = acos(up_component(&after.attitude_ib).clamp(c(-1.0), c(1.0)));
        let vz = after.velocity_i.z;
        let impulse = (-vz).max(zero);
        let mut next = *after;
        next.position_i.z = zero;
        next.velocity_i.z = vz.max(zero);
        let pressed = contact & impulse.gt(zero);
        if pressed.any() {
            let (vx, vy) = (next.velocity_i.x, next.velocity_i.y);
            let tangential = (vx * vx + vy * vy).sqrt();
            let limit = self.friction * impulse;
            let stick = pressed & tangential.le(limit);
            let slide = pressed & !stick;
            let kept = c(1.0) - limit / tangential;
            next.velocity_i.x = T::select(stick, zero, T::select(slide, vx * kept, vx));
            next.velocity_i.y = T::select(stick, zero, T::select(slide, vy * kept, vy));
            // Sticking from rest keeps the horizontal position it had.
            let rest = stick & !zb.gt(zero);
            next.position_i.x = T::select(rest, before.position_i.x, next.position_i.x);
            next.position_i.y = T::select(rest, before.position_i.y, next.position_i.y);
            next.rates_b = select(pressed, Vector3::new(zero, zero, zero), next.rates_b);
            // Levelled, heading kept: the shortest rotation taking the body z
            // axis z_i to the vertical, (1 + z_i·e_z, z_i × e_z) normalised.
            let level = pressed & tilt.gt(zero) & tilt.lt(c(core::f64::consts::FRAC_PI_2));
            if level.any() {
                let (w, x, y, z) = crate::math::vector::parts(next.attitude_ib.as_ref());
                let two = c(2.0);
                let zi = Vector3::new(
                    two * (x * z + w * y),
                    two * (y * z - w * x),
                    up_component(&next.attitude_ib),
                );
                let shortest = normalize(&quaternion(c(1.0) + zi.z, zi.y, -zi.x, zero));
                let levelled = nalgebra::UnitQuaternion::new_unchecked(qmul(
                    shortest.as_ref(),
                    next.attitude_ib.as_ref(),
                ));
                next.attitude_ib = select(level, levelled, next.attitude_ib);
            }
        }
        *after = select(contact, next, *after);
        touch.touchdown = touchdown;
        touch.touchdown_speed = speed;
        touch.tilt = tilt;
        touch.crashed =
            contact & (tilt.gt(self.crash_tilt) | (touchdown & speed.gt(self.crash_speed)));
        touch
    }
}
