//! `[sim]`: the step, the duration, the log rate, the seed and the
//! divergence limit; with `controller.rate`, the run's [`Clock`].

use quatcopter_core::sim::Clock;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::limits::Limit;
use crate::number::{approx, short};

/// `[sim]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSim {
    /// Physics step, s.
    pub dt: f64,
    /// s.
    pub duration: f64,
    /// Log rows per simulated second (default [`Sim::LOG_RATE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_rate: Option<f64>,
    /// Seed of every random source (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// A run stops as diverged when `‖r − r_d‖` exceeds this, m (default
    /// [`Sim::DIVERGENCE_DISTANCE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub divergence_distance: Option<f64>,
}

/// `[sim]`, every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sim {
    /// s.
    pub dt: f64,
    /// s.
    pub duration: f64,
    /// Hz.
    pub log_rate: f64,
    /// The seed.
    pub seed: u64,
    /// m.
    pub divergence_distance: f64,
}

impl Sim {
    /// Default `sim.log_rate`, rows per simulated second.
    pub const LOG_RATE: f64 = 100.0;
    /// Default `sim.divergence_distance`, m.
    pub const DIVERGENCE_DISTANCE: f64 = 50.0;
}

/// `[sim]` resolved, and the clock it and `controller.rate` (Hz, `None`:
/// every step) give, within the step and log-row limits.
pub(crate) fn resolve(
    raw: &RawSim,
    control_rate: Option<f64>,
    cx: &Ctx<'_>,
) -> Result<(Sim, Clock), ScenarioError> {
    let sim = Sim {
        dt: cx.positive("sim.dt", raw.dt)?,
        duration: cx.positive("sim.duration", raw.duration)?,
        log_rate: raw.log_rate.unwrap_or(Sim::LOG_RATE),
        seed: raw.seed.unwrap_or(0),
        divergence_distance: cx.positive(
            "sim.divergence_distance",
            raw.divergence_distance.unwrap_or(Sim::DIVERGENCE_DISTANCE),
        )?,
    };
    let steps = sim.duration / sim.dt;
    #[allow(clippy::cast_precision_loss)]
    let most = cx.limits.steps as f64;
    if steps > most * (1.0 + 1e-9) {
        return Err(cx
            .error(
                "sim.duration",
                format!(
                    "{} s at sim.dt = {} s is {} physics steps, above the limit of {} steps ({})",
                    short(sim.duration),
                    short(sim.dt),
                    approx(steps),
                    cx.limits.steps,
                    Limit::Steps.hint()
                ),
            )
            .over(Limit::Steps));
    }
    let clock = Clock::new(sim.dt, sim.duration, sim.log_rate, control_rate)
        .map_err(|e| cx.param("", e))?;
    if clock.log_rows() > cx.limits.log_rows {
        let key = if raw.log_rate.is_some() {
            "sim.log_rate"
        } else {
            "sim.duration"
        };
        return Err(cx
            .error(
                key,
                format!(
                    "{} s at {} rows a second is {} log rows, above the limit of {} rows (a lower sim.log_rate writes fewer; {})",
                    short(sim.duration),
                    short(sim.log_rate),
                    clock.log_rows(),
                    cx.limits.log_rows,
                    Limit::LogRows.hint()
                ),
            )
            .over(Limit::LogRows));
    }
    Ok((sim, clock))
}
