//! `quatcopter run`: fly a scenario, write its files (`quatcopter_files::fly`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use quatcopter_files::{FlyOptions, fly};

use crate::error::CliError;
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

    let mut progress = Progress::new(s.simulation().clock.steps(), quiet);
    let options = FlyOptions {
        plots,
        keep_columns: false,
    };
    let flight = fly(
        &s,
        &source.label,
        &source.name,
        &dir,
        &options,
        &mut |tick| {
            progress.update(tick);
        },
    )?;
    progress.finish();
    let (outcome, summary) = (&flight.outcome, &flight.summary);
    let replay_note = match &flight.replay {
        Ok(()) => "replay.html".to_owned(),
        Err(e) => format!("no replay.html ({e})"),
    };
    let replay_note = match flight.figures {
        Some(n) => format!("{replay_note}, {n} figures in plots/"),
        None => replay_note,
    };

    if !quiet {
        let sm = &outcome.summary;
        let fmt = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.4} m"));
        println!(
            "{}: {} after {:.3} s simulated in {:.3} s wall ({:.0}x real time)",
            source.label,
            outcome.status.name(),
            sm.simulated_time,
            summary.wall_time,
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
            "  wrote log.csv ({} rows), summary.json, scenario.toml, {replay_note} in {}",
            summary.log_rows,
            dir.display()
        );
    }
    match &summary.stop_reason {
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
