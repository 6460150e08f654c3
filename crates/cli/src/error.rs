//! Errors of the command line, and their exit codes.

use std::path::PathBuf;
use std::process::ExitCode;

use quatcopter_scenario::ScenarioError;

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The scenario did not validate.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// Reading a scenario or writing a run's files failed.
    #[error(transparent)]
    Files(#[from] quatcopter_files::FilesError),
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
