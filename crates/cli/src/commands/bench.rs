//! `quatcopter bench`: how fast the simulator runs on this machine.
//!
//! Every figure is measured [`REPEATS`] times, after one untimed warm-up
//! run, and reported as the median with its spread (the fastest and the
//! slowest run). All of them use the built-in `paper-circle` scenario
//! (dt = 1 ms, 60 s, so 60 000 steps):
//!
//! - **dynamics**: 60 000 RK4 steps of the plant alone, the voltages held at
//!   hover, the state fed back step to step;
//! - **cascade**: 60 000 calls of `Cascade::compute` alone (one reference,
//!   one hovering state, both hidden from the optimiser);
//! - **scheme**: 60 000 calls of `Scheme::compute` alone on the same inputs,
//!   for the built-in `paper-circle-scheme` (the same cascade drawn as the
//!   paper's Fig. 2 from blocks); the budget is 2× the cascade;
//! - **full step**: `Simulation::run` over the whole scenario with a `()`
//!   observer: reference, cascade, RK4 and the run statistics;
//! - **world**: the built-in `paper-circle-turbulence-noisy` (Dryden
//!   turbulence, body drag, virtual sensors and the EKF) for 1 000 vehicles
//!   of about 2 000 steps each, flown by the batch engine, by
//!   `Simulation::run` of each vehicle on rayon's threads, and beside them
//!   the bare batch of `paper-circle` (the same vehicle and circle, no
//!   world), in interleaved rounds: the world batch over the bare batch and
//!   over `Simulation::run` are ratios taken within each round;
//! - **plain kernel** (with `--plain-kernel PATH`): one vehicle's
//!   `Simulation::run` beside the built `shared/bench/plain-kernel` binary,
//!   runs alternating, the ratio per pair (`bench_kernel.rs`);
//! - **end to end**: "file to log", as `quatcopter run` does it: parse the
//!   built-in scenario text, fly it while writing `log.csv` (6 001 rows)
//!   through the same `LogFile`, then write `summary.json`, into a fresh
//!   folder under the system temporary directory (removed afterwards).
//!   `replay.html` and `scenario.toml` are not written.
//!
//! `--json` prints one JSON object on one line instead of the table. Its
//! keys (stable):
//!
//! | key | value |
//! |---|---|
//! | `machine` | `{"cpus": logical CPUs available, "os": "linux"…, "arch": "x86_64"…}` |
//! | `quatcopter_version` | the version that measured |
//! | `repeats` | timed runs behind every figure |
//! | `steps` | steps per run (60 000) |
//! | `simulated_time_s` | simulated time of the scenario, s (60) |
//! | `dynamics_steps_per_s` | `{"median", "min", "max"}`: RK4 plant steps per second |
//! | `cascade_steps_per_s` | `{"median", "min", "max"}`: cascade computations per second |
//! | `scheme_steps_per_s` | `{"median", "min", "max"}`: `paper-circle-scheme` scheme computations per second |
//! | `scheme_cost_ratio` | median cascade rate over median scheme rate (the scheme's cost per step in cascades) |
//! | `full_step_steps_per_s` | `{"median", "min", "max"}`: full steps per second |
//! | `paper_circle_end_to_end_ms` | `{"median", "min", "max"}`: wall time of parse + run + log.csv + summary.json, ms |
//! | `paper_circle_real_time_factor` | `{"median", "min", "max"}`: simulated time over that wall time |
//! | `paper_circle_log_rows` | rows written to log.csv |
//! | `batch` | the batch engine's figures: see `bench_batch.rs` for its keys |
//! | `world` | the turbulent, noisy circle three ways, interleaved: see `bench_batch.rs` |
//! | `plain_kernel` | with `--plain-kernel PATH`: one vehicle beside the plain kernel, interleaved (see `bench_kernel.rs`); `null` without |
//!
//! `min` and `max` are the extremes of the runs in the key's own unit (so
//! the slowest run gives the `min` steps per second).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::nalgebra::{Vector3, Vector4};
use quatcopter_core::sim::Controller;
use quatcopter_core::sim::Sample;
use quatcopter_scenario::Scenario;
use serde::Serialize;

use crate::error::CliError;
use crate::output::log::{self, LogFile};
use crate::output::summary::SummaryFile;
use crate::output::write_atomic;

/// Timed runs behind every figure.
pub const REPEATS: usize = 7;

/// The scenario every figure uses.
const SCENARIO: &str = "paper-circle";

/// The same cascade as a scheme, for the scheme figure.
const SCHEME_SCENARIO: &str = "paper-circle-scheme";

