//! Files written under a temporary name and renamed into place when complete.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::FilesError;

/// `dir/.name.partial`: where `name` is written before it is renamed.
#[must_use]
pub fn partial_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!(".{name}.partial"))
}

/// Writes `bytes` to `dir/name` atomically (write, then rename).
///
/// # Errors
/// The file that could not be written.
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, FilesError> {
    let tmp = partial_path(dir, name);
    let path = dir.join(name);
    fs::write(&tmp, bytes).map_err(FilesError::write(&tmp))?;
    fs::rename(&tmp, &path).map_err(FilesError::write(&path))?;
    Ok(path)
}
