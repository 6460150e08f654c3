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
    let figures = quatcopter_files::plots::draw(&run_dir.join("log.csv"), &out, scenario.as_ref())?;
    println!("wrote {figures} figures (PNG and SVG) in {}", out.display());
    Ok(ExitCode::SUCCESS)
}
