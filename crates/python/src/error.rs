//! Rust errors as Python exceptions.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    quatcopter,
    ScenarioError,
    PyValueError,
    "A scenario that does not validate: a file that is not TOML, an unknown \
     key, a wrong type, a value out of range.\n\n\
     `str(e)` is the message `quatcopter` prints (without its `error: ` \
     prefix); `file`, `line`, `column` (1-based, or None) and `key` (the \
     dotted key path, e.g. `vehicle.mass`, or None) say where, `message` \
     what."
);

/// A [`quatcopter_scenario::ScenarioError`] as a Python `ScenarioError`
/// with its `file`, `line`, `column`, `key` and `message` attributes.
pub fn scenario_error(py: Python<'_>, e: &quatcopter_scenario::ScenarioError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", &e.file)?;
        value.setattr("line", e.line)?;
        value.setattr("column", e.column)?;
        value.setattr("key", e.key.as_deref())?;
        value.setattr("message", &e.message)
    };
    if let Err(failed) = set() {
        return failed;
    }
    err
}
