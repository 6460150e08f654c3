//! A sweep's plan: its runs, their seeds and drawn values, and their
//! flight over any range of runs.

use core::ops::Range;

use quatcopter_core::sim::Outcome;
use quatcopter_scenario::Scenario;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::backend::{self, Backend};
use crate::error::SweepError;
use crate::ranges::Ranges;
use crate::run::{Draw, Row};
use crate::vary::Vary;

/// The random stream the draws use (the physics' own sources use other
/// stream ids, so the draws never shift a run's noise).
pub const SWEEP_STREAM: u64 = 0x0053_5745_4550; // "SWEEP" in ASCII

/// Default most runs a sweep may have (the `max_runs` of [`Plan::new`]).
pub const MAX_RUNS: u64 = 1_000_000;

/// Runs flown (and held as scenarios) at a time: memory stays bounded
/// whatever the number of runs.
pub const CHUNK: u64 = 1024;

/// A sweep of one scenario, ready to fly: see the crate docs.
#[derive(Debug, Clone)]
pub struct Plan {
    ranges: Ranges,
    runs: u64,
    sensing: bool,
}

impl Plan {
    /// The sweep of `base` over `runs` runs (at most `max_runs`) with the
    /// specs `vary`. Run 0's scenario is built here, so a spec whose key the
    /// format lacks is named before anything flies.
    ///
    /// # Errors
    /// [`SweepError::NoRuns`] for 0 runs, [`SweepError::TooManyRuns`] for
    /// more than `max_runs`; [`SweepError::Key`] for a spec whose key the
    /// format does not have (with the closest that it has) or that scales
    /// a value that is not a number ([`Ranges::new`]); [`SweepError::Run`]
    /// when run 0 does not validate.
    pub fn new(
        base: Scenario,
        vary: Vec<Vary>,
        runs: u64,
        max_runs: u64,
    ) -> Result<Self, SweepError> {
        if runs == 0 {
            return Err(SweepError::NoRuns);
        }
        if runs > max_runs {
            return Err(SweepError::TooManyRuns { runs, max_runs });
        }
        let mut plan = Self {
            ranges: Ranges::new(base, vary)?,
            runs,
            sensing: false,
        };
        let first = plan.scenario(&plan.draw(0))?;
        plan.sensing = first.simulation().sensing().is_some();
        Ok(plan)
    }

    /// The scenario every run varies.
    #[must_use]
    pub fn base(&self) -> &Scenario {
        self.ranges.base()
    }

    /// The specs.
    #[must_use]
    pub fn vary(&self) -> &[Vary] {
        self.ranges.vary()
    }

    /// How many runs.
    #[must_use]
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Whether the runs fly on sensors (the table then has the estimate's
    /// columns). Every run has the sections of run 0.
    #[must_use]
    pub fn sensing(&self) -> bool {
        self.sensing
    }

    /// The draws of `runs`, in order. They come from one stream (ChaCha8
    /// seeded with the scenario's `sim.seed`, stream [`SWEEP_STREAM`]), one
    /// `f64` per spec with `LO < HI` per run, in run order; a range starts
    /// at its place in that stream, so any range draws what the whole
    /// sweep draws for it.
    pub fn draws(&self, runs: Range<u64>) -> impl Iterator<Item = Draw> + '_ {
        let seed = self.base().seed();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(SWEEP_STREAM);
        let per_run = self.vary().iter().filter(|v| v.draws()).count() as u128;
        // One u64 (two 32-bit words) per draw.
        rng.set_word_pos(2 * per_run * u128::from(runs.start));
        runs.map(move |run| Draw {
            run,
            seed: seed.wrapping_add(run),
            values: self.vary().iter().map(|v| v.draw(&mut rng)).collect(),
        })
    }

    /// The draw of one run.
    #[must_use]
    pub fn draw(&self, run: u64) -> Draw {
        self.draws(run..run + 1).next().unwrap_or_else(|| Draw {
            run,
            seed: 0,
            values: Vec::new(),
        })
    }

    /// `run 3 (seed 4, vehicle.mass = 1.05)`.
    fn what(&self, draw: &Draw) -> String {
        let drawn: Vec<String> = self
            .vary()
            .iter()
            .zip(&draw.values)
            .map(|(v, x)| format!("{} = {x}", v.column()))
            .collect();
        format!(
            "run {} (seed {}{}{})",
            draw.run,
            draw.seed,
            if drawn.is_empty() { "" } else { ", " },
            drawn.join(", ")
        )
    }

