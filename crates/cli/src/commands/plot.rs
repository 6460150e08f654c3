//! `quatcopter plot`: the figures of a run, from its folder.

use std::path::Path;
use std::process::ExitCode;

use crate::error::CliError;

/// Plots `run_dir/log.csv` into `out` (default `run_dir/plots`), which is
/// replaced as a whole. The run's `scenario.toml`, when it reads, gives the
/// rotor limit and the paper's snapshot times; its `summary.json` the
/// titles' figures.
pub fn plot(run_dir: &Path, out: Option<&Path>) -> Result<ExitCode, CliError> {
    let log = run_dir.join("log.csv");
    if !log.is_file() {
        let what = if run_dir.is_dir() {
            "it holds no log.csv"
        } else if run_dir.exists() {
            "it is a file, not a folder"
        } else {
            "there is no such folder"
        };
        return Err(CliError::Usage(format!(
            "cannot plot `{}`: {what}; give a folder written by `quatcopter run` (its log.csv is read)",
            run_dir.display()
        )));
    }
    let out = out.map_or_else(|| run_dir.join("plots"), Path::to_path_buf);
    let scenario = std::fs::read_to_string(run_dir.join("scenario.toml"))
        .ok()
        .and_then(|text| quatcopter_scenario::parse(&text, "scenario.toml").ok());
    let summary = std::fs::read_to_string(run_dir.join("summary.json"))
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok());
    let figures = quatcopter_files::plots::draw(&log, &out, scenario.as_ref(), summary.as_ref())?;
    println!("wrote {figures} figures (PNG and SVG) in {}", out.display());
    Ok(ExitCode::SUCCESS)
}
