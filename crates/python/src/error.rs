//! Rust errors as Python exceptions.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    quatcopter,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be read or does not validate: no such file nor \
     built-in name, a file that is not TOML, an unknown key, a wrong type, a \
     value out of range.\n\n\
     `str(e)` is the message `quatcopter` prints (after its `error: ` \
     prefix); `file` (the file or the argument), `line`, `column` (1-based, \
     or None) and `key` (the dotted key path, e.g. `vehicle.mass`, or None) \
     say where, `message` what."
);

/// A `ScenarioError` saying `text`, with its attributes.
fn raise(
    py: Python<'_>,
    text: String,
    file: &str,
    line: Option<usize>,
    column: Option<usize>,
    key: Option<&str>,
    message: &str,
) -> PyErr {
    let err = ScenarioError::new_err(text);
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", file)?;
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        value.setattr("key", key)?;
        value.setattr("message", message)
    };
    match set() {
        Ok(()) => err,
        Err(failed) => failed,
    }
}

/// A [`quatcopter_scenario::ScenarioError`] as a Python `ScenarioError`
/// with its `file`, `line`, `column`, `key` and `message` attributes.
pub fn scenario_error(py: Python<'_>, e: &quatcopter_scenario::ScenarioError) -> PyErr {
    raise(
        py,
        e.to_string(),
        &e.file,
        e.line,
        e.column,
        e.key.as_deref(),
        &e.message,
    )
}

/// A scenario that cannot be read (no such file, nor a built-in name) as a
/// Python `ScenarioError` with the CLI's message, `file` the argument and
/// no line, column or key.
pub fn source_error(py: Python<'_>, arg: &str, e: &quatcopter_files::SourceError) -> PyErr {
    let text = e.to_string();
    raise(py, text.clone(), arg, None, None, None, &text)
}
