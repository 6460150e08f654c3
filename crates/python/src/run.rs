//! `quatcopter.run`: one scenario flown by `Simulation::run`, its log kept
//! in memory as log.csv's columns.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quatcopter_files::log::LogColumns;
use quatcopter_files::{FlyOptions, SummaryFile, fly, fly_in_memory};

use crate::scenario::PyScenario;

/// `summary.json`'s content as a Python dict (through `json.loads` of the
/// file's own text, so the keys and values are the file's).
fn summary_dict<'py>(py: Python<'py>, s: &SummaryFile) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (s.to_json(),))
}

/// What [`run`] returns: the log's columns, the summary, the status.
#[pyclass(name = "RunResult", module = "quatcopter", frozen)]
pub struct PyRunResult {
    /// `{column: array}` in log.csv's order.
    log: Py<PyDict>,
    /// summary.json as a dict.
    summary: Py<PyAny>,
    /// `ok`, `nonfinite`, `diverged` or `crashed`.
    status: &'static str,
    /// Why the run stopped early, when it did.
    stop_reason: Option<String>,
    /// The scenario, to write the run folder.
    scenario: Py<PyScenario>,
}

#[pymethods]
impl PyRunResult {
    /// The log: one float64 array per log.csv column, in log.csv's order
    /// and with its names; the same values, bit for bit, as the CLI's
    /// log.csv of the scenario (an empty cell is NaN).
    #[getter]
    fn log(&self, py: Python<'_>) -> Py<PyDict> {
        self.log.clone_ref(py)
    }

    /// summary.json's keys and values, as a dict.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }

    /// ``"ok"``, ``"nonfinite"``, ``"diverged"`` or ``"crashed"``.
    #[getter]
    fn status(&self) -> &'static str {
        self.status
    }

    /// Why the run stopped early (summary.json's ``stop_reason``), or None.
    #[getter]
    fn stop_reason(&self) -> Option<&str> {
        self.stop_reason.as_deref()
    }

    /// The scenario flown.
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<PyScenario> {
        self.scenario.clone_ref(py)
    }

    /// The log as a ``pandas.DataFrame`` (needs pandas), columns in
    /// log.csv's order.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "RunResult.to_pandas needs pandas: pip install 'quatcopter[pandas]'",
            )
        })?;
        pandas.call_method1("DataFrame", (self.log.bind(py),))
    }

    /// Writes the files ``quatcopter run`` writes into ``dir`` (created if
    /// needed): log.csv, summary.json, scenario.toml, replay.html, and
    /// with ``formats`` (``"ulog"``, ``"mcap"`` or a list) log.ulg and
    /// log.mcap, by flying the scenario again (runs are deterministic: the
    /// same log, bit for bit). Returns the folder.
    #[pyo3(signature = (dir, formats = None))]
    fn write(
        &self,
        py: Python<'_>,
        dir: PathBuf,
        formats: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PathBuf> {
        let formats = crate::formats::parse(formats)?;
        let guard = self.scenario.bind(py).borrow();
        let s: &PyScenario = &guard;
        write_folder(py, s, &dir, &formats)?;
        Ok(dir)
    }

    fn __repr__(&self) -> String {
        format!(
            "<quatcopter.RunResult of {}: {}>",
            Python::attach(|py| self.scenario.bind(py).borrow().label.clone()),
            self.status
        )
    }
}

/// Flies `s` into `dir` as `quatcopter run` does.
fn write_folder(
    py: Python<'_>,
    s: &PyScenario,
    dir: &std::path::Path,
    formats: &[quatcopter_files::formats::Format],
) -> PyResult<()> {
    let options = FlyOptions {
        formats: crate::formats::set(formats),
        ..FlyOptions::default()
    };
    py.detach(|| fly(&s.scenario, &s.label, &s.name, dir, &options, &mut |_| {}))
        .map(|_| ())
        .map_err(crate::formats::error)
}

/// Flies ``scenario`` (a :class:`Scenario`, or a path or built-in name for
/// :func:`load`) from its initial state to its end, as ``quatcopter run``
/// does, keeping the log in memory. With ``out``, also writes that run
/// folder (the same flight). A run that stops early (non-finite, diverged,
/// crashed) returns what it computed; its ``status`` says so.
#[pyfunction]
#[pyo3(signature = (scenario, *, out = None))]
pub fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
) -> PyResult<PyRunResult> {
    let scenario: Bound<'_, PyScenario> = match scenario.cast::<PyScenario>() {
        Ok(s) => s.clone(),
        Err(_) => {
            let path: PathBuf = scenario.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "run() takes a quatcopter.Scenario, or a path or built-in name to load",
                )
            })?;
            Bound::new(py, crate::scenario::load(py, path, None, None)?)?
        }
    };
    let guard = scenario.borrow();
    let s: &PyScenario = &guard;
    // The same flight either way: written as `quatcopter run` writes it, or
    // kept in memory (the summary then has no replay to describe).
    let (outcome, columns, summary) = match &out {
        Some(dir) => {
            let options = FlyOptions {
                keep_columns: true,
                ..FlyOptions::default()
            };
            let flight = py
                .detach(|| fly(&s.scenario, &s.label, &s.name, dir, &options, &mut |_| {}))
                .map_err(|e| PyOSError::new_err(e.to_string()))?;
            let columns = flight
                .columns
                .unwrap_or_else(|| LogColumns::new(Vec::new()));
            (flight.outcome, columns, flight.summary)
        }
        None => {
            let f = py.detach(|| fly_in_memory(&s.scenario, &s.label));
            (f.outcome, f.columns, f.summary)
        }
    };
    let log = PyDict::new(py);
    for (name, values) in columns.into_columns() {
        log.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(PyRunResult {
        log: log.unbind(),
        summary: summary_dict(py, &summary)?.unbind(),
        status: outcome.status.name(),
        stop_reason: summary.stop_reason.clone(),
        scenario: {
            drop(guard);
            scenario.unbind()
        },
    })
}
