//! What a run did, in a few numbers.

use nalgebra::Vector3;

use crate::math::lanes::lanes_fields;
use crate::math::real::{Mask, Real, choose};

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
    /// What the battery gave, when the vehicle has one.
    #[cfg_attr(
        feature = "serde",
        serde(flatten, skip_serializing_if = "Option::is_none")
    )]
    pub battery: Option<BatterySummary>,
}

/// What a run took from its battery. With the `serde` feature, these are
/// keys of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BatterySummary {
    /// `∫ V I dt`, Wh.
    pub battery_energy_used_wh: f64,
    /// `∫ I dt`, mAh.
    pub battery_charge_used_mah: f64,
    /// State of charge at the end.
    pub battery_final_soc: f64,
    /// Terminal voltage over the last step, V.
    pub battery_final_voltage: f64,
    /// How long the pack would last from the end at the run's mean current
    /// `Ī = ∫ I dt / t`: `(s_end − s_empty) Q / Ī`, `s_empty` the state of
    /// charge at which the loaded pack reaches its empty voltage at `Ī`, s;
    /// `null` when nothing was drawn.
    pub battery_flight_time_left: Option<f64>,
}

impl BatterySummary {
    /// The totals of `state`, a pack `battery` that flew `time` seconds.
    #[must_use]
    pub(crate) fn new(
        battery: &crate::vehicle::Battery,
        state: &crate::vehicle::BatteryState,
        time: f64,
    ) -> Self {
        let left = (state.charge > 0.0 && time > 0.0).then(|| {
            let mean = state.charge / time;
            let empty = battery.empty_soc(mean, state.cells);
            ((state.soc - empty) * battery.capacity() / mean).max(0.0)
        });
        Self {
            battery_energy_used_wh: state.energy / 3600.0,
            battery_charge_used_mah: state.charge / 3.6,
            battery_final_soc: state.soc,
            battery_final_voltage: state.voltage,
            battery_flight_time_left: left,
        }
    }
}

/// Running sums behind [`Summary`], over any scalar (one vehicle, or the
/// lanes of a batch block, each its own sums), updated without allocation.
/// Counts are whole numbers held exactly in the scalar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Accumulator<T: Real> {
    error_sq_sum: T,
    error_count: T,
    max_error: T,
    last_error: T,
    min_up: T,
    rotation: Vector3<T>,
    min_altitude: T,
    max_speed_sq: T,
    max_rotor: T,
    control_steps: T,
    saturated_steps: T,
    touched: T::Mask,
    touchdown_speed: T,
    touchdown_time: T,
}

lanes_fields!(Accumulator {
    error_sq_sum,
    error_count,
    max_error,
    last_error,
    min_up,
    rotation,
    min_altitude,
    max_speed_sq,
    max_rotor,
    control_steps,
    saturated_steps,
    touched,
    touchdown_speed,
    touchdown_time
});

impl<T: Real> Accumulator<T> {
    pub(crate) fn new() -> Self {
        let zero = T::splat(0.0);
        Self {
            error_sq_sum: zero,
            error_count: zero,
            max_error: zero,
            last_error: zero,
            min_up: T::splat(1.0),
            rotation: Vector3::new(zero, zero, zero),
            min_altitude: T::splat(f64::INFINITY),
            max_speed_sq: zero,
            max_rotor: zero,
            control_steps: zero,
            saturated_steps: zero,
            touched: T::Mask::splat(false),
            touchdown_speed: zero,
            touchdown_time: zero,
        }
    }

    /// At each control step of the lanes `m`: the tracking error `error`
    /// where `tracked` (the reference had a desired position), and whether
    /// the control saturated.
    #[inline(always)]
    pub(crate) fn control(&mut self, m: T::Mask, error: T, tracked: T::Mask, saturated: T::Mask) {
        let one = T::splat(1.0);
        self.control_steps = choose(m, self.control_steps + one, self.control_steps);
        let s = m & saturated;
        self.saturated_steps = choose(s, self.saturated_steps + one, self.saturated_steps);
        let e = m & tracked;
        if e.any() {
            self.error_sq_sum = choose(e, self.error_sq_sum + error * error, self.error_sq_sum);
            self.error_count = choose(e, self.error_count + one, self.error_count);
            self.max_error = choose(e, self.max_error.max(error), self.max_error);
            self.last_error = choose(e, error, self.last_error);
        }
    }

    /// At each tick of the lanes `m`: the state's envelope.
    #[inline(always)]
    pub(crate) fn state(&mut self, m: T::Mask, up: T, altitude: T, speed_sq: T, max_rotor: T) {
        self.min_up = choose(m, self.min_up.min(up), self.min_up);
        self.min_altitude = choose(m, self.min_altitude.min(altitude), self.min_altitude);
        self.max_speed_sq = choose(m, self.max_speed_sq.max(speed_sq), self.max_speed_sq);
        self.max_rotor = choose(m, self.max_rotor.max(max_rotor), self.max_rotor);
    }

    /// After each step of the lanes `m`: `∫ω dt` by the trapezoid rule.
    #[inline(always)]
    pub(crate) fn rotate(&mut self, m: T::Mask, before: &Vector3<T>, after: &Vector3<T>, dt: f64) {
        let r = self.rotation + (before + after) * T::splat(0.5 * dt);
        self.rotation = choose(m, r, self.rotation);
    }

    /// A touchdown in the lanes `m` at `speed` (m/s) at `time` (s): the
    /// hardest is kept.
    #[inline(always)]
    pub(crate) fn touchdown(&mut self, m: T::Mask, speed: T, time: T) {
        let harder = m & (!self.touched | speed.gt(self.touchdown_speed));
        self.touchdown_speed = choose(harder, speed, self.touchdown_speed);
        self.touchdown_time = choose(harder, time, self.touchdown_time);
        self.touched = self.touched | harder;
    }
}

impl Accumulator<f64> {
    pub(crate) fn finish(
        &self,
        steps: u64,
        simulated_time: f64,
        final_up: f64,
        final_speed: f64,
    ) -> Summary {
        let has = self.error_count > 0.0;
        Summary {
            rms_position_error: has.then(|| (self.error_sq_sum / self.error_count).sqrt()),
            max_position_error: has.then_some(self.max_error),
            final_position_error: has.then_some(self.last_error),
            max_tilt: self.min_up.clamp(-1.0, 1.0).acos(),
            final_tilt: final_up.clamp(-1.0, 1.0).acos(),
            total_rotation: self.rotation,
            min_altitude: self.min_altitude,
            max_speed: self.max_speed_sq.sqrt(),
            final_speed,
            max_rotor_speed: self.max_rotor,
            saturated_fraction: if self.control_steps == 0.0 {
                0.0
            } else {
                self.saturated_steps / self.control_steps
            },
            touchdown_speed: self.touched.then_some(self.touchdown_speed),
            touchdown_time: self.touched.then_some(self.touchdown_time),
            steps,
            simulated_time,
            estimation: None,
            battery: None,
        }
    }
}
