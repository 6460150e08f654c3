//! The batch figures of `quatcopter bench`: many paper-circle vehicles
//! stepped together by `quatcopter_core::batch::Batch`.
//!
//! For each `N` of [`SIZES`], `N` vehicles of the built-in `paper-circle`
//! scenario (the same vehicle, `CascadeConfig::paper()` cascade, circle
//! and dt = 1 ms as `Simulation::run` flies; vehicle `i` starts
//! `i mod 1000` mm further out, so that no two lanes are alike) are built
//! into one batch and stepped by `Batch::run` for about [`WORK`]
//! vehicle-steps (at least [`MIN_STEPS`] steps), on every core rayon finds.
//! One untimed warm-up run, then [`REPEATS`] timed runs, continuing the
//! same flight; the figure is vehicle-steps per second (median, min, max).
//! After the largest batch, the process's peak resident memory (`VmHWM`
//! of `/proc/self/status`, Linux only) is read.
//!
//! `--json` keys, under `batch` (stable):
//!
//! | key | value |
//! |---|---|
//! | `kernel` | the build the CPU runs: `"avx512f"`, `"avx2"` or `"baseline"` |
//! | `lanes` | vehicles per SIMD block |
//! | `threads` | rayon threads |
//! | `bytes_per_vehicle` | the batch's memory per vehicle (its structure of arrays), bytes |
//! | `repeats` | timed runs behind every figure |
//! | `sizes` | one object per `N`: `{"vehicles", "steps", "vehicle_steps_per_s": {"median", "min", "max"}, "ns_per_vehicle_step", "cpu_ns_per_vehicle_step"}`: `ns_per_vehicle_step` is wall time over vehicle-steps at the median, all threads together; `cpu_ns_per_vehicle_step` the median CPU time of all the process's threads per vehicle-step (the cost on one core, whatever else the machine runs; `null` where `/proc` is missing) |
//! | `peak_rss_mib` | peak resident memory of the whole process after the largest batch, MiB (`null` where `/proc` is missing) |
//! | `peak_rss_vehicles` | the `N` of that batch |

use std::hint::black_box;
use std::time::Instant;

use quatcopter_core::batch::{Batch, LANES, VehicleSpec};
use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::sim::{Clock, Outcome};
use quatcopter_scenario::Scenario;
use rayon::prelude::*;
use serde::Serialize;

use super::bench::Spread;
use crate::error::CliError;

/// The batch sizes measured.
pub const SIZES: [usize; 6] = [1, 10, 100, 1_000, 10_000, 100_000];
/// Vehicle-steps per timed run, about.
const WORK: u64 = 2_000_000;
/// Steps per timed run, at least.
const MIN_STEPS: u64 = 10;
/// Timed runs per size.
const REPEATS: usize = 5;

/// One batch size's figure.
#[derive(Debug, Clone, Serialize)]
pub struct SizeFigure {
    pub vehicles: usize,
    pub steps: u64,
    pub vehicle_steps_per_s: Spread,
    pub ns_per_vehicle_step: f64,
    pub cpu_ns_per_vehicle_step: Option<f64>,
}

/// The batch section of the report.
#[derive(Debug, Clone, Serialize)]
pub struct BatchReport {
    pub kernel: &'static str,
    pub lanes: usize,
    pub threads: usize,
    pub bytes_per_vehicle: usize,
    pub repeats: usize,
    pub sizes: Vec<SizeFigure>,
    pub peak_rss_mib: Option<f64>,
    pub peak_rss_vehicles: usize,
}

/// `n` vehicles of scenario `s`, vehicle `i` starting `i mod 1000` mm
/// further out along x.
fn specs(s: &Scenario, n: usize) -> Result<Vec<VehicleSpec>, CliError> {
    let base =
        VehicleSpec::from_simulation(s.simulation(), s.initial(), s.seed()).map_err(bench_error)?;
    Ok((0..n)
        .map(|i| {
            let mut spec = base.clone();
            spec.initial.position_i += Vector3::new(1e-3 * (i % 1000) as f64, 0.0, 0.0);
            spec.seed = s.seed().wrapping_add(i as u64);
            spec
        })
        .collect())
}

fn bench_error(e: impl std::fmt::Display) -> CliError {
    CliError::RunFailed(format!("batch benchmark: {e}"))
}