    /// The scenario a draw flies: the base with its seed and each spec's
    /// key set ([`Ranges::scenario`]: typed, validated as a file would be).
    ///
    /// # Errors
    /// [`SweepError::Run`] naming the run, the drawn values and the key
    /// (with the spec that drew it).
    pub fn scenario(&self, draw: &Draw) -> Result<Scenario, SweepError> {
        self.ranges
            .scenario(draw.seed, &draw.values)
            .map_err(|error| SweepError::Run {
                what: self.what(draw),
                spec: self.ranges.drawn_by(&error).map(Vary::spec),
                error: Box::new(error),
            })
    }

    /// Validates every run and picks the backend: `Simulation` as asked;
    /// `Batch` when every run can fly in it (else an error naming the run
    /// and the setting); `Auto` gives `Batch` when every run can, else
    /// `Simulation`. The runs are built in chunks of [`CHUNK`] and dropped:
    /// nothing is held for the whole sweep. `progress` gets the runs
    /// checked so far.
    ///
    /// # Errors
    /// [`SweepError::Run`] for the first run that does not validate,
    /// [`SweepError::Batch`] when `Batch` cannot fly a run.
    pub fn backend(
        &self,
        requested: Backend,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Backend, SweepError> {
        let first = self.scenario(&self.draw(0))?;
        let clock = backend::clock_of(&first);
        let mut batch: Result<(), String> = Ok(());
        let mut start = 0;
        while start < self.runs {
            let end = (start + CHUNK).min(self.runs);
            let draws: Vec<Draw> = self.draws(start..end).collect();
            let check = requested != Backend::Simulation && batch.is_ok();
            let verdicts: Vec<Result<Result<(), String>, SweepError>> = draws
                .par_iter()
                .map(|d| {
                    let s = self.scenario(d)?;
                    Ok(if check {
                        backend::batch_spec(d.run, &s, clock).map(|_| ())
                    } else {
                        Ok(())
                    })
                })
                .collect();
            for v in verdicts {
                let v = v?;
                if batch.is_ok() && check {
                    batch = v;
                }
            }
            if requested == Backend::Batch
                && let Err(why) = &batch
            {
                return Err(SweepError::Batch(why.clone()));
            }
            start = end;
            progress(start);
        }
        Ok(match (requested, batch) {
            (Backend::Simulation, _) | (Backend::Auto, Err(_)) => Backend::Simulation,
            _ => Backend::Batch,
        })
    }

    /// Flies `runs` with `backend` (`Batch` or `Simulation`, as
    /// [`Plan::backend`] picked it; `Auto` picks it here) and gives their
    /// rows, in run order: exactly the rows the whole sweep gives for those
    /// runs, so chunks flown apart (on other machines) assemble the same
    /// table. Runs fly [`CHUNK`] at a time; `progress` gets the runs done
    /// so far (fractions of a batch chunk included).
    ///
    /// # Errors
    /// As [`Plan::scenario`] and [`Plan::backend`].
    pub fn fly(
        &self,
        runs: Range<u64>,
        backend: Backend,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Row>, SweepError> {
        let backend = match backend {
            Backend::Auto => self.backend(Backend::Auto, &|_| {})?,
            b => b,
        };
        let runs = runs.start.min(self.runs)..runs.end.min(self.runs);
        let mut rows = Vec::with_capacity(usize::try_from(runs.end - runs.start).unwrap_or(0));
        let mut start = runs.start;
        while start < runs.end {
            let end = (start + CHUNK).min(runs.end);
            let draws: Vec<Draw> = self.draws(start..end).collect();
            let scenarios = draws
                .par_iter()
                .map(|d| self.scenario(d))
                .collect::<Result<Vec<Scenario>, SweepError>>()?;
            let outcomes: Vec<Outcome> = match backend {
                Backend::Batch | Backend::Auto => {
                    let (mut batch, steps) =
                        backend::batch(start, &scenarios).map_err(SweepError::Batch)?;
                    #[allow(
                        clippy::cast_precision_loss,
                        clippy::cast_possible_truncation,
                        clippy::cast_sign_loss
                    )]
                    backend::fly_batch(&mut batch, steps, &|f| {
                        progress(start + ((end - start) as f64 * f) as u64);
                    })
                }
                Backend::Simulation => {
                    let done = std::sync::atomic::AtomicU64::new(start);
                    scenarios
                        .par_iter()
                        .map(|s| {
                            let o = s.simulation().run(s.initial(), &mut ());
                            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                            progress(n);
                            o
                        })
                        .collect()
                }
            };
            rows.extend(
                draws
                    .into_iter()
                    .zip(&outcomes)
                    .map(|(d, o)| Row::new(d, o)),
            );
            start = end;
            progress(start);
        }
        Ok(rows)
    }
}
