//! `quatcopter export`: a run's log as ULog or MCAP, from its folder
//! (`quatcopter_files::formats::export`).

use std::path::Path;
use std::process::ExitCode;

use quatcopter_files::formats::Format;

use crate::error::CliError;

/// Writes `run_dir/log.ulg` and/or `run_dir/log.mcap` from the run's files.
pub fn export(run_dir: &Path, to: &[Format]) -> Result<ExitCode, CliError> {
    let written = quatcopter_files::formats::export(run_dir, to)?;
    for path in written {
        println!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