/// Measures every size of `sizes`, `repeats` timed runs of about `work`
/// vehicle-steps each.
pub fn measure(
    s: &Scenario,
    sizes: &[usize],
    work: u64,
    repeats: usize,
) -> Result<BatchReport, CliError> {
    let dt = s.simulation().clock().dt();
    let mut figures = Vec::with_capacity(sizes.len());
    for &n in sizes {
        let mut batch = Batch::new(dt, &specs(s, n)?).map_err(bench_error)?;
        let steps = (work / n as u64).max(MIN_STEPS);
        let mut rates = Vec::with_capacity(repeats);
        let mut cpu = Vec::with_capacity(repeats);
        for i in 0..=repeats {
            let cpu_start = process_cpu_ns();
            let start = Instant::now();
            batch.run(black_box(steps));
            let seconds = start.elapsed().as_secs_f64();
            let cpu_end = process_cpu_ns();
            if i > 0 {
                let vehicle_steps = (n as u64 * steps) as f64;
                rates.push(vehicle_steps / seconds);
                if let (Some(a), Some(b)) = (cpu_start, cpu_end) {
                    cpu.push(b.saturating_sub(a) as f64 / vehicle_steps);
                }
            }
        }
        black_box(batch.state(0));
        if !batch.status(n - 1).is_ok() {
            return Err(bench_error(format!(
                "vehicle {} of {n} stopped: {:?}",
                n - 1,
                batch.status(n - 1)
            )));
        }
        let spread = Spread::of(&rates);
        figures.push(SizeFigure {
            vehicles: n,
            steps,
            ns_per_vehicle_step: 1e9 / spread.median,
            cpu_ns_per_vehicle_step: (cpu.len() == rates.len()).then(|| Spread::of(&cpu).median),
            vehicle_steps_per_s: spread,
        });
    }
    Ok(BatchReport {
        kernel: Batch::kernel().name(),
        lanes: LANES,
        threads: Batch::threads(),
        bytes_per_vehicle: Batch::bytes_per_vehicle(),
        repeats,
        sizes: figures,
        peak_rss_mib: peak_rss_mib(),
        peak_rss_vehicles: sizes.iter().copied().max().unwrap_or(0),
    })
}

/// The world's scenario of [`measure_world`]: Dryden turbulence, drag,
/// sensors and the EKF.
pub const WORLD_SCENARIO: &str = "paper-circle-turbulence-noisy";
/// Its vehicles.
pub const WORLD_VEHICLES: usize = 1_000;

/// The world figure: the same vehicles flown by the batch and by
/// `Simulation::run`, one run per vehicle over the cores, beside the bare
/// batch of the same vehicles without the world, in rounds.
///
/// `--json` keys, under `world` (stable): `scenario`
/// (`"paper-circle-turbulence-noisy"`), `bare_scenario` (`"paper-circle"`:
/// the same vehicle and circle without turbulence, drag, sensors and EKF),
/// `vehicles`, `steps`, `batch_vehicle_steps_per_s`,
/// `bare_batch_vehicle_steps_per_s`, `single_vehicle_steps_per_s`
/// (`{"median", "min", "max"}` over the rounds), `world_over_bare`
/// (`{"median", "min", "max"}` of each round's world batch over its bare
/// batch), `batch_over_single` (the median of each round's world batch
/// over its `Simulation::run`) and `batch_over_single_rounds` (their
/// `{"median", "min", "max"}`).
#[derive(Debug, Clone, Serialize)]
pub struct WorldFigure {
    pub scenario: &'static str,
    pub bare_scenario: &'static str,
    pub vehicles: usize,
    pub steps: u64,
    pub batch_vehicle_steps_per_s: Spread,
    pub bare_batch_vehicle_steps_per_s: Spread,
    pub single_vehicle_steps_per_s: Spread,
    pub world_over_bare: Spread,
    pub batch_over_single: f64,
    pub batch_over_single_rounds: Spread,
}

