//! The ground plane `z = 0` and its limits (the data; the contact law is
//! [`crate::dynamics`]'s).

use crate::math::Real;
use crate::math::lanes::lanes_fields;
use crate::params::{ParamError, non_negative, positive};

/// The ground plane and its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground<T: Real = f64> {
    pub(crate) friction: T,
    pub(crate) crash_speed: T,
    pub(crate) crash_tilt: T,
}

lanes_fields!(Ground {
    friction,
    crash_speed,
    crash_tilt
});

impl Default for Ground {
    fn default() -> Self {
        Self {
            friction: Self::DEFAULT_FRICTION,
            crash_speed: Self::DEFAULT_CRASH_SPEED,
            crash_tilt: Self::DEFAULT_CRASH_TILT,
        }
    }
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
}
