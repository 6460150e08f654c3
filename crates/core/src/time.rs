//! Simulated time in integer ticks: the bottom layer, with the parameters.

use crate::params::{ParamError, positive};

/// Relative tolerance for "is an integer multiple of dt".
const TICK_TOLERANCE: f64 = 1e-9;

/// Step size, length and the control and log rates of a run, in ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    dt: f64,
    steps: u64,
    control_every: u64,
    log_every: u64,
}

impl Clock {
    /// A clock of step `dt` (s) for `duration` (s), logging `log_rate` rows
    /// per simulated second and running the controller `control_rate` times a
    /// second (`None`: every step).
    ///
    /// # Errors
    /// `sim.dt` unless finite and positive; `sim.duration` unless finite,
    /// positive, at least `dt` and a whole number of steps; `sim.log_rate`
    /// and `controller.rate` unless they divide the step rate `1/dt` into
    /// whole ticks.
    pub fn new(
        dt: f64,
        duration: f64,
        log_rate: f64,
        control_rate: Option<f64>,
    ) -> Result<Self, ParamError> {
        positive("sim.dt", dt)?;
        positive("sim.duration", duration)?;
        if dt > duration {
            return Err(ParamError::new(
                "sim.dt",
                format!("{dt} s is larger than sim.duration {duration} s"),
            ));
        }
        let steps = whole_ticks(duration / dt).ok_or_else(|| {
            ParamError::new(
                "sim.duration",
                format!("{duration} s is not a whole number of steps of dt = {dt} s"),
            )
        })?;
        let log_every = steps_per_sample("sim.log_rate", log_rate, dt)?;
        let control_every = match control_rate {
            None => 1,
            Some(r) => steps_per_sample("controller.rate", r, dt)?,
        };
        Ok(Self {
            dt,
            steps,
            control_every,
            log_every,
        })
    }

    /// Step size, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Number of physics steps.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// The controller runs every this many ticks.
    #[must_use]
    pub fn control_every(&self) -> u64 {
        self.control_every
    }
    /// A log row every this many ticks (and at the last tick).
    #[must_use]
    pub fn log_every(&self) -> u64 {
        self.log_every
    }
    /// Time of tick `tick`, s.
    #[must_use]
    #[inline]
    pub fn time(&self, tick: u64) -> f64 {
        seconds(tick, self.dt)
    }
    /// Simulated duration, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.time(self.steps)
    }
    /// Number of log rows a complete run writes.
    #[must_use]
    pub fn log_rows(&self) -> u64 {
        self.steps / self.log_every + 1 + u64::from(!self.steps.is_multiple_of(self.log_every))
    }
}

/// The time of `tick` at step `dt`, s: `tick · dt` (ticks below 2⁵³ are
/// exact as `f64`; converted through `i64`, one instruction on x86-64).
#[inline(always)]
#[must_use]
pub(crate) fn seconds(tick: u64, dt: f64) -> f64 {
    let t = i64::try_from(tick).unwrap_or(i64::MAX);
    t as f64 * dt
}

/// Steps of `dt` (s) between samples at `rate` (Hz): a whole number, at
/// least 1, or an error naming `field`.
pub(crate) fn steps_per_sample(field: &'static str, rate: f64, dt: f64) -> Result<u64, ParamError> {
    positive(field, rate)?;
    match whole_ticks(1.0 / (rate * dt)) {
        Some(n) if n >= 1 => Ok(n),
        _ => Err(ParamError::new(
            field,
            format!(
                "{rate} Hz does not divide the step rate {} Hz into whole steps",
                1.0 / dt
            ),
        )),
    }
}

/// `x` rounded, if it is within tolerance of a whole number (at least 0.5,
/// at most 1e15).
pub(crate) fn whole_ticks(x: f64) -> Option<u64> {
    if !(0.5..=1e15).contains(&x) {
        return None;
    }
    let n = x.round();
    ((x - n).abs() <= TICK_TOLERANCE * n.max(1.0)).then_some(n as u64)
}