/// A figure over several runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    /// The median (the mean of the middle two for an even count), minimum
    /// and maximum of `values` (not empty).
    pub(super) fn of(values: &[f64]) -> Self {
        assert!(!values.is_empty(), "no runs to summarise");
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Self {
            median,
            min: v[0],
            max: v[n - 1],
        }
    }
}

/// Where the figures were measured.
#[derive(Debug, Clone, Serialize)]
pub struct Machine {
    pub cpus: usize,
    pub os: &'static str,
    pub arch: &'static str,
}

impl Machine {
    fn this() -> Self {
        Self {
            cpus: std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
            os: std::env::consts::OS,
            arch: std::env::consts::ARCH,
        }
    }
}

/// Everything `quatcopter bench` reports (the `--json` object).
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub machine: Machine,
    pub quatcopter_version: &'static str,
    pub repeats: usize,
    pub steps: u64,
    pub simulated_time_s: f64,
    pub dynamics_steps_per_s: Spread,
    pub cascade_steps_per_s: Spread,
    pub scheme_steps_per_s: Spread,
    pub scheme_cost_ratio: f64,
    pub full_step_steps_per_s: Spread,
    pub paper_circle_end_to_end_ms: Spread,
    pub paper_circle_real_time_factor: Spread,
    pub paper_circle_log_rows: u64,
    /// `None` only in the short runs of the tests.
    pub batch: Option<super::bench_batch::BatchReport>,
    /// `None` only in the short runs of the tests.
    pub world: Option<super::bench_batch::WorldFigure>,
    /// With `--plain-kernel`.
    pub plain_kernel: Option<super::bench_kernel::KernelFigure>,
}

