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
    formats: &[quatcopter_files::formats::Format],
    limits: &quatcopter_scenario::Limits,
) -> Result<ExitCode, CliError> {
    // Validate everything before anything is written.
    let (source, s) = super::parse(scenario, limits)?;
    let dir: PathBuf = out.map_or_else(|| Path::new("runs").join(&source.name), Path::to_path_buf);

    let mut progress = Progress::new(s.simulation().clock().steps(), quiet);
    let options = FlyOptions {
        plots,
        keep_columns: false,
        formats: formats.iter().copied().collect(),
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
        Ok(()) if summary.replay_every > 1 => format!(
            "replay.html ({} frames: one every {} log rows)",
            summary.replay_frames.unwrap_or(0),
            summary.replay_every
        ),
        Ok(()) => "replay.html".to_owned(),
        Err(e) => {
            // Said even with --quiet: a file the user expects is missing.
            eprintln!(
                "warning: {}: no replay.html: {e}; the log and summary are written",
                source.label
            );
            "no replay.html (see the warning)".to_owned()
        }
    };
    let replay_note = match flight.figures {
        Some(n) => format!("{replay_note}, {n} figures in plots/"),
        None => replay_note,
    };
    let replay_note = flight.formats.iter().fold(replay_note, |note, f| {
        let name = f
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        format!("{note}, {name}")
    });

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
        match (sm.rms_position_error, sm.max_position_error) {
            _ if !summary.phases.is_empty() => println!(
                "  phase by phase (the reference changes kind; the tracking error ‖r − r_d‖ exists where a desired position does):"
            ),
            (Some(rms), Some(max)) => println!(
                "  tracking error ‖r − r_d‖ over the steps with a desired position: rms {}, max {}, final {}",
                fmt(Some(rms)),
                fmt(Some(max)),
                fmt(sm.final_position_error)
            ),
            _ => println!("  no desired position at any step: no tracking error"),
        }
        for p in &summary.phases {
            let span = format!("{} {:.2}–{:.2} s", p.name, p.from, p.to);
            match (p.initial_position_error, p.rms_position_error) {
                (Some(first), Some(rms)) => println!(
                    "    {span}: starts {first:.3} m from its desired position, {}, rms {rms:.4} m, final {}",
                    p.settle_time.map_or_else(
                        || format!(
                            "never within {} m",
                            quatcopter_files::phases::SETTLED_WITHIN
                        ),
                        |t| format!(
                            "within {} m after {t:.2} s",
                            quatcopter_files::phases::SETTLED_WITHIN
                        )
                    ),
                    fmt(p.final_position_error)
                ),
                _ => println!("    {span}: an attitude schedule, no desired position"),
            }
        }
        println!(
            "  max tilt {:.1} deg; rotation about body x, y, z: {:.3}, {:.3}, {:.3} rad",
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
