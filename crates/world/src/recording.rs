//! What a vehicle has flown since the world's last reset, kept in bounded
//! memory for downloads (log.csv, replay.html).
//!
//! Every log sample of the run is kept until the recording holds
//! `capacity` samples; then every other one is dropped and from then on
//! only every second log sample is kept (then every fourth, ...: the core's
//! [`Halving`], the replay's decimator too). So a recording always spans
//! the whole flight, at the scenario's log rate
//! for the first `capacity` samples and at a halved rate each time it
//! fills again, and never holds more than `capacity` samples
//! ([`DEFAULT_CAPACITY`]: 5.5 min at 100 Hz at full rate, about 600 bytes
//! a sample).

use std::sync::Arc;

use nalgebra::Vector3;
use quatcopter_core::control::ControlOutput;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::{Halving, Sample};
use quatcopter_core::trajectory::Reference;
use quatcopter_core::vehicle::BatteryState;
use quatcopter_scenario::Scenario;

/// Samples a recording holds at most by default.
pub const DEFAULT_CAPACITY: usize = 32_768;

/// One log sample, owned.
#[derive(Debug, Clone)]
pub struct RecordedSample {
    /// Tick index.
    pub tick: u64,
    /// s.
    pub time: f64,
    /// The true state.
    pub state: State,
    /// The estimate the controller read, when sensors fly.
    pub estimate: Option<State>,
    /// The reference of the control tick.
    pub reference: Reference,
    /// The controller's signals.
    pub control: ControlOutput,
    /// A scheme's probes.
    pub probes: Box<[f64]>,
    /// The wind at the vehicle, inertial, m/s; `None` in calm air.
    pub wind_i: Option<Vector3<f64>>,
    /// The battery over the step, when the vehicle has one.
    pub battery: Option<BatteryState>,
}

impl RecordedSample {
    /// Owns what `s` borrows.
    #[must_use]
    pub fn new(s: &Sample<'_>) -> Self {
        Self {
            tick: s.tick,
            time: s.time,
            state: *s.state,
            estimate: s.estimate.copied(),
            reference: *s.reference,
            control: *s.control,
            probes: s.probes.into(),
            wind_i: s.wind_i,
            battery: s.battery,
        }
    }

    /// The sample as a [`Sample`], for the writers of `run` (log.csv,
    /// replay.html); `wind_i` as given (a caller that writes wind columns
    /// for a session whose wind was switched on part way passes zero for
    /// the calm samples).
    #[must_use]
    pub fn sample(&self, wind_i: Option<Vector3<f64>>) -> Sample<'_> {
        Sample {
            tick: self.tick,
            time: self.time,
            state: &self.state,
            estimate: self.estimate.as_ref(),
            reference: &self.reference,
            control: &self.control,
            probes: &self.probes,
            wind_i,
            battery: self.battery,
        }
    }
}

/// What a vehicle flew since the world's last reset.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The scenario's name.
    pub name: String,
    /// The scenario as loaded (vehicle, objects, the scenario's trajectory).
    pub scenario: Arc<Scenario>,
    /// The samples, in time order.
    pub samples: Vec<RecordedSample>,
    /// One log sample of `stride` is kept (1 until the first decimation).
    pub stride: u64,
    /// Whether any sample has wind.
    pub has_wind: bool,
}

/// Records a vehicle's log samples, bounded.
#[derive(Debug, Clone)]
pub(crate) struct Recorder {
    name: String,
    scenario: Arc<Scenario>,
    samples: Halving<RecordedSample>,
    has_wind: bool,
}

impl Recorder {
    pub(crate) fn new(name: String, scenario: Arc<Scenario>, capacity: usize) -> Self {
        Self {
            name,
            scenario,
            samples: Halving::new(capacity),
            has_wind: false,
        }
    }

    pub(crate) fn push(&mut self, s: &Sample<'_>) {
        if self.samples.push_with(|| RecordedSample::new(s)) {
            self.has_wind |= s.wind_i.is_some();
        }
    }

    /// A copy of what it holds.
    pub(crate) fn recording(&self) -> Recording {
        Recording {
            name: self.name.clone(),
            scenario: Arc::clone(&self.scenario),
            samples: self.samples.items().to_vec(),
            stride: self.samples.stride(),
            has_wind: self.has_wind,
        }
    }

    /// Samples held.
    pub(crate) fn len(&self) -> usize {
        self.samples.items().len()
    }

    /// One log sample of this many is kept.
    pub(crate) fn stride(&self) -> u64 {
        self.samples.stride()
    }

    pub(crate) fn capacity(&self) -> usize {
        self.samples.capacity()
    }
}
