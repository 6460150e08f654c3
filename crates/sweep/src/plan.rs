//! A sweep's plan: its runs, their seeds and drawn values, and their
//! flight over any range of runs.

use core::ops::Range;

use quatcopter_core::sim::Outcome;
use quatcopter_scenario::{Scenario, ScenarioError, Setting};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use toml::Value;

use crate::engine::{self, Engine};
use crate::error::SweepError;
use crate::table::Row;
use crate::vary::{Mode, Vary};

/// The random stream the draws use (the physics' own sources use other
/// stream ids, so the draws never shift a run's noise).
pub const SWEEP_STREAM: u64 = 0x0053_5745_4550; // "SWEEP" in ASCII

/// Default most runs a sweep may have (`--max-runs` raises it).
pub const MAX_RUNS: u64 = 1_000_000;

/// Runs flown (and held as scenarios) at a time: memory stays bounded
/// whatever the number of runs.
pub const CHUNK: u64 = 1024;

/// What run `run` flies with: its seed and the value (or factor) drawn for
/// each spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Run index.
    pub run: u64,
    /// Its `sim.seed`: the scenario's plus `run` (wrapping).
    pub seed: u64,
    /// One per spec, in order.
    pub values: Vec<f64>,
}

/// A sweep of one scenario, ready to fly: see the crate docs.
#[derive(Debug, Clone)]
pub struct Plan {
    base: Scenario,
    vary: Vec<Vary>,
    /// For each `*=` spec, the scenario's value at its key.
    scaled: Vec<Option<Value>>,
    runs: u64,
    sensing: bool,
}

/// `value` (a number or an array of them) times `factor`.
fn scale(value: &Value, factor: f64) -> Option<Value> {
    #[allow(clippy::cast_precision_loss)]
    match value {
        Value::Float(x) => Some(Value::Float(x * factor)),
        Value::Integer(i) => Some(Value::Float(*i as f64 * factor)),
        Value::Array(items) => items
            .iter()
            .map(|x| scale(x, factor))
            .collect::<Option<Vec<_>>>()
            .map(Value::Array),
        _ => None,
    }
}

