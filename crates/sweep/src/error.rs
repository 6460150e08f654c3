//! What can stop a sweep, naming the caller's own input: the spec (the
//! `vary` argument), the number of runs, the run and the scenario key.
//! Front ends word these in their own terms (the command line names its
//! flags); the texts here name the arguments of [`crate::Plan::new`] and
//! [`crate::Plan::backend`].

use quatcopter_scenario::ScenarioError;

/// Why a sweep cannot be planned or flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A spec is malformed.
    #[error("vary `{spec}`: {why}")]
    Spec {
        /// The spec as given.
        spec: String,
        /// What is wrong, and what a spec looks like.
        why: String,
    },
    /// A spec names a key the scenario cannot vary.
    #[error("vary `{spec}`: `{key}`: {why}")]
    Key {
        /// The spec as given.
        spec: String,
        /// Its scenario key.
        key: String,
        /// What is wrong (the closest valid key, or the key's kind).
        why: String,
    },
    /// No runs were asked for.
    #[error("runs = 0: a sweep flies at least 1 run")]
    NoRuns,
    /// More runs than the limit were asked for.
    #[error("runs = {runs} is above the limit max_runs = {max_runs}")]
    TooManyRuns {
        /// The runs asked for.
        runs: u64,
        /// The limit.
        max_runs: u64,
    },
    /// A run's scenario does not validate.
    #[error("{what}: the scenario is rejected: {}", drawn(error, spec.as_deref(), "vary"))]
    Run {
        /// `run 3 (seed 4, vehicle.mass = 1.05)`.
        what: String,
        /// The spec that drew the key the error names, if one did.
        spec: Option<String>,
        /// Why, naming the key.
        error: Box<ScenarioError>,
    },
    /// [`Backend::Batch`](crate::Backend::Batch) was asked for and cannot
    /// fly a run.
    #[error(
        "the batch backend cannot fly the sweep: {0} (Backend::Simulation or Backend::Auto flies it)"
    )]
    Batch(String),
}

/// `error` with the spec that drew its key before its message (`drawn by
/// vary `KEY=LO..HI``), `argument` naming where the spec came from as the
/// front end calls it (`vary`, `--vary`).
#[must_use]
pub fn drawn(error: &ScenarioError, spec: Option<&str>, argument: &str) -> ScenarioError {
    match spec {
        Some(s) => error.clone().context(&format!("drawn by {argument} `{s}`")),
        None => error.clone(),
    }
}
