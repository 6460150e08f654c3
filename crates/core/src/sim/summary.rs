//! What a run did, in a few numbers.

use nalgebra::Vector3;

/// Statistics of a run, accumulated over its control steps. With the `serde`
/// feature it serializes with these field names (the keys of `summary.json`).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    /// RMS of `‖r − r_d‖` over the control steps that had a desired position,
    /// m; `None` when none had.
    pub rms_position_error: Option<f64>,
    /// Largest `‖r − r_d‖`, m.
    pub max_position_error: Option<f64>,
    /// `‖r − r_d‖` at the last control step that had a desired position, m.
    pub final_position_error: Option<f64>,
    /// Largest tilt (angle of the body z axis from vertical), rad, in `[0, π]`.
    pub max_tilt: f64,
    /// Tilt at the end, rad.
    pub final_tilt: f64,
    /// `∫ω dt` (body rates, trapezoidal), rad, per body axis.
    pub total_rotation: Vector3<f64>,
    /// Lowest altitude `z`, m.
    pub min_altitude: f64,
    /// Largest speed `‖v‖`, m/s.
    pub max_speed: f64,
    /// Speed at the end, m/s.
    pub final_speed: f64,
    /// Largest rotor speed, rad/s.
    pub max_rotor_speed: f64,
    /// Share of control steps at which the mixer had to limit the rotors.
    pub saturated_fraction: f64,
    /// Speed of the hardest touchdown on the ground plane, m/s; `None` when
    /// the run had no ground or never came down onto it.
    pub touchdown_speed: Option<f64>,
    /// When that touchdown happened, s.
    pub touchdown_time: Option<f64>,
    /// Physics steps taken.
    pub steps: u64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// How far the estimate was from the truth, when sensors fly.
    #[cfg_attr(
        feature = "serde",
        serde(flatten, skip_serializing_if = "Option::is_none")
    )]
    pub estimation: Option<super::EstimationSummary>,
}

/// Running sums behind [`Summary`], updated without allocation.
#[derive(Debug, Clone)]
pub(crate) struct Accumulator {
    error_sq_sum: f64,
    error_count: u64,
    max_error: f64,
    last_error: Option<f64>,
    min_up: f64,
    rotation: Vector3<f64>,
    min_altitude: f64,
    max_speed_sq: f64,
    max_rotor: f64,
    control_steps: u64,
    saturated_steps: u64,
    touchdown: Option<(f64, f64)>,
}

impl Accumulator {
    pub(crate) fn new() -> Self {
        Self {
            error_sq_sum: 0.0,
            error_count: 0,
            max_error: 0.0,
            last_error: None,
            min_up: 1.0,
            rotation: Vector3::zeros(),
            min_altitude: f64::INFINITY,
            max_speed_sq: 0.0,
            max_rotor: 0.0,
            control_steps: 0,
            saturated_steps: 0,
            touchdown: None,
        }
    }

    /// The sums the batch engine keeps per lane (`crate::batch`): the
    /// tracking errors' square sum, count, largest and last (`None` without
    /// one), and the smallest up-component and altitude; the rest as new.
    pub(crate) fn from_tracking(
        error_sq_sum: f64,
        error_count: u64,
        max_error: f64,
        last_error: Option<f64>,
        min_up: f64,
        min_altitude: f64,
    ) -> Self {
        Self {
            error_sq_sum,
            error_count,
            max_error,
            last_error,
            min_up,
            min_altitude,
            ..Self::new()
        }
    }

    /// At each control step: the tracking error (if any) and saturation.
    #[inline]
    pub(crate) fn control(&mut self, error: Option<f64>, saturated: bool) {
        self.control_steps += 1;
        self.saturated_steps += u64::from(saturated);
        if let Some(e) = error {
            self.error_sq_sum += e * e;
            self.error_count += 1;
            self.max_error = self.max_error.max(e);
            self.last_error = Some(e);
        }
    }

    /// At each tick: the state's envelope.
    #[inline]
    pub(crate) fn state(&mut self, up: f64, altitude: f64, speed_sq: f64, max_rotor: f64) {
        self.min_up = self.min_up.min(up);
        self.min_altitude = self.min_altitude.min(altitude);
        self.max_speed_sq = self.max_speed_sq.max(speed_sq);
        self.max_rotor = self.max_rotor.max(max_rotor);
    }

    /// After each step: `∫ω dt` by the trapezoid rule.
    #[inline]
    pub(crate) fn rotate(&mut self, before: &Vector3<f64>, after: &Vector3<f64>, dt: f64) {
        self.rotation += (before + after) * (0.5 * dt);
    }

    /// A touchdown at `speed` [m/s] at `time` [s]: the hardest is kept.
    pub(crate) fn touchdown(&mut self, speed: f64, time: f64) {
        if self.touchdown.is_none_or(|(s, _)| speed > s) {
            self.touchdown = Some((speed, time));
        }
    }

    pub(crate) fn finish(
        &self,
        steps: u64,
        simulated_time: f64,
        final_up: f64,
        final_speed: f64,
    ) -> Summary {
        let has = self.error_count > 0;
        Summary {
            rms_position_error: has.then(|| (self.error_sq_sum / self.error_count as f64).sqrt()),
            max_position_error: has.then_some(self.max_error),
            final_position_error: self.last_error,
            max_tilt: self.min_up.clamp(-1.0, 1.0).acos(),
            final_tilt: final_up.clamp(-1.0, 1.0).acos(),
            total_rotation: self.rotation,
            min_altitude: self.min_altitude,
            max_speed: self.max_speed_sq.sqrt(),
            final_speed,
            max_rotor_speed: self.max_rotor,
            saturated_fraction: if self.control_steps == 0 {
                0.0
            } else {
                self.saturated_steps as f64 / self.control_steps as f64
            },
            touchdown_speed: self.touchdown.map(|(s, _)| s),
            touchdown_time: self.touchdown.map(|(_, t)| t),
            steps,
            simulated_time,
            estimation: None,
        }
    }
}
