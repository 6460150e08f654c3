//! Files written under a temporary name and renamed into place when
//! complete: a reader sees the whole file or none, and a failed write
//! removes its temporary file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::FilesError;

/// A temporary file in `dir` (`.NAME.XXXXXX.partial`), removed when dropped
/// unless [`persist`] renames it to `dir/name`.
///
/// # Errors
/// The file cannot be created; the error names `dir/name`.
pub fn temporary(dir: &Path, name: &str) -> Result<tempfile::NamedTempFile, FilesError> {
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".partial")
        .tempfile_in(dir)
        .map_err(FilesError::write(dir.join(name)))
}

/// Renames a [`temporary`] file to `dir/name`.
///
/// # Errors
/// The rename failed; the temporary file is removed.
pub fn persist(
    file: tempfile::NamedTempFile,
    dir: &Path,
    name: &str,
) -> Result<PathBuf, FilesError> {
    let path = dir.join(name);
    file.persist(&path)
        .map_err(|e| FilesError::write(&path)(e.error))?;
    Ok(path)
}

/// Writes `bytes` to `dir/name` atomically (a temporary file, then a rename).
/// On any error the temporary file is removed and `dir/name` is as it was.
///
/// # Errors
/// The file could not be written; the error names `dir/name`.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("qc-atomic-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// quatcopter_files::atomic::write_atomic(&dir, "a.txt", b"whole").unwrap();
/// assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"whole");
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
/// std::fs::remove_dir_all(dir).unwrap();
/// ```
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, FilesError> {
    let mut file = temporary(dir, name)?;
    file.write_all(bytes)
        .and_then(|()| file.flush())
        .map_err(FilesError::write(dir.join(name)))?;
    persist(file, dir, name)
}
