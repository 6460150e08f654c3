//! `quatcopter plot`: the figures of a run, from its folder.

use std::path::Path;
use std::process::ExitCode;

use crate::error::CliError;

/// Plots `run_dir/log.csv` into `out` (default `run_dir/plots`). The run's
/// `scenario.toml`, when it reads, gives the rotor limit and the paper's
/// snapshot times.
pub fn plot(run_dir: &Path, out: Option<&Path>) -> Result<ExitCode, CliError> {
    let out = out.map_or_else(|| run_dir.join("plots"), Path::to_path_buf);
    let scenario = std::fs::read_to_string(run_dir.join("scenario.toml"))
        .ok()
        .and_then(|text| quatcopter_scenario::parse(&text, "scenario.toml").ok());
    let figures = write(&run_dir.join("log.csv"), &out, scenario.as_ref())?;
    println!("wrote {figures} figures (PNG and SVG) in {}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// Writes the figures of the log at `log`; returns how many.
#[cfg(feature = "plots")]
pub fn write(
    log: &Path,
    out: &Path,
    scenario: Option<&quatcopter_scenario::Scenario>,
) -> Result<usize, CliError> {
    let limits = quatcopter_plot::Limits {
        max_rotor_speed: scenario.map(|s| s.simulation().vehicle.motor().max_speed()),
        snapshot_times: scenario.and_then(|s| {
            crate::output::replay::paper_ghost_times(
                &s.simulation().trajectory,
                s.simulation().clock.duration(),
            )
        }),
    };
    let log = quatcopter_plot::read_log(log).map_err(|e| CliError::Plot(e.to_string()))?;
    let figures =
        quatcopter_plot::plot_all(&log, out, &limits).map_err(|e| CliError::Plot(e.to_string()))?;
    Ok(figures.len())
}

/// Without the `plots` feature there is nothing to draw with.
#[cfg(not(feature = "plots"))]
pub fn write(
    _log: &Path,
    _out: &Path,
    _scenario: Option<&quatcopter_scenario::Scenario>,
) -> Result<usize, CliError> {
    Err(CliError::Plot(
        "this quatcopter was built without the `plots` feature".into(),
    ))
}
