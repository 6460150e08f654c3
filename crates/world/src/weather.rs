//! The world's air as clients set it live: the mean wind, the Dryden
//! turbulence, the gusts (the scenario's, kept; those added live, dropped
//! once over). One [`Weather`] for the world, made into each vehicle's
//! wind model (its turbulence seeded from its scenario).

use nalgebra::Vector3;
use quatcopter_core::environment::wind::{
    DrydenAltitude, DrydenConfig, Gust, GustShape, WindConfig,
};
use quatcopter_scenario::Scenario;

use crate::error::{
    CommandError, MAX_PULSE, MAX_TURBULENCE, MAX_WIND, check_positive, check_range, check_vector,
};

/// The wind as a client last set it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Weather {
    enabled: bool,
    mean_i: Vector3<f64>,
    /// Dryden `W20`, m/s (0: none).
    turbulence: f64,
    /// The scenario's gusts (no end: kept) and those added live (with the
    /// time they are over: dropped after).
    gusts: Vec<(Option<f64>, Gust)>,
}

impl Weather {
    /// The air of `scenario`.
    pub(crate) fn of(scenario: &Scenario) -> Self {
        match scenario.simulation().environment().wind() {
            None => Self {
                enabled: false,
                mean_i: Vector3::zeros(),
                turbulence: 0.0,
                gusts: Vec::new(),
            },
            Some(w) => Self {
                enabled: true,
                mean_i: *w.constant_i(),
                turbulence: w.dryden().map_or(0.0, DrydenConfig::wind_speed_6m),
                gusts: w.gusts().iter().map(|g| (None, *g)).collect(),
            },
        }
    }

    /// The wind on or off, with a mean (inertial, m/s) and a turbulence
    /// intensity `W20` (m/s); the gusts stay.
    pub(crate) fn with_wind(
        &self,
        enabled: bool,
        mean: [f64; 3],
        turbulence: f64,
    ) -> Result<Self, CommandError> {
        const C: &str = "wind";
        let mean_i = check_vector(C, "mean", mean, MAX_WIND)?;
        let turbulence = check_range(C, "turbulence", turbulence, 0.0, MAX_TURBULENCE)?;
        Ok(Self {
            enabled,
            mean_i,
            turbulence,
            ..self.clone()
        })
    }

    /// A "1 − cos" gust of peak `amplitude` (inertial, m/s) over `duration`
    /// s from `now` (those added live and already over are dropped).
    pub(crate) fn with_gust(
        &self,
        now: f64,
        amplitude: [f64; 3],
        duration: f64,
    ) -> Result<Self, CommandError> {
        const C: &str = "gust";
        let amplitude = check_vector(C, "amplitude", amplitude, MAX_WIND)?;
        let duration = check_positive(C, "duration", duration, MAX_PULSE, "s")?;
        let gust = Gust::new(now, duration, amplitude, GustShape::Pulse)
            .map_err(|e| CommandError::new(C, e.field, e.reason))?;
        let mut next = self.clone();
        next.gusts.retain(|(end, _)| end.is_none_or(|e| e >= now));
        next.gusts.push((Some(now + duration), gust));
        Ok(next)
    }

    /// The wind model of this air for a vehicle flying `scenario`: calm
    /// when disabled (a gust still blows). `command` names the command in
    /// an error.
    pub(crate) fn config(
        &self,
        scenario: &Scenario,
        command: &str,
    ) -> Result<Option<WindConfig>, CommandError> {
        let scenario_dryden = scenario
            .simulation()
            .environment()
            .wind()
            .and_then(|w| w.dryden().copied());
        let dryden = if self.enabled && self.turbulence > 0.0 {
            let horizontal = self.mean_i.xy();
            let (altitude, direction, speed) = match scenario_dryden {
                Some(d) => (d.altitude(), d.direction(), d.advection_speed()),
                None => (
                    DrydenAltitude::Vehicle,
                    if horizontal.norm() > 0.0 {
                        horizontal.y.atan2(horizontal.x)
                    } else {
                        0.0
                    },
                    self.mean_i.norm().max(self.turbulence).max(1.0),
                ),
            };
            Some(
                DrydenConfig::new(self.turbulence, altitude, direction, speed, scenario.seed())
                    .map_err(|e| CommandError::new(command, "turbulence", e.reason))?,
            )
        } else {
            None
        };
        let mean = if self.enabled {
            self.mean_i
        } else {
            Vector3::zeros()
        };
        if self.enabled || !self.gusts.is_empty() {
            Ok(Some(
                WindConfig::new(mean, self.gusts.iter().map(|(_, g)| *g).collect(), dryden)
                    .map_err(|e| CommandError::new(command, "mean", e.reason))?,
            ))
        } else {
            Ok(None)
        }
    }
}
