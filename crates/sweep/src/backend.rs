//! Which backend flies a sweep's runs, and how each flies them.
//!
//! The batch engine ([`quatcopter_core::batch`]) flies runs together,
//! vehicle `i` of a batch being one run (its vehicle, world, controller,
//! trajectory, initial state, divergence distance and seed), for the
//! clock's steps. Whether it can fly a run is the core's call
//! ([`VehicleSpec::from_simulation`] and [`Batch::new`]), made in one place
//! here ([`batch`]); the sweep adds only that every run shares one `sim.dt`
//! and one number of steps. `Simulation::run` flies anything.

use quatcopter_core::batch::{Batch, BatchError, VehicleSpec};
use quatcopter_core::sim::Outcome;
use quatcopter_scenario::Scenario;
use serde::Serialize;

/// Which backend flies a sweep's runs (the command line's `--engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    /// The batch engine when every run can fly in it, else `Simulation`.
    Auto,
    /// All runs together in the batch engine.
    Batch,
    /// Each run by `Simulation::run`, the runs over the cores.
    Simulation,
}

impl Backend {
    /// `"auto"`, `"batch"` or `"simulation"`, as `sweep.json` names it
    /// (its `engine`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Batch => "batch",
            Self::Simulation => "simulation",
        }
    }
}

/// How many progress updates a batch makes over its steps.
const PROGRESS_CHUNKS: u64 = 100;

/// The step and number of steps of a run.
pub(crate) fn clock_of(s: &Scenario) -> (f64, u64) {
    let clock = s.simulation().clock();
    (clock.dt(), clock.steps())
}

/// Whether run `run`'s scenario can fly in the batch engine beside a run
/// with `clock` (dt, steps), or why not.
pub(crate) fn batch_spec(run: u64, s: &Scenario, clock: (f64, u64)) -> Result<VehicleSpec, String> {
    let (dt, steps) = clock_of(s);
    if dt.to_bits() != clock.0.to_bits() {
        return Err(format!(
            "run {run}: sim.dt = {dt} s differs from run 0's {} s (the batch steps every vehicle at one dt)",
            clock.0
        ));
    }
    if steps != clock.1 {
        return Err(format!(
            "run {run}: {steps} steps (sim.duration) differ from run 0's {} (the batch flies every vehicle the same steps)",
            clock.1
        ));
    }
    VehicleSpec::from_simulation(s.simulation(), s.initial(), s.seed())
        .map_err(|e| unsupported(run, 0, e))
}

fn unsupported(first: u64, offset: usize, e: BatchError) -> String {
    match e {
        BatchError::Unsupported { vehicle, what } => format!(
            "run {}: {what} is not supported by the batch engine",
            first + vehicle as u64 + offset as u64
        ),
        other => format!("run {first}: {other}"),
    }
}

/// The runs `first..` (their scenarios) as one batch, and its steps.
pub(crate) fn batch(first: u64, runs: &[Scenario]) -> Result<(Batch, u64), String> {
    let clock = runs
        .first()
        .map(clock_of)
        .ok_or_else(|| "no runs".to_owned())?;
    let specs = runs
        .iter()
        .enumerate()
        .map(|(i, s)| batch_spec(first + i as u64, s, clock))
        .collect::<Result<Vec<_>, _>>()?;
    let batch = Batch::new(clock.0, &specs).map_err(|e| unsupported(first, 0, e))?;
    Ok((batch, clock.1))
}

/// Flies every vehicle of `batch` `steps` steps, in chunks that report
/// `progress` (a fraction of the steps; the result is the same, bit for
/// bit, whatever the chunks), and returns each run's outcome.
pub(crate) fn fly_batch(batch: &mut Batch, steps: u64, progress: &dyn Fn(f64)) -> Vec<Outcome> {
    let chunk = steps.div_ceil(PROGRESS_CHUNKS).max(1);
    let mut done = 0;
    while done < steps {
        let n = chunk.min(steps - done);
        batch.run(n);
        done += n;
        #[allow(clippy::cast_precision_loss)]
        progress(done as f64 / steps as f64);
    }
    (0..batch.len()).map(|i| batch.outcome(i)).collect()
}
