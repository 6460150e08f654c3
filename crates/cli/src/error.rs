//! Errors of the command line, and their exit codes; the libraries'
//! errors said in the command line's words (its flags where a library
//! names its own argument: [`limit_hint`], `From<FilesError>`).

use std::path::PathBuf;
use std::process::ExitCode;

use quatcopter_files::{FilesError, SourceError};
use quatcopter_scenario::{Limit, ScenarioError};

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The scenario did not validate (said with the flag that raises a
    /// limit it is over).
    #[error("{0}")]
    Scenario(ScenarioError),
    /// A scenario's text could not be had: no such file nor built-in, a
    /// file that is not a scenario's text or is too large.
    #[error("{0}")]
    Source(String),
    /// Writing a run's files failed.
    #[error(transparent)]
    Files(FilesError),
    /// Writing output failed.
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// An argument that names nothing usable (exit code 1).
    #[error("{0}")]
    Usage(String),
    /// A sweep's specs or one of its runs' scenarios are wrong.
    #[error("{0}")]
    Sweep(String),
    /// The preset cascade could not be drawn as a scheme (a bug).
    #[error("{0}")]
    NotAScheme(String),
    /// The run stopped early; its output was written.
    #[error("{0}")]
    RunFailed(String),
    /// `quatcopter mavlink`'s (or `serve --mavlink`'s) arguments or
    /// endpoints are wrong.
    #[cfg(any(feature = "mavlink", feature = "serve"))]
    #[error("{0}")]
    Mavlink(String),
    /// The run ended in a crash on the ground; its output was written.
    #[error("{0}")]
    Crashed(String),
}

impl CliError {
    pub fn write(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Write { path, source }
    }

    /// 1 for bad input and I/O, 3 for a run that went non-finite or
    /// diverged, 4 for a run that crashed on the ground.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Self::RunFailed(_) => ExitCode::from(3),
            Self::Crashed(_) => ExitCode::from(4),
            _ => ExitCode::from(1),
        }
    }
}

/// How the command line raises `limit`: its `--max-*` flag
/// ([`crate::cli::LimitArgs`]).
pub fn limit_hint(limit: Limit) -> String {
    let flag = match limit {
        Limit::TextBytes => "--max-file-size",
        Limit::Steps => "--max-steps",
        Limit::LogRows => "--max-log-rows",
        Limit::SchemeBlocks => "--max-blocks",
        Limit::Waypoints => "--max-waypoints",
    };
    format!("`{flag}` raises it")
}

/// A scenario error with the flag that raises its limit.
impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(e.rehint(limit_hint))
    }
}

/// A scenario file over the size limit names `--max-file-size`; a file
/// named like a built-in says how to copy the built-in.
impl From<FilesError> for CliError {
    fn from(e: FilesError) -> Self {
        match e {
            FilesError::Source(s) => Self::Source(match &s {
                SourceError::TooLarge { arg, limit } => format!(
                    "cannot read scenario file `{arg}`: it is larger than {limit} bytes, the limit for a scenario file (is it a scenario? {})",
                    limit_hint(Limit::TextBytes)
                ),
                SourceError::Unreadable {
                    arg,
                    reason,
                    shadows_builtin: true,
                } => format!(
                    "cannot read scenario file `{arg}`: {reason} (a path `{arg}` exists, so the built-in scenario `{arg}` is not used; run it from another folder, or copy it with `quatcopter scenarios --print {arg}`)"
                ),
                _ => s.to_string(),
            }),
            other => Self::Files(other),
        }
    }
}

impl From<SourceError> for CliError {
    fn from(e: SourceError) -> Self {
        FilesError::from(e).into()
    }
}
