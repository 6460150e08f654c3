//! `quatcopter bench --plain-kernel PATH`: one vehicle through
//! `Simulation::run` beside the straight-line bar for it, the same run.
//!
//! The plain kernel (`shared/bench/plain-kernel` beside the repository: the
//! same model and cascade as one function, built with fat LTO) is a
//! separate program: `PATH` is its built binary, which takes a step count
//! and prints `N steps in S s = R M steps/s; ...`. Its runs and ours
//! alternate, [`PAIRS`] pairs of [`STEPS`] steps each of the paper circle
//! (the kernel first in even pairs, ours first in odd ones, after one
//! untimed warm-up of each), so that a machine whose speed drifts, or that
//! others share, slows both sides of a pair alike; the figure is the median
//! of the pairs' ratios, ours over the kernel's steps per second.
//!
//! `--json` keys, under `plain_kernel` (stable): `path`, `steps`, `pairs`,
//! `kernel_steps_per_s` and `full_step_steps_per_s` (`{"median", "min",
//! "max"}` of each side's runs), `ratio` (`{"median", "min", "max"}` of the
//! pairs' ratios; ≥ 1: quatcopter at least as fast).

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use quatcopter_core::batch::VehicleSpec;
use quatcopter_core::sim::Clock;
use quatcopter_scenario::Scenario;
use serde::Serialize;

use super::bench::Spread;
use crate::error::CliError;

/// Pairs of runs.
pub const PAIRS: usize = 7;
/// Steps per run (20 minutes of the paper circle at dt = 1 ms).
pub const STEPS: u64 = 1_200_000;

/// The side-by-side figure.
#[derive(Debug, Clone, Serialize)]
pub struct KernelFigure {
    pub path: String,
    pub steps: u64,
    pub pairs: usize,
    pub kernel_steps_per_s: Spread,
    pub full_step_steps_per_s: Spread,
    pub ratio: Spread,
}

/// `pairs` pairs of `steps` steps: the kernel at `path`, and `s`'s vehicle
/// through `Simulation::run` (its clock stretched to `steps` steps).
pub fn measure(
    s: &Scenario,
    path: &Path,
    steps: u64,
    pairs: usize,
) -> Result<KernelFigure, CliError> {
    let clock = s.simulation().clock();
    let dt = clock.dt();
    let log_rate = 1.0 / (clock.log_every() as f64 * dt);
    let long = Clock::new(dt, steps as f64 * dt, log_rate, None)
        .map_err(|e| CliError::RunFailed(format!("plain-kernel benchmark: {e}")))?;
    let spec = VehicleSpec::from_simulation(s.simulation(), s.initial(), s.seed())
        .map_err(|e| CliError::RunFailed(format!("plain-kernel benchmark: {e}")))?;
    let sim = spec
        .simulation(long)
        .map_err(|e| CliError::RunFailed(format!("plain-kernel benchmark: {e}")))?;
    let ours = || {
        let start = Instant::now();
        black_box(sim.run(black_box(spec.initial), &mut ()));
        start.elapsed().as_secs_f64()
    };
    let kernel = || kernel_seconds(path, steps);
    // Warm-ups.
    kernel()?;
    ours();
    let (mut k, mut q, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for pair in 0..pairs {
        let (tk, tq) = if pair % 2 == 0 {
            let tk = kernel()?;
            (tk, ours())
        } else {
            let tq = ours();
            (kernel()?, tq)
        };
        k.push(steps as f64 / tk);
        q.push(steps as f64 / tq);
        ratios.push(tk / tq);
    }
    Ok(KernelFigure {
        path: path.display().to_string(),
        steps,
        pairs,
        kernel_steps_per_s: Spread::of(&k),
        full_step_steps_per_s: Spread::of(&q),
        ratio: Spread::of(&ratios),
    })
}

/// One run of the kernel at `path`: the seconds it prints.
fn kernel_seconds(path: &Path, steps: u64) -> Result<f64, CliError> {
    let bad = |why: String| {
        CliError::Usage(format!(
            "--plain-kernel {}: {why} (give the built plain-kernel binary, \
             e.g. target/plain-kernel/release/plain-kernel)",
            path.display()
        ))
    };
    let out = std::process::Command::new(path)
        .arg(steps.to_string())
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| bad(format!("cannot run it: {e}")))?;
    if !out.status.success() {
        return Err(bad(format!("it exited with {}", out.status)));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    parse_seconds(&text, steps).ok_or_else(|| {
        bad(format!(
            "it did not print \"{steps} steps in S s = ...\": {:?}",
            text.lines().next().unwrap_or("")
        ))
    })
}

/// `S` of `N steps in Ss = ...` when `N` is `steps` (`S` finite, > 0).
fn parse_seconds(text: &str, steps: u64) -> Option<f64> {
    let rest = text
        .trim_start()
        .strip_prefix(&format!("{steps} steps in "))?;
    let end = rest.find('s')?;
    let seconds: f64 = rest[..end].trim().parse().ok()?;
    (seconds.is_finite() && seconds > 0.0).then_some(seconds)
}

/// Prints the figure.
pub fn print(f: &KernelFigure) {
    println!(
        "  one vehicle beside the plain kernel ({}), {} pairs of {} steps, interleaved:",
        f.path, f.pairs, f.steps
    );
    let line = |name: &str, s: &Spread| {
        println!(
            "    {name:<30} {:>7.3} M steps/s [{:.3}, {:.3}]",
            s.median / 1e6,
            s.min / 1e6,
            s.max / 1e6
        );
    };
    line("full step (Simulation::run)", &f.full_step_steps_per_s);
    line("plain kernel", &f.kernel_steps_per_s);
    println!(
        "    {:<30} {:>7.3}x [{:.3}, {:.3}] (median of the pairs' ratios; goal >= 1)",
        "quatcopter over the kernel", f.ratio.median, f.ratio.min, f.ratio.max
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_kernels_line() {
        let line = "600000 steps in 0.213s = 2.82 M steps/s; final r [3.1, -0.05, 2.0]\n";
        assert_eq!(parse_seconds(line, 600_000), Some(0.213));
        assert_eq!(parse_seconds(line, 6_000_000), None, "another count");
        assert_eq!(parse_seconds("600000 steps in 0s = inf", 600_000), None);
        assert_eq!(parse_seconds("hello", 600_000), None);
    }

    #[test]
    fn a_missing_kernel_is_a_usage_error_naming_the_flag() {
        let e = kernel_seconds(Path::new("/nonexistent/plain-kernel"), 10).unwrap_err();
        assert!(matches!(e, CliError::Usage(_)), "{e:?}");
        assert!(
            e.to_string()
                .contains("--plain-kernel /nonexistent/plain-kernel"),
            "{e}"
        );
    }
}