pub fn bench(json: bool, plain_kernel: Option<&Path>) -> Result<ExitCode, CliError> {
    let text = crate::builtin::get(SCENARIO).expect("paper-circle is built in");
    let s = quatcopter_scenario::parse(text, &format!("{SCENARIO} (built-in)"))?;
    // The kernel first: a bad path fails before the long measurements.
    let kernel = plain_kernel
        .map(|path| {
            super::bench_kernel::measure(
                &s,
                path,
                super::bench_kernel::STEPS,
                super::bench_kernel::PAIRS,
            )
        })
        .transpose()?;
    let mut report = measure(text, REPEATS)?;
    report.plain_kernel = kernel;
    report.batch = Some(super::bench_batch::measure_default(&s)?);
    report.world = Some(super::bench_batch::measure_world_default(&s)?);
    if json {
        let line =
            serde_json::to_string(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        println!("{line}");
    } else {
        print_table(&report);
    }
    Ok(ExitCode::SUCCESS)
}

/// Measures every figure on scenario `text`, `repeats` timed runs each.
fn measure(text: &str, repeats: usize) -> Result<Report, CliError> {
    assert!(repeats >= 1, "at least one run");
    let label = format!("{SCENARIO} (built-in)");
    let s = quatcopter_scenario::parse(text, &label)?;
    let steps = s.simulation().clock().steps();
    let simulated = s.simulation().clock().duration();

    let per_s = |seconds: &[f64]| {
        let rates: Vec<f64> = seconds.iter().map(|t| steps as f64 / t).collect();
        Spread::of(&rates)
    };
    let dynamics = per_s(&timed(repeats, || dynamics_seconds(&s, steps)));
    let cascade = per_s(&timed(repeats, || cascade_seconds(&s, steps)));
    let full = per_s(&timed(repeats, || full_step_seconds(&s)));
    let scheme_text =
        crate::builtin::get(SCHEME_SCENARIO).expect("the scheme scenario is built in");
    let scheme_scenario = quatcopter_scenario::parse(scheme_text, SCHEME_SCENARIO)?;
    let scheme = per_s(&timed(repeats, || {
        scheme_seconds(&scheme_scenario, &s, steps)
    }));

    let dir = TempDir::new()?;
    let mut walls = Vec::with_capacity(repeats);
    let mut rows = 0;
    // One untimed warm-up, then the timed runs.
    for i in 0..=repeats {
        let run = end_to_end(text, &label, dir.path())?;
        rows = run.rows;
        if i > 0 {
            walls.push(run.seconds);
        }
    }
    let ms: Vec<f64> = walls.iter().map(|t| t * 1e3).collect();
    let factors: Vec<f64> = walls.iter().map(|t| simulated / t).collect();

    Ok(Report {
        machine: Machine::this(),
        quatcopter_version: env!("CARGO_PKG_VERSION"),
        repeats,
        steps,
        simulated_time_s: simulated,
        dynamics_steps_per_s: dynamics,
        cascade_steps_per_s: cascade,
        scheme_cost_ratio: cascade.median / scheme.median,
        scheme_steps_per_s: scheme,
        full_step_steps_per_s: full,
        paper_circle_end_to_end_ms: Spread::of(&ms),
        paper_circle_real_time_factor: Spread::of(&factors),
        paper_circle_log_rows: rows,
        batch: None,
        world: None,
        plain_kernel: None,
    })
}

/// `repeats` timed results of `run` (seconds), after one untimed warm-up.
fn timed(repeats: usize, mut run: impl FnMut() -> f64) -> Vec<f64> {
    black_box(run());
    (0..repeats).map(|_| run()).collect()
}

/// Seconds for `steps` RK4 steps of the plant, voltages held at hover.
fn dynamics_seconds(s: &Scenario, steps: u64) -> f64 {
    let sim = s.simulation();
    let (vehicle, environment) = (&sim.vehicle(), &sim.environment());
    let dt = sim.clock().dt();
    let hover = vehicle.hover_speed(environment.gravity()) / vehicle.motor().idle_speed();
    let input = Input {
        voltages: Vector4::repeat(hover),
    };
    let mut state = s.initial();
    let start = Instant::now();
    for _ in 0..steps {
        let input = black_box(&input);
        state = rk4_step(black_box(&state), dt, |x| {
            derivative(x, input, vehicle, environment)
        });
    }
    let seconds = start.elapsed().as_secs_f64();
    black_box(state);
    seconds
}

/// Seconds for `steps` cascade computations: the reference one second in,
/// the vehicle hovering at the start (both through `black_box`, so nothing
/// is hoisted out of the loop).
fn cascade_seconds(s: &Scenario, steps: u64) -> f64 {
    let sim = s.simulation();
    let reference = sim.trajectory().reference(1.0);
    let state = State {
        velocity_i: Vector3::zeros(),
        ..s.initial()
    };
    let Controller::Preset(cascade) = &sim.controller() else {
        unreachable!("the bench scenario flies the preset cascade")
    };
    let start = Instant::now();
    for _ in 0..steps {
        black_box(cascade.compute(black_box(&reference), black_box(&state)));
    }
    start.elapsed().as_secs_f64()
}

/// Seconds for `steps` computations of the scheme of `scheme` on the inputs
/// of [`cascade_seconds`] (taken from `s`, the preset scenario).
fn scheme_seconds(scheme: &Scenario, s: &Scenario, steps: u64) -> f64 {
    let Some(built) = scheme.simulation().controller().scheme() else {
        unreachable!("{SCHEME_SCENARIO} is a scheme")
    };
    let mut built = built.clone();
    let reference = s.simulation().trajectory().reference(1.0);
    let state = State {
        velocity_i: Vector3::zeros(),
        ..s.initial()
    };
    let start = Instant::now();
    for _ in 0..steps {
        black_box(built.compute(black_box(1.0), black_box(&reference), black_box(&state)));
    }
    start.elapsed().as_secs_f64()
}

/// Seconds for the whole scenario through `Simulation::run`, no observer.
fn full_step_seconds(s: &Scenario) -> f64 {
    let start = Instant::now();
    let outcome = s.simulation().run(black_box(s.initial()), &mut ());
    let seconds = start.elapsed().as_secs_f64();
    black_box(outcome);
    seconds
}

/// One end-to-end run.
struct EndToEnd {
    seconds: f64,
    rows: u64,
}

/// Parses `text`, flies it writing `dir/log.csv` as `quatcopter run` does,
/// then `dir/summary.json`; the wall time covers all of it.
fn end_to_end(text: &str, label: &str, dir: &Path) -> Result<EndToEnd, CliError> {
    let start = Instant::now();
    let s = quatcopter_scenario::parse(black_box(text), label)?;
    let mut log = LogFile::create(dir, &log::columns(s.simulation()))?;
    let loop_start = Instant::now();
    let outcome = s
        .simulation()
        .run(s.initial(), &mut |sample: &Sample<'_>| log.write(sample));
    let loop_time = loop_start.elapsed().as_secs_f64();
    let (_, rows) = log.finish()?;
    let summary = SummaryFile::new(label, &outcome, rows, s.seed(), loop_time);
    let json = serde_json::to_string_pretty(&summary)
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    write_atomic(dir, "summary.json", format!("{json}\n").as_bytes())?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(reason) = summary.stop_reason {
        return Err(CliError::RunFailed(format!(
            "{label}: the benchmark run {}: {reason}",
            outcome.status.name()
        )));
    }
    Ok(EndToEnd { seconds, rows })
}

/// A fresh folder under the system temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> Result<Self, CliError> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let path = std::env::temp_dir().join(format!(
            "quatcopter-bench-{}-{nanos:09}",
            std::process::id()
        ));
        std::fs::create_dir_all(&path).map_err(CliError::write(&path))?;
        Ok(Self(path))
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn print_table(r: &Report) {
    let m = &r.machine;
    println!(
        "quatcopter {} bench on {} {} ({} CPUs): {SCENARIO}, {} steps, median of {} runs [min, max]",
        r.quatcopter_version, m.os, m.arch, m.cpus, r.steps, r.repeats
    );
    let rate = |name: &str, s: &Spread| {
        println!(
            "  {name:<30} {:>7.3} M steps/s [{:.3}, {:.3}]  {:>6.1} ns/step",
            s.median / 1e6,
            s.min / 1e6,
            s.max / 1e6,
            1e9 / s.median
        );
    };
    rate("dynamics (RK4 plant step)", &r.dynamics_steps_per_s);
    rate("cascade (compute)", &r.cascade_steps_per_s);
    rate("scheme (paper-circle-scheme)", &r.scheme_steps_per_s);
    println!(
        "  {:<30} {:>7.2}x the cascade per control step (budget 2x)",
        "scheme cost", r.scheme_cost_ratio
    );
    rate("full step (Simulation::run)", &r.full_step_steps_per_s);
    let ms = &r.paper_circle_end_to_end_ms;
    let f = &r.paper_circle_real_time_factor;
    println!(
        "  {:<30} {:>7.1} ms [{:.1}, {:.1}]  {:.0}x real time [{:.0}, {:.0}], {} log rows",
        "end to end (parse, run, log)",
        ms.median,
        ms.min,
        ms.max,
        f.median,
        f.min,
        f.max,
        r.paper_circle_log_rows
    );
    if let Some(b) = &r.batch {
        super::bench_batch::print(b);
    }
    if let Some(w) = &r.world {
        super::bench_batch::print_world(w);
    }
    if let Some(k) = &r.plain_kernel {
        super::bench_kernel::print(k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in scenario cut to `duration` seconds.
    fn short_scenario(duration: &str) -> String {
        let text = crate::builtin::get(SCENARIO).unwrap();
        let short = text.replace("duration = 60.0", &format!("duration = {duration}"));
        assert_ne!(short, text, "the scenario's duration line moved");
        short
    }

    #[test]
    fn spread_is_median_min_max() {
        let s = Spread::of(&[3.0, 1.0, 2.0, 10.0, 0.5]);
        assert_eq!(
            s,
            Spread {
                median: 2.0,
                min: 0.5,
                max: 10.0
            }
        );
        assert_eq!(Spread::of(&[4.0, 2.0]).median, 3.0);
    }

    #[test]
    fn measures_a_short_run_and_reports_every_key() {
        let text = short_scenario("0.2");
        let r = measure(&text, 3).unwrap();
        assert_eq!(r.steps, 200);
        assert_eq!(r.repeats, 3);
        assert_eq!(r.paper_circle_log_rows, 21);
        for s in [
            r.dynamics_steps_per_s,
            r.cascade_steps_per_s,
            r.scheme_steps_per_s,
            r.full_step_steps_per_s,
            r.paper_circle_end_to_end_ms,
            r.paper_circle_real_time_factor,
        ] {
            assert!(s.min > 0.0 && s.min.is_finite(), "{s:?}");
            assert!(s.min <= s.median && s.median <= s.max, "{s:?}");
        }
        let json: serde_json::Value = serde_json::to_value(&r).unwrap();
        for key in [
            "machine",
            "quatcopter_version",
            "repeats",
            "steps",
            "simulated_time_s",
            "dynamics_steps_per_s",
            "cascade_steps_per_s",
            "scheme_steps_per_s",
            "scheme_cost_ratio",
            "full_step_steps_per_s",
            "paper_circle_end_to_end_ms",
            "paper_circle_real_time_factor",
            "paper_circle_log_rows",
            "batch",
            "world",
            "plain_kernel",
        ] {
            assert!(json.get(key).is_some(), "missing {key}");
        }
        assert!(json["machine"]["cpus"].as_u64().unwrap() >= 1);
        assert!(json["dynamics_steps_per_s"]["median"].is_f64());
    }

    #[test]
    fn end_to_end_writes_the_log_and_summary() {
        let text = short_scenario("0.05");
        let dir = TempDir::new().unwrap();
        let path = dir.path().to_path_buf();
        let run = end_to_end(&text, "test", &path).unwrap();
        assert_eq!(run.rows, 6);
        let log = std::fs::read_to_string(path.join("log.csv")).unwrap();
        assert_eq!(log.lines().count(), 7, "header and 6 rows");
        assert!(path.join("summary.json").is_file());
        drop(dir);
        assert!(!path.exists(), "the temporary folder is removed");
    }
}
