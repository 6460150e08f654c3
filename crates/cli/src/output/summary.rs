//! `summary.json`: what a run did, in a few numbers (keys documented in
//! `docs/files.md`, stable).

use quatcopter_core::sim::{Outcome, Status};
use serde::Serialize;

/// The file's content.
#[derive(Debug, Serialize)]
pub struct SummaryFile<'a> {
    /// The scenario's name or file.
    pub scenario: &'a str,
    /// `"ok"`, `"nonfinite"` or `"diverged"`.
    pub status: &'static str,
    /// Why the run stopped early, in words; absent when it completed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_reason: Option<String>,
    /// Whether any state value went non-finite.
    pub nonfinite: bool,
    /// m, over control steps with a desired position (`null`: none had one).
    pub rms_position_error: Option<f64>,
    /// m.
    pub max_position_error: Option<f64>,
    /// m.
    pub final_position_error: Option<f64>,
    /// rad.
    pub max_tilt: f64,
    /// rad.
    pub final_tilt: f64,
    /// `∫ω dt` about body x, y, z, rad.
    pub total_rotation: [f64; 3],
    /// m.
    pub min_altitude: f64,
    /// m/s.
    pub max_speed: f64,
    /// m/s.
    pub final_speed: f64,
    /// rad/s.
    pub max_rotor_speed: f64,
    /// Share of control steps with the mixer at a rotor limit.
    pub saturated_fraction: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// s.
    pub simulated_time: f64,
    /// Rows in log.csv.
    pub log_rows: u64,
    /// `sim.seed`.
    pub seed: u64,
    /// Wall-clock time of the simulation loop (with logging), s.
    pub wall_time: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// The quatcopter version that wrote it.
    pub quatcopter_version: &'static str,
}

impl<'a> SummaryFile<'a> {
    pub fn new(
        scenario: &'a str,
        outcome: &Outcome,
        log_rows: u64,
        seed: u64,
        wall_time: f64,
    ) -> Self {
        let s = &outcome.summary;
        let stop_reason = match outcome.status {
            Status::Completed => None,
            Status::NonFinite { time } => Some(format!(
                "the state went non-finite in the step ending at t = {time} s; the log ends at the last finite state"
            )),
            Status::Diverged {
                time,
                position_error,
            } => Some(format!(
                "position error {position_error:.3} m exceeded sim.divergence_distance at t = {time} s"
            )),
        };
        Self {
            scenario,
            status: outcome.status.name(),
            stop_reason,
            nonfinite: matches!(outcome.status, Status::NonFinite { .. }),
            rms_position_error: s.rms_position_error,
            max_position_error: s.max_position_error,
            final_position_error: s.final_position_error,
            max_tilt: s.max_tilt,
            final_tilt: s.final_tilt,
            total_rotation: s.total_rotation.into(),
            min_altitude: s.min_altitude,
            max_speed: s.max_speed,
            final_speed: s.final_speed,
            max_rotor_speed: s.max_rotor_speed,
            saturated_fraction: s.saturated_fraction,
            steps: s.steps,
            simulated_time: s.simulated_time,
            log_rows,
            seed,
            wall_time,
            real_time_factor: if wall_time > 0.0 {
                s.simulated_time / wall_time
            } else {
                f64::INFINITY
            },
            quatcopter_version: env!("CARGO_PKG_VERSION"),
        }
    }
}
