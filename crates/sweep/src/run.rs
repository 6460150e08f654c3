//! One run of a sweep: what it flies with ([`Draw`]) and what it gives the
//! table and the statistics ([`Row`]).

use quatcopter_core::sim::Outcome;

/// What run `run` flies with: its seed and the value (or factor) drawn for
/// each spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Run index.
    pub run: u64,
    /// Its `sim.seed`: the scenario's plus `run` (wrapping).
    pub seed: u64,
    /// One per spec, in order.
    pub values: Vec<f64>,
}

/// What a run gives the table and the statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Run index (0-based).
    pub run: u64,
    /// Its `sim.seed`.
    pub seed: u64,
    /// The value (or factor) drawn for each spec.
    pub values: Vec<f64>,
    /// `ok`, `nonfinite`, `diverged`, `crashed`.
    pub status: &'static str,
    /// `‖r − r_d‖`, RMS, max and final, m (`None`: no desired position).
    pub rms_position_error: Option<f64>,
    /// m.
    pub max_position_error: Option<f64>,
    /// m.
    pub final_position_error: Option<f64>,
    /// rad.
    pub max_tilt: f64,
    /// m.
    pub min_altitude: f64,
    /// How far the run got, s.
    pub simulated_time: f64,
    /// With `[sensors]`: the estimate's RMS position error (m) and maximum
    /// attitude error (rad).
    pub estimate: Option<(f64, f64)>,
}

impl Row {
    pub(crate) fn new(draw: Draw, outcome: &Outcome) -> Self {
        let s = &outcome.summary;
        Self {
            run: draw.run,
            seed: draw.seed,
            values: draw.values,
            status: outcome.status.name(),
            rms_position_error: s.rms_position_error,
            max_position_error: s.max_position_error,
            final_position_error: s.final_position_error,
            max_tilt: s.max_tilt,
            min_altitude: s.min_altitude,
            simulated_time: s.simulated_time,
            estimate: s
                .estimation
                .map(|e| (e.rms_position_estimate_error, e.max_attitude_estimate_error)),
        }
    }

    /// Whether the run completed.
    #[must_use]
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
}
