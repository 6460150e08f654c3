//! # quatcopter-python
//!
//! The native half of the `quatcopter` Python package (`quatcopter._native`):
//! a thin PyO3 layer over the library calls the CLI makes. Nothing here
//! computes physics, control or file formats of its own: scenarios are
//! parsed and validated by `quatcopter-scenario`, flown by
//! `quatcopter-core`, and the batch engine is `quatcopter_core::batch`.
//! numpy arrays go in and out; the GIL is released while the simulator
//! steps.
//!
//! The pure-Python half (`python/quatcopter/`: the Gymnasium environments,
//! the Ray sweep, the typed stubs) is documented in `docs/python.md`.

use pyo3::prelude::*;
use pyo3::types::PyTuple;

mod arrays;
mod batch;
mod error;
mod fleet;
mod formats;
mod observe;
mod randomize;
mod run;
mod scenario;
mod setpoint;
mod sweep;

/// The extension module `quatcopter._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<error::ScenarioError>())?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_function(wrap_pyfunction!(scenario::load, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::parse, m)?)?;
    m.add_class::<run::PyRunResult>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(formats::export, m)?)?;
    m.add_class::<batch::PyBatch>()?;
    m.add_class::<fleet::PyRunSet>()?;
    m.add_class::<randomize::PyRandomizer>()?;
    m.add_class::<sweep::PySweepPlan>()?;
    let py = m.py();
    m.add("STATE_COLUMNS", PyTuple::new(py, batch::STATE_COLUMNS)?)?;
    m.add_function(wrap_pyfunction!(observe::observe, m)?)?;
    m.add("OBS_COLUMNS", PyTuple::new(py, observe::OBS_COLUMNS)?)?;
    m.add("OBS_LOW", PyTuple::new(py, observe::OBS_LOW)?)?;
    m.add("OBS_HIGH", PyTuple::new(py, observe::OBS_HIGH)?)?;
    m.add("TERMINATION_REASONS", PyTuple::new(py, observe::REASONS)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
