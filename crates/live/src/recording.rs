//! What a session has flown since its last reset, kept in bounded memory
//! for downloads (log.csv, replay.html).
//!
//! Every log sample of the run is kept until the recording holds
//! `capacity` samples; then every other one is dropped and from then on
//! only every second log sample is kept (then every fourth, ...). So a
//! recording always spans the whole session, at the scenario's log rate
//! for the first `capacity` samples and at a halved rate each time it
//! fills again, and never holds more than `capacity` samples
//! ([`DEFAULT_CAPACITY`]: 5.5 min at 100 Hz at full rate, about 600 bytes
//! a sample).

use std::sync::Arc;

use nalgebra::Vector3;
use quatcopter_core::control::ControlOutput;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::Sample;
use quatcopter_core::trajectory::Reference;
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
            battery: None,
        }
    }
}

/// What a session flew since its last reset.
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

/// Records a session's log samples, bounded.
#[derive(Debug, Clone)]
pub(crate) struct Recorder {
    recording: Recording,
    capacity: usize,
    seen: u64,
}

impl Recorder {
    pub(crate) fn new(name: String, scenario: Arc<Scenario>, capacity: usize) -> Self {
        Self {
            recording: Recording {
                name,
                scenario,
                samples: Vec::new(),
                stride: 1,
                has_wind: false,
            },
            capacity: capacity.max(2),
            seen: 0,
        }
    }

    pub(crate) fn push(&mut self, s: &Sample<'_>) {
        let r = &mut self.recording;
        let keep = self.seen.is_multiple_of(r.stride);
        self.seen += 1;
        if !keep {
            return;
        }
        if r.samples.len() == self.capacity {
            let mut i = 0;
            r.samples.retain(|_| {
                i += 1;
                (i - 1) % 2 == 0
            });
            r.stride *= 2;
            if !(self.seen - 1).is_multiple_of(r.stride) {
                return;
            }
        }
        r.has_wind |= s.wind_i.is_some();
        r.samples.push(RecordedSample::new(s));
    }

    pub(crate) fn recording(&self) -> &Recording {
        &self.recording
    }

    pub(crate) fn capacity(&self) -> usize {
        self.capacity
    }
}
