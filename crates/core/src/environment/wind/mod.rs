//! Wind: a constant mean wind, discrete gusts and Dryden turbulence.
//!
//! The wind is uniform in space (the vehicle is small against every scale
//! length) and is evaluated once per physics step, at the step's start, by
//! the stateful [`Wind`] the run loop owns; the plant derivative receives
//! the resulting air velocity as an input, held over the RK4 step (as the
//! motor voltages are). Everything is in the inertial frame, m/s.
//!
//! `wind_i(t) = constant + Σ gusts(t) + turbulence(t)`.

mod dryden;
mod gust;

pub use dryden::{DRYDEN_STREAM, Dryden, DrydenAltitude, DrydenConfig, DrydenScales};
pub use gust::{Gust, GustShape};

use nalgebra::Vector3;

use crate::params::ParamError;

/// What the wind is made of (validated; no state).
#[derive(Debug, Clone, PartialEq)]
pub struct WindConfig {
    constant_i: Vector3<f64>,
    gusts: Vec<Gust>,
    dryden: Option<DrydenConfig>,
}

impl WindConfig {
    /// A mean wind `constant_i` [m/s, inertial], gusts and optional
    /// turbulence.
    ///
    /// # Errors
    /// `constant` when not finite.
    pub fn new(
        constant_i: Vector3<f64>,
        gusts: Vec<Gust>,
        dryden: Option<DrydenConfig>,
    ) -> Result<Self, ParamError> {
        if !constant_i.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("constant", "must be finite"));
        }
        Ok(Self {
            constant_i,
            gusts,
            dryden,
        })
    }

    /// The mean wind, m/s, inertial.
    #[must_use]
    pub fn constant_i(&self) -> &Vector3<f64> {
        &self.constant_i
    }
    /// The gusts.
    #[must_use]
    pub fn gusts(&self) -> &[Gust] {
        &self.gusts
    }
    /// The turbulence, if any.
    #[must_use]
    pub fn dryden(&self) -> Option<&DrydenConfig> {
        self.dryden.as_ref()
    }

    /// The same wind, its turbulence drawn from `seed`.
    #[must_use]
    pub fn with_seed(&self, seed: u64) -> Self {
        Self {
            dryden: self.dryden.map(|d| d.with_seed(seed)),
            ..self.clone()
        }
    }
}

/// The wind of one run: the configuration and the turbulence state.
#[derive(Debug, Clone)]
pub struct Wind {
    config: WindConfig,
    dryden: Option<Dryden>,
}

impl Wind {
    /// The wind at `t = 0`, turbulence in its stationary state.
    #[must_use]
    pub fn new(config: &WindConfig) -> Self {
        Self {
            config: config.clone(),
            dryden: config.dryden.as_ref().map(Dryden::new),
        }
    }

    /// What it is made of.
    #[must_use]
    pub fn config(&self) -> &WindConfig {
        &self.config
    }

    /// The wind velocity at time `t` (s) for a vehicle at `altitude` (m):
    /// m/s, inertial.
    #[must_use]
    #[inline]
    pub fn velocity(&self, t: f64, altitude: f64) -> Vector3<f64> {
        let mut w = self.config.constant_i;
        for g in &self.config.gusts {
            w += g.velocity(t);
        }
        if let Some(d) = &self.dryden {
            w += d.velocity(altitude);
        }
        w
    }

    /// Advances the turbulence by one step `h` (s) (the vehicle at
    /// `altitude` (m) at the step's start).
    #[inline]
    pub fn advance(&mut self, h: f64, altitude: f64) {
        if let Some(d) = &mut self.dryden {
            d.advance(h, altitude);
        }
    }
}
