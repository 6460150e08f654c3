//! The one error type of the crate.

use std::path::PathBuf;

use crate::source::SourceError;

/// What went wrong reading a scenario or writing a run's files.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FilesError {
    /// No such file or built-in scenario.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// Writing a file failed.
    #[error("cannot write `{}`: {}", path.display(), os_words(source))]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// A folder cannot be written or replaced: it is a file, holds files
    /// quatcopter did not write, or its parent is not writable.
    #[error("cannot write into `{}`: {problem}", dir.display())]
    Folder {
        /// The folder as the user named it.
        dir: PathBuf,
        /// What is wrong and what would do.
        problem: String,
    },
    /// A folder is not a run that can be exported: what is missing or
    /// wrong in it.
    #[error("cannot export `{}`: {problem}", dir.display())]
    NotARun {
        /// The folder as the user named it.
        dir: PathBuf,
        /// What is missing or wrong.
        problem: String,
    },
    /// Drawing the figures failed.
    #[error("cannot plot: {0}")]
    Plot(String),
}

impl FilesError {
    /// A closure turning an I/O error at `path` into [`FilesError::Write`].
    pub fn write(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Write { path, source }
    }
}

/// An I/O error in words a newcomer can act on.
#[must_use]
pub fn os_words(e: &std::io::Error) -> String {
    use std::io::ErrorKind as K;
    let what = match e.kind() {
        K::PermissionDenied => "permission denied: the folder is not writable by you",
        K::ReadOnlyFilesystem => "the file system is read-only",
        K::StorageFull => "no space left on the device",
        K::QuotaExceeded => "disk quota exceeded",
        K::NotADirectory => "a part of the path is a file, not a folder",
        K::IsADirectory => "it is a folder",
        K::FileTooLarge => "the file is larger than the system allows",
        _ => return e.to_string(),
    };
    match e.raw_os_error() {
        Some(code) => format!("{what}; os error {code}"),
        None => what.to_owned(),
    }
}
