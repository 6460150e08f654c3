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
use crate::math::quaternion::body_z_up_component;

use crate::vehicle::{ParamError, non_negative, positive};

/// The ground plane and its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    friction: f64,
    crash_speed: f64,
    crash_tilt: f64,
}

impl Default for Ground {
    fn default() -> Self {
        Self {
            friction: Self::DEFAULT_FRICTION,
            crash_speed: Self::DEFAULT_CRASH_SPEED,
            crash_tilt: Self::DEFAULT_CRASH_TILT,
        }
    }
}

/// What happened at the plane over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Speed at the crossing, m/s, when the step crossed the plane from above.
    pub touchdown_speed: Option<f64>,
    /// Tilt of the body z axis from vertical at contact, rad.
    pub tilt: f64,
}

impl Ground {
    /// Coulomb friction coefficient `μ` of rubber feet on a hard floor
    /// (0.5–0.8 is typical; 0.6 chosen).
    pub const DEFAULT_FRICTION: f64 = 0.6;
    /// Touchdown speed above which a landing is a crash, m/s: 3 m/s, a free
    /// drop from 0.46 m, about what small multirotor landing gear takes
    /// (a judgment, no standard gives it; PX4's default landing speed,
    /// `MPC_LAND_SPEED`, is 0.7 m/s).
    pub const DEFAULT_CRASH_SPEED: f64 = 3.0;
    /// Tilt at contact above which the vehicle has tipped over or struck a
    /// propeller, rad (30°).
    pub const DEFAULT_CRASH_TILT: f64 = core::f64::consts::FRAC_PI_6;

    /// A ground with friction `μ` (≥ 0), crash speed [m/s, > 0] and crash
    /// tilt [rad, in (0, π]].
    ///
    /// # Errors
    /// `friction`, `crash_speed` or `crash_tilt` out of range.
    pub fn new(friction: f64, crash_speed: f64, crash_tilt: f64) -> Result<Self, ParamError> {
        non_negative("friction", friction)?;
        positive("crash_speed", crash_speed)?;
        positive("crash_tilt", crash_tilt)?;
        if crash_tilt > core::f64::consts::PI {
            return Err(ParamError::new(
                "crash_tilt",
                format!("must be at most pi rad, got {crash_tilt}"),
            ));
        }
        Ok(Self {
            friction,
            crash_speed,
            crash_tilt,
        })
    }

    /// `μ`.
    #[must_use]
    pub fn friction(&self) -> f64 {
        self.friction
    }
    /// m/s.
    #[must_use]
    pub fn crash_speed(&self) -> f64 {
        self.crash_speed
    }
    /// rad.
    #[must_use]
    pub fn crash_tilt(&self) -> f64 {
        self.crash_tilt
    }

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
            let limit = self.friction * impulse;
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
