//! `quatcopter sweep`: a Monte Carlo study of one scenario.
//!
//! Run `i` (0-based) of `N` flies the scenario with `sim.seed = seed + i`
//! (wrapping), so every random source of the run (wind, sensor noise)
//! differs from run to run, and with each `--vary` key drawn uniformly from
//! its range. The draws come from their own stream (ChaCha8, seeded with the
//! scenario's `sim.seed`, stream [`SWEEP_STREAM`]), in run order, before any
//! run starts: the table is the same whatever the number of cores.
//!
//! A `--vary` spec is `KEY=LO..HI` (set the number at `KEY` to a value in
//! `[LO, HI]`) or `KEY*=LO..HI` (scale the number, or every number of the
//! array, at `KEY` by a factor in `[LO, HI]`: `vehicle.inertia*=0.9..1.1`).
//! Keys are the scenario's, resolved with every default filled in, as
//! `quatcopter check` prints them. Every run's scenario is validated before
//! the first one flies; one that does not validate stops the sweep with the
//! run, the drawn values and the message, and nothing is written.
//!
//! Writes into DIR (default `runs/<scenario>-sweep/`):
//! - `sweep.csv`: one row per run: `run, seed`, one column per `--vary` key
//!   (the value it was given; for `*=` the factor, named `KEY*`), `status`,
//!   `rms_position_error, max_position_error, final_position_error` (m),
//!   `max_tilt` (rad), `min_altitude` (m), `simulated_time` (s); with
//!   `[sensors]` also `rms_position_estimate_error` (m) and
//!   `max_attitude_estimate_error` (rad).
//!   Byte-identical for the same scenario, N and specs.
//! - `sweep.json`: the study in aggregate: runs, failures by status, and for
//!   each metric over the runs that completed `mean, std, min, p05, p50,
//!   p95, max`; plus the engine and the wall time.
//!
//! Engines (`--engine`, `engine.rs`): `batch` flies all the runs together
//! in the batch engine ([`quatcopter_core::batch`]: the runs in SIMD lanes,
//! blocks of lanes over the cores), `simulation` flies each run by
//! `Simulation::run`, the runs over the cores. The batch flies every
//! simulation but a block-diagram scheme (`quatcopter_core::batch::flies`)
//! and needs one `sim.dt` and duration for all runs; `auto` (the default)
//! uses it when every run qualifies and `simulation` otherwise; `batch` with
//! a run that does not qualify is an error naming the run and the setting.
//! Both engines write the same table, bit for bit (each vehicle of the
//! batch runs its single run's code; `tests/sweep_engine.rs`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use quatcopter_core::sim::Outcome;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use toml::{Table, Value};

use crate::cli::Engine;
use crate::error::CliError;
use crate::output::write_atomic;
use crate::progress::Progress;

mod engine;

/// The random stream the parameter draws use (the physics' own sources use
/// other stream ids, so the draws never shift a run's noise).
pub const SWEEP_STREAM: u64 = 0x0053_5745_4550; // "SWEEP" in ASCII

/// How a `--vary` spec changes its key.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// `KEY=LO..HI`: the value itself.
    Set,
    /// `KEY*=LO..HI`: a factor on the scenario's value.
    Scale,
}

/// One `--vary` spec.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    pub key: String,
    pub mode: Mode,
    pub low: f64,
    pub high: f64,
}

