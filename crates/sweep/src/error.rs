//! What can stop a sweep, naming the user's own input.

use quatcopter_scenario::ScenarioError;

/// Why a sweep cannot be planned or flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` spec is malformed.
    #[error("--vary `{spec}`: {why}")]
    Spec {
        /// The spec as given.
        spec: String,
        /// What is wrong, and what a spec looks like.
        why: String,
    },
    /// A `--vary` spec names a key the scenario cannot vary.
    #[error("--vary `{spec}`: {why}")]
    Key {
        /// The spec as given.
        spec: String,
        /// What is wrong (the closest valid key, or the key's kind).
        why: String,
    },
    /// The number of runs is out of range.
    #[error("{0}")]
    Runs(String),
    /// A run's scenario does not validate.
    #[error("{what}: the scenario is rejected: {error}")]
    Run {
        /// `run 3 (seed 4, vehicle.mass = 1.05)`.
        what: String,
        /// Why, naming the key (and the spec that drew it).
        error: Box<ScenarioError>,
    },
    /// The batch engine was asked for and cannot fly a run.
    #[error("--engine batch: {0} (--engine simulation or auto flies it)")]
    Batch(String),
}
