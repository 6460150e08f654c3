//! Which engine flies a sweep's runs, and how the batch engine flies them.
//!
//! The batch engine ([`quatcopter_core::batch`]) flies all the runs together,
//! vehicle `i` being run `i` (its vehicle, world, controller, trajectory,
//! initial state, divergence distance, sensors and seed), for the clock's
//! steps. It takes a sweep when every run's simulation is accepted by
//! [`quatcopter_core::batch::flies`] (everything but a block-diagram scheme)
//! and all runs share one `sim.dt` and one number of steps. Its outcomes are
//! [`Batch::outcome`]'s: `Simulation::run`'s, bit for bit.

use quatcopter_core::batch::{Batch, BatchError, VehicleSpec};
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::{Outcome, Simulation};

use crate::progress::Progress;

/// How many progress updates a batch sweep makes over its steps.
const PROGRESS_CHUNKS: u64 = 100;

/// The runs as one batch, and the steps to fly, or why the batch engine
/// cannot fly them (naming the run and the setting).
pub(super) fn batch<'a>(
    runs: impl Iterator<Item = (u64, &'a Simulation, State)>,
) -> Result<(Batch, u64), String> {
    let unsupported = |run: usize, e: BatchError| match e {
        BatchError::Unsupported { what, .. } => {
            format!("run {run}: {what} is not supported by the batch engine")
        }
        other => format!("run {run}: {other}"),
    };
    let mut specs = Vec::new();
    let mut clock: Option<(f64, u64)> = None;
    for (i, (seed, simulation, initial)) in runs.enumerate() {
        let (dt, steps) = (simulation.clock().dt(), simulation.clock().steps());
        let (dt0, steps0) = *clock.get_or_insert((dt, steps));
        if dt.to_bits() != dt0.to_bits() {
            return Err(format!(
                "run {i}: sim.dt = {dt} s differs from run 0's {dt0} s (the batch steps every vehicle at one dt)"
            ));
        }
        if steps != steps0 {
            return Err(format!(
                "run {i}: {steps} steps (sim.duration) differ from run 0's {steps0} (the batch flies every vehicle the same steps)"
            ));
        }
        specs.push(
            VehicleSpec::from_simulation(simulation, initial, seed)
                .map_err(|e| unsupported(i, e))?,
        );
    }
    let (dt, steps) = clock.ok_or_else(|| "no runs".to_owned())?;
    let batch = Batch::new(dt, &specs).map_err(|e| match e {
        BatchError::Unsupported { vehicle, .. } => unsupported(vehicle, e),
        other => other.to_string(),
    })?;
    Ok((batch, steps))
}

/// Flies every vehicle of `batch` `steps` steps, in chunks that move the
/// progress bar (the result is the same, bit for bit, whatever the chunks),
/// and returns each run's outcome.
pub(super) fn fly(batch: &mut Batch, steps: u64, quiet: bool) -> Vec<Outcome> {
    let mut progress = Progress::new(steps, quiet);
    let chunk = steps.div_ceil(PROGRESS_CHUNKS).max(1);
    let mut done = 0;
    while done < steps {
        let n = chunk.min(steps - done);
        batch.run(n);
        done += n;
        progress.update(done);
    }
    progress.finish();
    (0..batch.len()).map(|i| batch.outcome(i)).collect()
}