impl Vary {
    /// Parses `KEY=LO..HI` or `KEY*=LO..HI`.
    pub fn parse(spec: &str) -> Result<Self, CliError> {
        let bad = |why: &str| {
            CliError::Sweep(format!(
                "--vary `{spec}`: {why} (expected KEY=LO..HI or KEY*=LO..HI, e.g. vehicle.mass=0.9..1.1)"
            ))
        };
        let (lhs, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let (key, mode) = match lhs.strip_suffix('*') {
            Some(k) => (k, Mode::Scale),
            None => (lhs, Mode::Set),
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(bad("the key is empty"));
        }
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| bad("no `..` in the range"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("`{}` is not a finite number", s.trim())))
        };
        let (low, high) = (num(lo)?, num(hi)?);
        if low > high {
            return Err(bad("LO is larger than HI"));
        }
        Ok(Self {
            key: key.to_owned(),
            mode,
            low,
            high,
        })
    }

    /// The `sweep.csv` column: the key, with `*` for a factor.
    fn column(&self) -> String {
        match self.mode {
            Mode::Set => self.key.clone(),
            Mode::Scale => format!("{}*", self.key),
        }
    }

    /// Applies the drawn `value` to the scenario table.
    fn apply(&self, table: &mut Table, value: f64) -> Result<(), String> {
        let mut parts = self.key.split('.').peekable();
        let mut t = table;
        loop {
            let part = parts.next().unwrap_or_default();
            if parts.peek().is_none() {
                return match (self.mode, t.get_mut(part)) {
                    (Mode::Set, slot) => {
                        if let Some(old) = &slot
                            && !matches!(old, Value::Float(_) | Value::Integer(_))
                        {
                            return Err(format!("`{}` is not a number", self.key));
                        }
                        t.insert(part.to_owned(), Value::Float(value));
                        Ok(())
                    }
                    (Mode::Scale, Some(v)) => scale(v, value).then_some(()).ok_or_else(|| {
                        format!("`{}` is not a number or an array of numbers", self.key)
                    }),
                    (Mode::Scale, None) => {
                        Err(format!("the scenario has no key `{}` to scale", self.key))
                    }
                };
            }
            t = match t
                .entry(part.to_owned())
                .or_insert_with(|| Value::Table(Table::new()))
            {
                Value::Table(inner) => inner,
                _ => return Err(format!("`{part}` in `{}` is not a table", self.key)),
            };
        }
    }
}

/// Multiplies a number, or every number of an array, by `factor`.
fn scale(v: &mut Value, factor: f64) -> bool {
    match v {
        Value::Float(x) => {
            *x *= factor;
            true
        }
        #[allow(clippy::cast_precision_loss)]
        Value::Integer(i) => {
            *v = Value::Float(*i as f64 * factor);
            true
        }
        Value::Array(items) => items.iter_mut().all(|x| scale(x, factor)),
        _ => false,
    }
}

/// One run of the study.
struct RunResult {
    seed: u64,
    values: Vec<f64>,
    outcome: Outcome,
}

