//! What the commands write. The run's files live in `quatcopter-files`; the
//! re-exports keep the command modules' paths (`output::write_atomic`,
//! `output::log`, `output::summary`).

pub mod diagram;

pub use quatcopter_files::atomic::write_atomic;

/// `log.csv` (`quatcopter_files::log`).
pub mod log {
    pub use quatcopter_files::log::{LogFile, columns};
}

/// `summary.json` (`quatcopter_files::summary`).
pub mod summary {
    pub use quatcopter_files::SummaryFile;
}