impl Plan {
    /// The sweep of `base` over `runs` runs (at most `max_runs`) with the
    /// specs `vary`. Run 0's scenario is built here, so a spec whose key the
    /// format lacks is named before anything flies.
    ///
    /// # Errors
    /// [`SweepError::Runs`] for 0 runs or more than `max_runs`;
    /// [`SweepError::Key`] for a spec whose key the format does not have
    /// (with the closest that it has) or that scales a value that is not a
    /// number; [`SweepError::Run`] when run 0 does not validate.
    pub fn new(
        base: Scenario,
        vary: Vec<Vary>,
        runs: u64,
        max_runs: u64,
    ) -> Result<Self, SweepError> {
        if runs == 0 {
            return Err(SweepError::Runs("--runs must be at least 1".to_owned()));
        }
        if runs > max_runs {
            return Err(SweepError::Runs(format!(
                "--runs {runs} is above the limit of {max_runs} runs (`--max-runs` raises it)"
            )));
        }
        let key_error = |v: &Vary, e: ScenarioError| SweepError::Key {
            spec: v.spec(),
            why: format!("`{}`: {}", v.key, e.message),
        };
        let mut scaled = Vec::with_capacity(vary.len());
        for v in &vary {
            base.check_key(&v.key).map_err(|e| key_error(v, e))?;
            scaled.push(match v.mode {
                Mode::Set => None,
                Mode::Scale => {
                    let value = base.get(&v.key).map_err(|e| key_error(v, e))?;
                    if scale(&value, 1.0).is_none() {
                        return Err(SweepError::Key {
                            spec: v.spec(),
                            why: format!(
                                "`{}` is {value}, not a number or an array of numbers, so it cannot be scaled",
                                v.key
                            ),
                        });
                    }
                    Some(value)
                }
            });
        }
        let mut plan = Self {
            base,
            vary,
            scaled,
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
        &self.base
    }

    /// The specs.
    #[must_use]
    pub fn vary(&self) -> &[Vary] {
        &self.vary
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
        let mut rng = ChaCha8Rng::seed_from_u64(self.base.seed());
        rng.set_stream(SWEEP_STREAM);
        let per_run = self.vary.iter().filter(|v| v.draws()).count() as u128;
        // One u64 (two 32-bit words) per draw.
        rng.set_word_pos(2 * per_run * u128::from(runs.start));
        runs.map(move |run| Draw {
            run,
            seed: self.base.seed().wrapping_add(run),
            values: self
                .vary
                .iter()
                .map(|v| {
                    if v.draws() {
                        rng.random_range(v.low..=v.high)
                    } else {
                        v.low
                    }
                })
                .collect(),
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
            .vary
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
    /// key set (through [`Scenario::with_seed`]: typed, validated as a
    /// file would be).
    ///
    /// # Errors
    /// [`SweepError::Run`] naming the run, the drawn values and the key
    /// (with the spec that drew it).
    pub fn scenario(&self, draw: &Draw) -> Result<Scenario, SweepError> {
        let settings: Vec<(&str, Setting)> = self
            .vary
            .iter()
            .zip(&self.scaled)
            .zip(&draw.values)
            .map(|((v, base), x)| {
                let value = match base {
                    Some(b) => scale(b, *x).unwrap_or(Value::Float(*x)),
                    None => Value::Float(*x),
                };
                (v.key.as_str(), Setting(value))
            })
            .collect();
        self.base.with_seed(draw.seed, &settings).map_err(|error| {
            let spec = error.key.as_deref().and_then(|k| {
                self.vary
                    .iter()
                    .find(|v| k == v.key || k.starts_with(&format!("{}[", v.key)))
            });
            let error = match spec {
                Some(v) => error.context(&format!("drawn by --vary `{}`", v.spec())),
                None => error,
            };
            SweepError::Run {
                what: self.what(draw),
                error: Box::new(error),
            }
        })
    }

    /// Validates every run and picks the engine: `Simulation` as asked;
    /// `Batch` when every run can fly in it (else an error naming the run
    /// and the setting); `Auto` gives `Batch` when every run can, else
    /// `Simulation`. The runs are built in chunks of [`CHUNK`] and dropped:
    /// nothing is held for the whole sweep. `progress` gets the runs
    /// checked so far.
    ///
    /// # Errors
    /// [`SweepError::Run`] for the first run that does not validate,
    /// [`SweepError::Batch`] when `Batch` cannot fly a run.
    pub fn engine(
        &self,
        requested: Engine,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Engine, SweepError> {
        let first = self.scenario(&self.draw(0))?;
        let clock = engine::clock_of(&first);
        let mut batch: Result<(), String> = Ok(());
        let mut start = 0;
        while start < self.runs {
            let end = (start + CHUNK).min(self.runs);
            let draws: Vec<Draw> = self.draws(start..end).collect();
            let check = requested != Engine::Simulation && batch.is_ok();
            let verdicts: Vec<Result<Result<(), String>, SweepError>> = draws
                .par_iter()
                .map(|d| {
                    let s = self.scenario(d)?;
                    Ok(if check {
                        engine::batch_spec(d.run, &s, clock).map(|_| ())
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
            if requested == Engine::Batch
                && let Err(why) = &batch
            {
                return Err(SweepError::Batch(why.clone()));
            }
            start = end;
            progress(start);
        }
        Ok(match (requested, batch) {
            (Engine::Simulation, _) | (Engine::Auto, Err(_)) => Engine::Simulation,
            _ => Engine::Batch,
        })
    }

    /// Flies `runs` with `engine` (`Batch` or `Simulation`, as
    /// [`Plan::engine`] picked it; `Auto` picks it here) and gives their
    /// rows, in run order: exactly the rows the whole sweep gives for those
    /// runs, so chunks flown apart (on other machines) assemble the same
    /// table. Runs fly [`CHUNK`] at a time; `progress` gets the runs done
    /// so far (fractions of a batch chunk included).
    ///
    /// # Errors
    /// As [`Plan::scenario`] and [`Plan::engine`].
    pub fn fly(
        &self,
        runs: Range<u64>,
        engine: Engine,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Row>, SweepError> {
        let engine = match engine {
            Engine::Auto => self.engine(Engine::Auto, &|_| {})?,
            e => e,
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
            let outcomes: Vec<Outcome> = match engine {
                Engine::Batch | Engine::Auto => {
                    let (mut batch, steps) =
                        engine::batch(start, &scenarios).map_err(SweepError::Batch)?;
                    #[allow(
                        clippy::cast_precision_loss,
                        clippy::cast_possible_truncation,
                        clippy::cast_sign_loss
                    )]
                    engine::fly_batch(&mut batch, steps, &|f| {
                        progress(start + ((end - start) as f64 * f) as u64);
                    })
                }
                Engine::Simulation => {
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
