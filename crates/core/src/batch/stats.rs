//! Per-lane run statistics: the batch's share of [`crate::sim::Summary`].
//!
//! Each lane keeps the running sums `Simulation::run`'s accumulator keeps for
//! the statistics a Monte Carlo sweep reports, updated by the kernel's
//! `commit` at every step of a flying lane from the state the step starts at
//! (tick `t`) and the position error the cascade computed from it:
//!
//! - `Σ‖r − r_d‖²`, their count, the largest and the last, over the steps
//!   that had a desired position (attitude-schedule points have none);
//! - the smallest up-component of the body z axis, `1 − 2(q_x² + q_y²)`
//!   (the tilt is `acos` of it), and the lowest altitude `z`.
//!
//! As in `Simulation::run`, the step at which a lane stops (diverged at `t`,
//! or non-finite in the step from `t`) counts, with the state it stopped at.
//! A lane still flying at tick `s` has counted ticks `0..s`; the sample at
//! `s` itself (which `Simulation::run` takes at its last tick, divergence
//! check included) is added when the outcome is read
//! ([`super::Batch::outcome`]), without changing the lane.

use super::lanes::LANES;
use crate::sim::Accumulator;

/// The running sums of a block's lanes, one array entry per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneStats {
    /// `Σ‖r − r_d‖²`, m².
    pub error_sq_sum: [f64; LANES],
    /// Steps that had a desired position.
    pub error_count: [u64; LANES],
    /// Largest `‖r − r_d‖`, m (0 before the first).
    pub max_error: [f64; LANES],
    /// The last `‖r − r_d‖`, m (valid when `error_count > 0`).
    pub last_error: [f64; LANES],
    /// Smallest `1 − 2(q_x² + q_y²)`.
    pub min_up: [f64; LANES],
    /// Lowest `z`, m.
    pub min_altitude: [f64; LANES],
}

impl Default for LaneStats {
    fn default() -> Self {
        Self {
            error_sq_sum: [0.0; LANES],
            error_count: [0; LANES],
            max_error: [0.0; LANES],
            last_error: [0.0; LANES],
            min_up: [1.0; LANES],
            min_altitude: [f64::INFINITY; LANES],
        }
    }
}

impl LaneStats {
    /// Lane `i` back to no samples.
    pub(crate) fn reset_lane(&mut self, i: usize) {
        self.error_sq_sum[i] = 0.0;
        self.error_count[i] = 0;
        self.max_error[i] = 0.0;
        self.last_error[i] = 0.0;
        self.min_up[i] = 1.0;
        self.min_altitude[i] = f64::INFINITY;
    }

    /// One sample of lane `i`: the state's up-component and altitude, and
    /// the tracking error when the step had a desired position.
    #[inline(always)]
    pub(crate) fn record(&mut self, i: usize, up: f64, altitude: f64, error: Option<f64>) {
        self.min_up[i] = self.min_up[i].min(up);
        self.min_altitude[i] = self.min_altitude[i].min(altitude);
        if let Some(e) = error {
            self.error_sq_sum[i] += e * e;
            self.error_count[i] += 1;
            self.max_error[i] = self.max_error[i].max(e);
            self.last_error[i] = e;
        }
    }

    /// Lane `i`'s sums as `Simulation::run`'s accumulator holds them, to
    /// add a last sample and finish the summary as it does.
    pub(crate) fn lane(&self, i: usize) -> Accumulator {
        Accumulator::from_tracking(
            self.error_sq_sum[i],
            self.error_count[i],
            self.max_error[i],
            (self.error_count[i] > 0).then_some(self.last_error[i]),
            self.min_up[i],
            self.min_altitude[i],
        )
    }
}
