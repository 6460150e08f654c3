//! The one error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong reading a log or writing a figure.
///
/// Every variant names the file; those about a cell also name the 1-based
/// line of the file and the column.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The file could not be opened or read, or a figure could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The file is not CSV as `log.csv` writes it (ragged row, bad UTF-8, ...).
    #[error("{}:{line}: not a valid CSV row: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: u64,
        /// What the CSV reader said.
        message: String,
    },
    /// The header lacks a column the figures cannot do without.
    #[error("{}:1: missing required column `{column}`", path.display())]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column's name.
        column: String,
    },
    /// A field that is not empty and not a number.
    #[error("{}:{line}: column `{column}`: `{value}` is not a number", path.display())]
    BadNumber {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// A required column (such as `t`) is empty or not finite in some row.
    #[error("{}:{line}: required column `{column}` has no finite value", path.display())]
    MissingValue {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// The column's name.
        column: String,
    },
    /// The header is there but no row follows.
    #[error("{}: no data rows after the header", path.display())]
    NoRows {
        /// The file.
        path: PathBuf,
    },
    /// Drawing a figure failed inside the plotting library.
    #[error("{}: drawing figure `{figure}`: {message}", path.display())]
    Draw {
        /// The figure file being written.
        path: PathBuf,
        /// The figure's name.
        figure: &'static str,
        /// What the plotting library said.
        message: String,
    },
}