/// `n` vehicles of scenario `s` (as [`specs`]) flown `steps` steps, about
/// `work / n`, in `repeats` timed rounds after a warm-up. Each round flies
/// them once by one batch (continuing its flight from round to round), once
/// by `Simulation::run` of each vehicle's own simulation
/// ([`VehicleSpec::simulation`], its clock cut to `steps`; the runs shared
/// over rayon's threads, each from the start), and `n` vehicles of the bare
/// scenario `bare` once by a batch, the three in an order that turns from
/// round to round: a machine whose speed drifts, or that others share,
/// slows the three alike, and the ratios are taken within each round.
pub fn measure_world(
    bare: &Scenario,
    s: &Scenario,
    name: &'static str,
    n: usize,
    work: u64,
    repeats: usize,
) -> Result<WorldFigure, CliError> {
    let clock = s.simulation().clock();
    let dt = clock.dt();
    let steps = (work / n as u64).max(MIN_STEPS);
    let bare_specs = specs(bare, n)?;
    let specs = specs(s, n)?;
    let vehicle_steps = (n as u64 * steps) as f64;

    let mut batch = Batch::new(dt, &specs).map_err(bench_error)?;
    let mut bare_batch =
        Batch::new(bare.simulation().clock().dt(), &bare_specs).map_err(bench_error)?;
    let log_rate = 1.0 / (clock.log_every() as f64 * dt);
    let short = Clock::new(dt, steps as f64 * dt, log_rate, None).map_err(bench_error)?;
    let simulations = specs
        .iter()
        .map(|spec| spec.simulation(short))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bench_error)?;
    let fly = || -> Result<f64, CliError> {
        let start = Instant::now();
        let outcomes: Vec<Outcome> = simulations
            .par_iter()
            .zip(&specs)
            .map(|(sim, spec)| sim.run(black_box(spec.initial), &mut ()))
            .collect();
        let seconds = start.elapsed().as_secs_f64();
        if let Some((v, o)) = outcomes.iter().enumerate().find(|(_, o)| !o.status.is_ok()) {
            return Err(bench_error(format!(
                "{name}: run {v} of {n} stopped: {}",
                o.status.name()
            )));
        }
        black_box(outcomes);
        Ok(seconds)
    };
    let run = |b: &mut Batch| {
        let start = Instant::now();
        b.run(black_box(steps));
        start.elapsed().as_secs_f64()
    };
    let (mut world, mut plain, mut single) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..=repeats {
        let mut t = [0.0; 3];
        for k in 0..3 {
            match (round + k) % 3 {
                0 => t[0] = run(&mut batch),
                1 => t[1] = run(&mut bare_batch),
                _ => t[2] = fly()?,
            }
        }
        if round > 0 {
            world.push(vehicle_steps / t[0]);
            plain.push(vehicle_steps / t[1]);
            single.push(vehicle_steps / t[2]);
        }
    }
    for (b, what) in [(&batch, name), (&bare_batch, "the bare batch")] {
        if let Some(v) = (0..n).find(|&v| !b.status(v).is_ok()) {
            return Err(bench_error(format!(
                "{what}: batch vehicle {v} of {n} stopped: {:?}",
                b.status(v)
            )));
        }
    }
    let over_bare: Vec<f64> = world.iter().zip(&plain).map(|(w, b)| w / b).collect();
    let over_single: Vec<f64> = world.iter().zip(&single).map(|(w, s)| w / s).collect();
    let rounds = Spread::of(&over_single);
    Ok(WorldFigure {
        scenario: name,
        bare_scenario: BARE_SCENARIO,
        vehicles: n,
        steps,
        batch_vehicle_steps_per_s: Spread::of(&world),
        bare_batch_vehicle_steps_per_s: Spread::of(&plain),
        single_vehicle_steps_per_s: Spread::of(&single),
        world_over_bare: Spread::of(&over_bare),
        batch_over_single: rounds.median,
        batch_over_single_rounds: rounds,
    })
}

/// The bare scenario beside the world's: the same vehicle and circle.
pub const BARE_SCENARIO: &str = "paper-circle";

/// The world figure at its defaults: [`WORLD_VEHICLES`] vehicles of
/// [`WORLD_SCENARIO`], beside as many of `bare` ([`BARE_SCENARIO`]).
pub fn measure_world_default(bare: &Scenario) -> Result<WorldFigure, CliError> {
    let text = crate::builtin::get(WORLD_SCENARIO).expect("the world scenario is built in");
    let s = quatcopter_scenario::parse(text, &format!("{WORLD_SCENARIO} (built-in)"))?;
    measure_world(bare, &s, WORLD_SCENARIO, WORLD_VEHICLES, WORK, REPEATS)
}

/// Prints the world figure.
pub fn print_world(w: &WorldFigure) {
    let line = |name: &str, s: &Spread| {
        println!(
            "    {name:<32} {:>7.2} M vehicle-steps/s [{:.2}, {:.2}]  {:>6.1} ns/vehicle-step",
            s.median / 1e6,
            s.min / 1e6,
            s.max / 1e6,
            1e9 / s.median
        );
    };
    let ratio = |name: &str, s: &Spread, goal: &str| {
        println!(
            "    {name:<32} {:>7.2}x [{:.2}, {:.2}]  (goal >= {goal})",
            s.median, s.min, s.max
        );
    };
    println!(
        "  {} (Dryden, drag, sensors + EKF), N = {}, {} steps, {REPEATS} interleaved rounds, median [min, max]:",
        w.scenario, w.vehicles, w.steps
    );
    line("world batch (Batch::run)", &w.batch_vehicle_steps_per_s);
    line(
        &format!("bare batch ({})", w.bare_scenario),
        &w.bare_batch_vehicle_steps_per_s,
    );
    line(
        "world, Simulation::run on rayon",
        &w.single_vehicle_steps_per_s,
    );
    ratio("world batch over bare batch", &w.world_over_bare, "0.4");
    ratio(
        "world batch over Simulation::run",
        &w.batch_over_single_rounds,
        "3",
    );
}