pub fn sweep(
    scenario: &str,
    runs: u64,
    vary: &[String],
    out: Option<&Path>,
    quiet: bool,
    engine: Engine,
) -> Result<ExitCode, CliError> {
    if runs == 0 {
        return Err(CliError::Sweep("--runs must be at least 1".to_owned()));
    }
    let vary = vary
        .iter()
        .map(|s| Vary::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let source = super::load(scenario)?;
    let base = quatcopter_scenario::parse(&source.text, &source.label)?;
    // Every default filled in, so `*=` finds each key.
    let resolved: Table = toml::from_str(&base.raw.to_toml()).map_err(|e| {
        CliError::Sweep(format!(
            "{}: cannot re-read the resolved scenario: {e}",
            source.label
        ))
    })?;

    let mut rng = ChaCha8Rng::seed_from_u64(base.seed);
    rng.set_stream(SWEEP_STREAM);
    let mut planned = Vec::with_capacity(usize::try_from(runs).unwrap_or(0));
    for i in 0..runs {
        let seed = base.seed.wrapping_add(i);
        let values: Vec<f64> = vary
            .iter()
            .map(|v| {
                if v.low == v.high {
                    v.low
                } else {
                    rng.random_range(v.low..=v.high)
                }
            })
            .collect();
        let mut table = resolved.clone();
        let sim = table
            .entry("sim")
            .or_insert_with(|| Value::Table(Table::new()));
        if let Value::Table(sim) = sim {
            sim.insert(
                "seed".to_owned(),
                Value::Integer(i64::from_ne_bytes(seed.to_ne_bytes())),
            );
        }
        let what = || {
            let drawn: Vec<String> = vary
                .iter()
                .zip(&values)
                .map(|(v, x)| format!("{} = {x}", v.column()))
                .collect();
            format!(
                "run {i} (seed {seed}{}{})",
                if drawn.is_empty() { "" } else { ", " },
                drawn.join(", ")
            )
        };
        for (v, x) in vary.iter().zip(&values) {
            v.apply(&mut table, *x).map_err(|e| {
                CliError::Sweep(format!("{}: --vary {}: {e}", source.label, v.column()))
            })?;
        }
        let text = toml::to_string(&table)
            .map_err(|e| CliError::Sweep(format!("{}: {}: {e}", source.label, what())))?;
        // Lines in a message refer to the resolved text `quatcopter check` prints.
        let label = format!("{} (resolved, sweep run {i})", source.label);
        let s = quatcopter_scenario::parse(&text, &label)
            .map_err(|e| CliError::Sweep(format!("{}: the scenario is rejected: {e}", what())))?;
        planned.push((seed, values, s));
    }

    // The engine is chosen (or refused) before anything is written; the
    // wall time includes building the batch.
    let start = Instant::now();
    let batch = match engine {
        Engine::Simulation => None,
        Engine::Auto => batch_of(&planned).ok(),
        Engine::Batch => Some(batch_of(&planned).map_err(|why| {
            CliError::Sweep(format!(
                "{}: --engine batch: {why} (--engine simulation or auto flies it)",
                source.label
            ))
        })?),
    };
    let engine = if batch.is_some() {
        "batch"
    } else {
        "simulation"
    };
    let dir: PathBuf = out.map_or_else(
        || Path::new("runs").join(format!("{}-sweep", source.name)),
        Path::to_path_buf,
    );
    std::fs::create_dir_all(&dir).map_err(CliError::write(&dir))?;

    let results: Vec<RunResult> = match batch {
        Some((mut batch, steps)) => planned
            .into_iter()
            .zip(engine::fly(&mut batch, steps, quiet))
            .map(|((seed, values, _), outcome)| RunResult {
                seed,
                values,
                outcome,
            })
            .collect(),
        None => fly_each(planned, quiet),
    };
    let wall_time = start.elapsed().as_secs_f64();

    let csv = table(&vary, &results);
    let stats = Stats::of(&source.label, &base, &vary, &results, engine, wall_time);
    let json =
        serde_json::to_string_pretty(&stats).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    write_atomic(&dir, "sweep.csv", csv.as_bytes())?;
    write_atomic(&dir, "sweep.json", format!("{json}\n").as_bytes())?;

    if !quiet {
        let m = &stats.metrics;
        let f = |s: &Option<Aggregate>| {
            s.as_ref().map_or_else(
                || "-".to_owned(),
                |a| {
                    format!(
                        "mean {:.4}, p50 {:.4}, p95 {:.4}, max {:.4}",
                        a.mean, a.p50, a.p95, a.max
                    )
                },
            )
        };
        println!(
            "{}: {runs} runs in {wall_time:.2} s on {} threads, {engine} engine; {} ok, {} failed",
            source.label,
            rayon::current_num_threads(),
            stats.completed,
            stats.failures.total
        );
        println!("  rms position error (m): {}", f(&m.rms_position_error));
        println!("  max position error (m): {}", f(&m.max_position_error));
        println!("  max tilt (rad):         {}", f(&m.max_tilt));
        println!("  wrote sweep.csv, sweep.json in {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The planned runs as one batch and its steps, or why not (`engine.rs`).
fn batch_of(
    planned: &[(u64, Vec<f64>, quatcopter_scenario::Scenario)],
) -> Result<(quatcopter_core::batch::Batch, u64), String> {
    engine::batch(
        planned
            .iter()
            .map(|(seed, _, s)| (*seed, &s.simulation, s.initial)),
    )
}

/// Each run by `Simulation::run`, the runs over rayon's threads.
fn fly_each(
    planned: Vec<(u64, Vec<f64>, quatcopter_scenario::Scenario)>,
    quiet: bool,
) -> Vec<RunResult> {
    let runs = planned.len() as u64;
    let progress = Mutex::new((Progress::new(runs, quiet), 0_u64));
    let results = planned
        .into_par_iter()
        .map(|(seed, values, s)| {
            let outcome = s.simulation.run(s.initial, &mut ());
            if let Ok(mut p) = progress.lock() {
                p.1 += 1;
                let done = p.1;
                p.0.update(done);
            }
            RunResult {
                seed,
                values,
                outcome,
            }
        })
        .collect();
    if let Ok(p) = progress.into_inner() {
        p.0.finish();
    }
    results
}

/// `sweep.csv`.
fn table(vary: &[Vary], results: &[RunResult]) -> String {
    let mut out = String::from("run,seed");
    for v in vary {
        let _ = write!(out, ",{}", v.column());
    }
    out.push_str(
        ",status,rms_position_error,max_position_error,final_position_error,max_tilt,min_altitude,simulated_time",
    );
    // With sensors, the estimate's error too (absent otherwise: same bytes).
    let sensing = results
        .iter()
        .any(|r| r.outcome.summary.estimation.is_some());
    if sensing {
        out.push_str(",rms_position_estimate_error,max_attitude_estimate_error");
    }
    out.push('\n');
    let num = |x: f64| ryu::Buffer::new().format(x).to_owned();
    let opt = |x: Option<f64>| x.map_or_else(String::new, num);
    for (i, r) in results.iter().enumerate() {
        let s = &r.outcome.summary;
        let _ = write!(out, "{i},{}", r.seed);
        for x in &r.values {
            let _ = write!(out, ",{}", num(*x));
        }
        let _ = write!(
            out,
            ",{},{},{},{},{},{},{}",
            r.outcome.status.name(),
            opt(s.rms_position_error),
            opt(s.max_position_error),
            opt(s.final_position_error),
            num(s.max_tilt),
            num(s.min_altitude),
            num(s.simulated_time)
        );
        if sensing {
            let e = s.estimation.as_ref();
            let _ = write!(
                out,
                ",{},{}",
                opt(e.map(|e| e.rms_position_estimate_error)),
                opt(e.map(|e| e.max_attitude_estimate_error))
            );
        }
        out.push('\n');
    }
    out
}

/// A metric over the completed runs.
#[derive(Debug, Serialize)]
struct Aggregate {
    runs: usize,
    mean: f64,
    std: f64,
    min: f64,
    p05: f64,
    p50: f64,
    p95: f64,
    max: f64,
}

impl Aggregate {
    /// `None` when no value is there.
    #[allow(clippy::cast_precision_loss)]
    fn of(mut v: Vec<f64>) -> Option<Self> {
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = if v.len() > 1 {
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Some(Self {
            runs: v.len(),
            mean,
            std: var.sqrt(),
            min: v[0],
            p05: percentile(&v, 0.05),
            p50: percentile(&v, 0.50),
            p95: percentile(&v, 0.95),
            max: v[v.len() - 1],
        })
    }
}

/// The `p`-quantile of sorted `v` (not empty), linear between ranks.
#[allow(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss
)]
fn percentile(v: &[f64], p: f64) -> f64 {
    let rank = p * (v.len() - 1) as f64;
    let lo = rank.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (v[hi] - v[lo]) * (rank - lo as f64)
}

#[derive(Debug, Serialize)]
struct Metrics {
    rms_position_error: Option<Aggregate>,
    max_position_error: Option<Aggregate>,
    max_tilt: Option<Aggregate>,
    /// With sensors only.
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_position_estimate_error: Option<Aggregate>,
    /// With sensors only.
    #[serde(skip_serializing_if = "Option::is_none")]
    max_attitude_estimate_error: Option<Aggregate>,
}

#[derive(Debug, Serialize)]
struct Failures {
    total: usize,
    /// Failed runs by status name.
    by_status: std::collections::BTreeMap<&'static str, usize>,
    /// The runs (0-based) that failed.
    runs: Vec<usize>,
}

/// `sweep.json`.
#[derive(Debug, Serialize)]
struct Stats<'a> {
    scenario: &'a str,
    runs: usize,
    base_seed: u64,
    vary: &'a [Vary],
    completed: usize,
    failures: Failures,
    /// Over the runs that completed.
    metrics: Metrics,
    /// `"batch"` or `"simulation"`: which engine flew the runs.
    engine: &'static str,
    /// Wall time of the runs, s (all threads).
    wall_time: f64,
    threads: usize,
    quatcopter_version: &'static str,
}

impl<'a> Stats<'a> {
    fn of(
        scenario: &'a str,
        base: &quatcopter_scenario::Scenario,
        vary: &'a [Vary],
        results: &[RunResult],
        engine: &'static str,
        wall_time: f64,
    ) -> Self {
        let ok: Vec<&RunResult> = results
            .iter()
            .filter(|r| r.outcome.status.is_ok())
            .collect();
        let mut by_status = std::collections::BTreeMap::new();
        let mut failed = Vec::new();
        for (i, r) in results.iter().enumerate() {
            if !r.outcome.status.is_ok() {
                *by_status.entry(r.outcome.status.name()).or_insert(0) += 1;
                failed.push(i);
            }
        }
        let metric = |f: fn(&RunResult) -> Option<f64>| {
            Aggregate::of(ok.iter().filter_map(|r| f(r)).collect())
        };
        Self {
            scenario,
            runs: results.len(),
            base_seed: base.seed,
            vary,
            completed: ok.len(),
            failures: Failures {
                total: failed.len(),
                by_status,
                runs: failed,
            },
            metrics: Metrics {
                rms_position_error: metric(|r| r.outcome.summary.rms_position_error),
                max_position_error: metric(|r| r.outcome.summary.max_position_error),
                max_tilt: metric(|r| Some(r.outcome.summary.max_tilt)),
                rms_position_estimate_error: metric(|r| {
                    r.outcome
                        .summary
                        .estimation
                        .map(|e| e.rms_position_estimate_error)
                }),
                max_attitude_estimate_error: metric(|r| {
                    r.outcome
                        .summary
                        .estimation
                        .map(|e| e.max_attitude_estimate_error)
                }),
            },
            engine,
            wall_time,
            threads: rayon::current_num_threads(),
            quatcopter_version: env!("CARGO_PKG_VERSION"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_specs_parse_and_bad_ones_are_named() {
        let v = Vary::parse("vehicle.mass=0.9..1.1").unwrap();
        assert_eq!(
            (v.key.as_str(), v.mode, v.low, v.high),
            ("vehicle.mass", Mode::Set, 0.9, 1.1)
        );
        let v = Vary::parse("vehicle.inertia*=0.8..1.25").unwrap();
        assert_eq!(
            (v.mode, v.column()),
            (Mode::Scale, "vehicle.inertia*".to_owned())
        );
        for bad in [
            "vehicle.mass",
            "vehicle.mass=1",
            "=1..2",
            "a..b=1..2",
            "m=2..1",
            "m=x..2",
            "m=1..inf",
        ] {
            let e = Vary::parse(bad).unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
    }

    #[test]
    fn scaling_and_setting_change_the_table() {
        let mut t: Table =
            toml::from_str("[vehicle]\nmass = 1.0\ninertia = [0.01, 0.02, 0.04]\n").unwrap();
        Vary::parse("vehicle.inertia*=1..1")
            .unwrap()
            .apply(&mut t, 2.0)
            .unwrap();
        Vary::parse("vehicle.mass=0..9")
            .unwrap()
            .apply(&mut t, 1.5)
            .unwrap();
        assert_eq!(t["vehicle"]["mass"].as_float(), Some(1.5));
        let i: Vec<f64> = t["vehicle"]["inertia"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_float().unwrap())
            .collect();
        assert_eq!(i, [0.02, 0.04, 0.08]);
        assert!(
            Vary::parse("vehicle.nope*=1..2")
                .unwrap()
                .apply(&mut t, 1.0)
                .is_err()
        );
        assert!(
            Vary::parse("vehicle.mass.x=1..2")
                .unwrap()
                .apply(&mut t, 1.0)
                .is_err()
        );
    }

    #[test]
    fn percentiles_interpolate_between_ranks() {
        let a = Aggregate::of(vec![4.0, 1.0, 3.0, 2.0, 5.0]).unwrap();
        assert_eq!((a.min, a.p50, a.max, a.mean), (1.0, 3.0, 5.0, 3.0));
        assert!((a.p95 - 4.8).abs() < 1e-12 && (a.p05 - 1.2).abs() < 1e-12);
        assert!((a.std - 2.5_f64.sqrt()).abs() < 1e-12);
        assert!(Aggregate::of(Vec::new()).is_none());
    }
}
