//! `quatcopter run`: fly a scenario, write its files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use quatcopter_core::sim::Sample;

use crate::error::CliError;
use crate::output::log::{self, LogWriter};
use crate::output::replay::ReplayCollector;
use crate::output::summary::SummaryFile;
use crate::output::write_atomic;
use crate::progress::Progress;

pub fn run(
    scenario: &str,
    out: Option<&Path>,
    quiet: bool,
    plots: bool,
) -> Result<ExitCode, CliError> {
    let source = super::load(scenario)?;
    // Validate everything before anything is written.
    let s = quatcopter_scenario::parse(&source.text, &source.label)?;
    let dir: PathBuf = out.map_or_else(|| Path::new("runs").join(&source.name), Path::to_path_buf);
    std::fs::create_dir_all(&dir).map_err(CliError::write(&dir))?;

    let clock = s.simulation().clock;
    let mut log = LogWriter::create(&dir, &log::columns(s.simulation()))?;
    let mut replay = ReplayCollector::new(&source.name, &s, clock.log_rows() as usize);
    let mut progress = Progress::new(clock.steps(), quiet);
    let start = Instant::now();
    let outcome = s.simulation().run(s.initial(), &mut |sample: &Sample<'_>| {
        log.write(sample);
        replay.push(sample);
        progress.update(sample.tick);
    });
    let wall_time = start.elapsed().as_secs_f64();
    progress.finish();

    let (log_path, rows) = log.finish()?;
    let summary = SummaryFile::new(&source.label, &outcome, rows, s.seed(), wall_time);
    let json = serde_json::to_string_pretty(&summary)
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    write_atomic(&dir, "summary.json", format!("{json}\n").as_bytes())?;
    write_atomic(&dir, "scenario.toml", s.to_toml().as_bytes())?;
    let replay_note = match replay.render() {
        Ok(html) => {
            write_atomic(&dir, "replay.html", html.as_bytes())?;
            "replay.html".to_owned()
        }
        Err(e) => format!("no replay.html ({e})"),
    };
    let replay_note = if plots {
        let n = super::plot::write(&log_path, &dir.join("plots"), Some(&s))?;
        format!("{replay_note}, {n} figures in plots/")
    } else {
        replay_note
    };

    if !quiet {
        let sm = &outcome.summary;
        let fmt = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.4} m"));
        println!(
            "{}: {} after {:.3} s simulated in {:.3} s wall ({:.0}x real time)",
            source.label,
            outcome.status.name(),
            sm.simulated_time,
            wall_time,
            summary.real_time_factor
        );
        println!(
            "  position error: rms {}, max {}; max tilt {:.1} deg; rotation about body x, y, z: {:.3}, {:.3}, {:.3} rad",
            fmt(sm.rms_position_error),
            fmt(sm.max_position_error),
            sm.max_tilt.to_degrees(),
            sm.total_rotation.x,
            sm.total_rotation.y,
            sm.total_rotation.z
        );
        println!(
            "  wrote {} ({rows} rows), summary.json, scenario.toml, {replay_note} in {}",
            log_path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            dir.display()
        );
    }
    match summary.stop_reason {
        None => Ok(ExitCode::SUCCESS),
        Some(reason) => {
            let message = format!(
                "{}: run {}: {reason}; the output up to that point is in {}",
                source.label,
                outcome.status.name(),
                dir.display()
            );
            Err(match outcome.status {
                quatcopter_core::sim::Status::Crashed { .. } => CliError::Crashed(message),
                _ => CliError::RunFailed(message),
            })
        }
    }
}
