//! `summary.json`: what a run did, in a few numbers (keys documented in
//! `docs/files.md`, stable).

use quatcopter_core::sim::{Outcome, Status, Summary};
use serde::Serialize;

/// The file's content.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryFile {
    /// The scenario's name or file.
    pub scenario: String,
    /// `"ok"`, `"nonfinite"`, `"diverged"`, `"crashed"`, `"collided"` (a world's contact stopped it) or
    /// `"battery_empty"`.
    pub status: &'static str,
    /// Why the run stopped early, in words; absent when it completed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_reason: Option<String>,
    /// Whether any state value went non-finite.
    pub nonfinite: bool,
    /// The core's statistics: `rms_position_error`, `max_position_error`,
    /// `final_position_error` (m, `null` when no step had a desired position),
    /// `max_tilt`, `final_tilt` (rad), `total_rotation` (rad, body x, y, z),
    /// `min_altitude` (m), `max_speed`, `final_speed` (m/s), `max_rotor_speed`
    /// (rad/s), `saturated_fraction`, `touchdown_speed` (m/s), `touchdown_time`
    /// (s) (both `null` without a touchdown), `steps`, `simulated_time` (s);
    /// when sensors fly, `rms_position_estimate_error`,
    /// `max_position_estimate_error` (m), `rms_velocity_estimate_error` (m/s),
    /// `rms_attitude_estimate_error`, `max_attitude_estimate_error` (rad).
    #[serde(flatten)]
    pub summary: Summary,
    /// The run phase by phase, where its reference changes kind (the loop's
    /// approach, turn and recovery); absent for a trajectory of one kind.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub phases: Vec<crate::phases::Phase>,
    /// Rows in log.csv.
    pub log_rows: u64,
    /// `sim.seed`.
    pub seed: u64,
    /// Wall-clock time of the simulation loop (with logging), s.
    pub wall_time: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// Frames in `replay.html` (`null` when it was not written).
    pub replay_frames: Option<usize>,
    /// One replay frame for every this many log rows: 1 keeps them all;
    /// long runs keep at most `quatcopter_files::replay::MAX_REPLAY_FRAMES`.
    pub replay_every: u64,
    /// Why `replay.html` was not written; absent when it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replay_error: Option<String>,
    /// The quatcopter version that wrote it.
    pub quatcopter_version: &'static str,
}

impl SummaryFile {
    /// The summary of a run of `scenario` (its label) that ended in `outcome`,
    /// wrote `log_rows` rows, used `seed` and took `wall_time` seconds.
    #[must_use]
    pub fn new(
        scenario: &str,
        outcome: &Outcome,
        log_rows: u64,
        seed: u64,
        wall_time: f64,
    ) -> Self {
        let s = &outcome.summary;
        let stop_reason = match outcome.status {
            Status::Completed => None,
            Status::NonFinite { time } => Some(format!(
                "the state (in the step ending at t = {time} s) or the controller's output (at t = {time} s) went non-finite; the log ends at the last finite state, with the control last applied"
            )),
            Status::Diverged {
                time,
                position_error,
            } => Some(format!(
                "position error {position_error:.3} m exceeded sim.divergence_distance at t = {time} s"
            )),
            Status::Crashed { time, speed, tilt } => Some(match speed {
                Some(v) => format!(
                    "crashed into the ground at t = {time} s: touchdown at {v:.3} m/s, tilt {:.1} deg (limits ground.crash_speed, ground.crash_tilt)",
                    tilt.to_degrees()
                ),
                None => format!(
                    "tipped over on the ground at t = {time} s: tilt {:.1} deg above ground.crash_tilt",
                    tilt.to_degrees()
                ),
            }),
            Status::Collided { time } => Some(format!(
                "collided at t = {time} s (with whom: the fleet's collisions)"
            )),
            Status::BatteryEmpty { time, voltage, soc } => Some(format!(
                "the battery was empty at t = {time} s: {voltage:.3} V at {:.1} % charge (below vehicle.battery.empty_voltage per cell, out of charge, or unable to deliver the motors' power)",
                100.0 * soc
            )),
        };
        Self {
            scenario: scenario.to_owned(),
            status: outcome.status.name(),
            stop_reason,
            nonfinite: matches!(outcome.status, Status::NonFinite { .. }),
            summary: s.clone(),
            phases: Vec::new(),
            log_rows,
            seed,
            wall_time,
            real_time_factor: if wall_time > 0.0 {
                s.simulated_time / wall_time
            } else {
                f64::INFINITY
            },
            replay_frames: None,
            replay_every: 1,
            replay_error: None,
            quatcopter_version: env!("CARGO_PKG_VERSION"),
        }
    }
}

impl SummaryFile {
    /// The file's text: pretty JSON and a final newline.
    #[must_use]
    pub fn to_json(&self) -> String {
        let json = serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        format!("{json}\n")
    }
}
