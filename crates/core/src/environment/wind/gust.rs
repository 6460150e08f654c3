//! The discrete "1 − cosine" gust (MIL-F-8785C, sec. 3.7.4).

use core::f64::consts::PI;

use nalgebra::Vector3;

use crate::math::trig::sin_cos;
use crate::params::ParamError;

/// The gust's time profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GustShape {
    /// A full `1 − cos` wave that returns to calm:
    /// `w(τ) = A/2 (1 − cos(2π τ/d))` for `0 ≤ τ ≤ d`, 0 after.
    Pulse,
    /// MIL-F-8785C's discrete gust, which rises and then holds:
    /// `w(τ) = A/2 (1 − cos(π τ/d))` for `0 ≤ τ ≤ d`, `A` after.
    RiseAndHold,
}

/// A discrete gust, inertial frame, uniform in space: `τ = t − start` (s),
/// `d = duration` (s), amplitude `A` [m/s]. MIL-F-8785C writes it in the
/// distance flown, `x = V τ`, over a gust length `d_m = V d`; for a
/// hovering vehicle time is the natural variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    start: f64,
    duration: f64,
    amplitude_i: Vector3<f64>,
    shape: GustShape,
}

impl Gust {
    /// A gust starting at `start` (s) (≥ 0), lasting (`Pulse`) or rising
    /// over (`RiseAndHold`) `duration` (s) (> 0), of peak `amplitude_i`
    /// [m/s, inertial].
    ///
    /// # Errors
    /// `start`, `duration` or `amplitude` out of range.
    pub fn new(
        start: f64,
        duration: f64,
        amplitude_i: Vector3<f64>,
        shape: GustShape,
    ) -> Result<Self, ParamError> {
        if !(start.is_finite() && start >= 0.0) {
            return Err(ParamError::new(
                "start",
                format!("must be a finite time >= 0 s, got {start}"),
            ));
        }
        crate::params::positive("duration", duration)?;
        if !amplitude_i.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("amplitude", "must be finite"));
        }
        Ok(Self {
            start,
            duration,
            amplitude_i,
            shape,
        })
    }

    /// The gust velocity at `t` (s), m/s, inertial.
    #[must_use]
    #[inline]
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        let tau = t - self.start;
        if tau < 0.0 {
            return Vector3::zeros();
        }
        let past = tau > self.duration;
        let factor = match (self.shape, past) {
            (GustShape::Pulse, true) => 0.0,
            (GustShape::RiseAndHold, true) => 1.0,
            (GustShape::Pulse, false) => 0.5 * (1.0 - sin_cos(2.0 * PI * tau / self.duration).1),
            (GustShape::RiseAndHold, false) => 0.5 * (1.0 - sin_cos(PI * tau / self.duration).1),
        };
        self.amplitude_i * factor
    }
}
