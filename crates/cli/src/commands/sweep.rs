//! `quatcopter sweep`: a Monte Carlo study of one scenario. The planning
//! (specs, seeds, draws), the engines and the statistics are
//! [`quatcopter_sweep`]'s (its crate docs say what a sweep flies and
//! writes); this parses the arguments, shows progress, prints the summary
//! and writes `sweep.csv` and `sweep.json` into the output folder (default
//! `runs/<scenario>-sweep/`), only once every run has validated and the
//! engine is chosen.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use quatcopter_scenario::Limits;
use quatcopter_sweep::{Aggregate, Backend, Plan, Stats, SweepError, Vary, drawn};

use crate::error::{CliError, limit_hint};
use crate::output::write_atomic;
use crate::progress::Progress;

/// `quatcopter sweep`'s arguments.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// A scenario file, or the name of a built-in scenario.
    scenario: String,
    /// How many runs (run i uses sim.seed + i).
    #[arg(long, default_value_t = 100)]
    runs: u64,
    /// Draw a parameter per run: KEY=LO..HI sets it, KEY*=LO..HI scales it
    /// (e.g. --vary vehicle.mass=0.9..1.1 --vary 'vehicle.inertia*=0.8..1.2').
    #[arg(long, value_name = "SPEC")]
    vary: Vec<String>,
    #[arg(long, help = "Output folder [default: runs/<scenario name>-sweep]")]
    out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
    /// Which engine flies the runs.
    #[arg(long, value_enum, default_value_t = EngineArg::Auto)]
    engine: EngineArg,
    /// The most runs a sweep may have.
    #[arg(long, value_name = "N", default_value_t = quatcopter_sweep::MAX_RUNS)]
    max_runs: u64,
    /// The most physics steps one run may take (sim.duration / sim.dt).
    #[arg(long, value_name = "N", default_value_t = Limits::STEPS)]
    max_steps: u64,
}

/// Which engine flies a sweep's runs (`--engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum EngineArg {
    /// The batch engine when every run can fly in it, else `simulation`.
    Auto,
    /// All runs together in the batch engine (an error says why when a run
    /// cannot fly in it).
    Batch,
    /// Each run by `Simulation::run`, the runs over the cores.
    Simulation,
}

impl From<EngineArg> for Backend {
    fn from(e: EngineArg) -> Self {
        match e {
            EngineArg::Auto => Self::Auto,
            EngineArg::Batch => Self::Batch,
            EngineArg::Simulation => Self::Simulation,
        }
    }
}

/// The sweep library's error in the command line's words: its flags where
/// the library names its arguments (`vary`, `runs`, `max_runs`, the
/// backend).
fn sweep_error(e: SweepError) -> CliError {
    CliError::Sweep(match e {
        SweepError::Spec { spec, why } => format!("--vary `{spec}`: {why}"),
        SweepError::Key { spec, key, why } => format!("--vary `{spec}`: `{key}`: {why}"),
        SweepError::NoRuns => "--runs must be at least 1".to_owned(),
        SweepError::TooManyRuns { runs, max_runs } => {
            format!("--runs {runs} is above the limit of {max_runs} runs (`--max-runs` raises it)")
        }
        SweepError::Run { what, spec, error } => format!(
            "{what}: the scenario is rejected: {}",
            drawn(&error, spec.as_deref(), "--vary").rehint(limit_hint)
        ),
        SweepError::Batch(why) => {
            format!("--engine batch: {why} (--engine simulation or auto flies it)")
        }
    })
}

pub fn sweep(args: &SweepArgs) -> Result<ExitCode, CliError> {
    let vary = args
        .vary
        .iter()
        .map(|s| Vary::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(sweep_error)?;
    let source = super::load(&args.scenario)?;
    // A sweep writes no log: only the steps are bounded.
    let limits = Limits {
        steps: args.max_steps,
        log_rows: u64::MAX,
        ..Limits::default()
    };
    let base = quatcopter_scenario::parse_with(&source.text, &source.label, &limits)?;
    let plan = Plan::new(base, vary, args.runs, args.max_runs).map_err(sweep_error)?;
    // Every run validated and the backend chosen (or refused) before
    // anything is written.
    let engine = plan
        .backend(args.engine.into(), &|_| {})
        .map_err(sweep_error)?;
    let dir: PathBuf = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(format!("{}-sweep", source.name)));
    std::fs::create_dir_all(&dir).map_err(CliError::write(&dir))?;

    let start = Instant::now();
    let progress = Mutex::new(Progress::new(plan.runs(), args.quiet));
    let rows = plan
        .fly(0..plan.runs(), engine, &|done| {
            if let Ok(mut p) = progress.lock() {
                p.update(done);
            }
        })
        .map_err(sweep_error)?;
    if let Ok(p) = progress.into_inner() {
        p.finish();
    }
    let wall_time = start.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();

    let stats = Stats::of(&source.label, &plan, &rows, engine, wall_time, threads);
    let json =
        serde_json::to_string_pretty(&stats).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    write_atomic(
        &dir,
        "sweep.csv",
        quatcopter_sweep::csv(&plan, &rows).as_bytes(),
    )?;
    write_atomic(&dir, "sweep.json", format!("{json}\n").as_bytes())?;

    if !args.quiet {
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
            "{}: {} runs in {wall_time:.2} s on {threads} threads, {} engine; {} ok, {} failed",
            source.label,
            plan.runs(),
            engine.name(),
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
