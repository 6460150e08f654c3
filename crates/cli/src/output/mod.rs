//! What a run writes: `log.csv`, `summary.json`, `replay.html`, `scenario.toml`.
//!
//! Every file is written under a temporary name and renamed into place when
//! complete, so a folder never holds a half-written file.

pub mod diagram;
pub mod log;
pub mod replay;
pub mod summary;

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// `dir/.name.partial`: where `name` is written before it is renamed.
pub fn partial_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!(".{name}.partial"))
}

/// Writes `bytes` to `dir/name` atomically (write, then rename).
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, CliError> {
    let tmp = partial_path(dir, name);
    let path = dir.join(name);
    fs::write(&tmp, bytes).map_err(CliError::write(&tmp))?;
    fs::rename(&tmp, &path).map_err(CliError::write(&path))?;
    Ok(path)
}