/// CPU time of every thread of this process so far, ns (the first field of
/// each `/proc/self/task/*/schedstat`, Linux only).
fn process_cpu_ns() -> Option<u64> {
    let mut total = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

/// `VmHWM` of `/proc/self/status`, MiB.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// The batch figures at the default sizes.
pub fn measure_default(s: &Scenario) -> Result<BatchReport, CliError> {
    measure(s, &SIZES, WORK, REPEATS)
}

pub fn print(b: &BatchReport) {
    println!(
        "  batch (Batch::run, {} kernel, {} lanes, {} threads, {} bytes/vehicle), median of {} runs [min, max]:",
        b.kernel, b.lanes, b.threads, b.bytes_per_vehicle, b.repeats
    );
    for f in &b.sizes {
        let s = &f.vehicle_steps_per_s;
        let cpu = f
            .cpu_ns_per_vehicle_step
            .map_or(String::new(), |c| format!(", {c:.1} CPU-ns"));
        println!(
            "    N = {:<7} {:>7.2} M vehicle-steps/s [{:.2}, {:.2}]  {:>6.1} ns/vehicle-step{cpu}  ({} steps)",
            f.vehicles,
            s.median / 1e6,
            s.min / 1e6,
            s.max / 1e6,
            f.ns_per_vehicle_step,
            f.steps
        );
    }
    match b.peak_rss_mib {
        Some(m) => println!(
            "    peak memory (VmHWM) after {} vehicles: {m:.1} MiB",
            b.peak_rss_vehicles
        ),
        None => println!("    peak memory: not available on this system"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_the_world_both_ways_and_reports_every_key() {
        let text = crate::builtin::get(WORLD_SCENARIO).unwrap();
        let s = quatcopter_scenario::parse(text, WORLD_SCENARIO).unwrap();
        let bare = crate::builtin::get(BARE_SCENARIO).unwrap();
        let bare = quatcopter_scenario::parse(bare, BARE_SCENARIO).unwrap();
        let w = measure_world(&bare, &s, WORLD_SCENARIO, 9, 900, 2).unwrap();
        assert_eq!((w.vehicles, w.steps), (9, 100));
        for r in [
            w.batch_vehicle_steps_per_s,
            w.bare_batch_vehicle_steps_per_s,
            w.single_vehicle_steps_per_s,
            w.world_over_bare,
            w.batch_over_single_rounds,
        ] {
            assert!(
                r.min > 0.0 && r.min <= r.median && r.median <= r.max,
                "{r:?}"
            );
        }
        assert!(w.batch_over_single > 0.0 && w.batch_over_single.is_finite());
        let json = serde_json::to_value(&w).unwrap();
        for key in [
            "scenario",
            "bare_scenario",
            "vehicles",
            "steps",
            "batch_vehicle_steps_per_s",
            "bare_batch_vehicle_steps_per_s",
            "single_vehicle_steps_per_s",
            "world_over_bare",
            "batch_over_single",
            "batch_over_single_rounds",
        ] {
            assert!(json.get(key).is_some(), "missing {key}");
        }
    }

    #[test]
    fn measures_small_batches_and_reports_every_key() {
        let text = crate::builtin::get("paper-circle").unwrap();
        let s = quatcopter_scenario::parse(text, "paper-circle").unwrap();
        let b = measure(&s, &[1, 9], 900, 2).unwrap();
        assert_eq!(b.sizes.len(), 2);
        assert_eq!(b.sizes[0].steps, 900);
        assert_eq!(b.sizes[1].steps, 100);
        assert!(b.bytes_per_vehicle > 0 && b.lanes >= 1 && b.threads >= 1);
        for f in &b.sizes {
            let s = f.vehicle_steps_per_s;
            assert!(
                s.min > 0.0 && s.min <= s.median && s.median <= s.max,
                "{s:?}"
            );
        }
        let json = serde_json::to_value(&b).unwrap();
        for key in [
            "kernel",
            "lanes",
            "threads",
            "bytes_per_vehicle",
            "repeats",
            "sizes",
            "peak_rss_mib",
            "peak_rss_vehicles",
        ] {
            assert!(json.get(key).is_some(), "missing {key}");
        }
        for key in [
            "vehicles",
            "steps",
            "vehicle_steps_per_s",
            "ns_per_vehicle_step",
        ] {
            assert!(json["sizes"][0].get(key).is_some(), "missing sizes.{key}");
        }
    }
}
