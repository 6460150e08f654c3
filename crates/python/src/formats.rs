//! `quatcopter.export` and the `formats=` argument: a run's log as PX4's
//! ULog (`log.ulg`) or MCAP for Foxglove (`log.mcap`), through
//! `quatcopter_files::formats` (the CLI's `run --format` and `export`).

use std::path::PathBuf;

use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use quatcopter_files::FilesError;
use quatcopter_files::formats::{Format, Formats};

/// `formats` as given in Python: a format name or a list of them (`None`:
/// log.csv only). An unknown name is a `ValueError` listing the valid ones.
pub fn parse(formats: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Format>> {
    let Some(f) = formats else {
        return Ok(Vec::new());
    };
    let names: Vec<String> = match f.extract::<String>() {
        Ok(one) => vec![one],
        Err(_) => f.extract::<Vec<String>>().map_err(|_| {
            PyTypeError::new_err("formats takes a format name or a list of them (csv, ulog, mcap)")
        })?,
    };
    names
        .iter()
        .map(|n| {
            n.parse::<Format>()
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })
        .collect()
}

/// The set of `formats` for `FlyOptions`.
pub fn set(formats: &[Format]) -> Formats {
    formats.iter().copied().collect()
}

/// A files error as Python's: a folder that is not a run is a `ValueError`,
/// the rest `OSError`.
pub fn error(e: FilesError) -> PyErr {
    match e {
        FilesError::NotARun { .. } => PyValueError::new_err(e.to_string()),
        other => PyOSError::new_err(other.to_string()),
    }
}

/// Writes ``run_dir``'s log as ``to`` (``"ulog"``, ``"mcap"`` or a list of
/// them) beside its log.csv, from the folder's log.csv, scenario.toml and
/// summary.json: the same files, byte for byte, as
/// ``RunResult.write(dir, formats=...)`` or ``quatcopter run --format``.
/// Returns the paths written. Each is written whole or not at all.
#[pyfunction]
#[pyo3(signature = (run_dir, *, to))]
pub fn export(py: Python<'_>, run_dir: PathBuf, to: &Bound<'_, PyAny>) -> PyResult<Vec<PathBuf>> {
    let formats = parse(Some(to))?;
    py.detach(|| quatcopter_files::formats::export(&run_dir, &formats))
        .map_err(error)
}
