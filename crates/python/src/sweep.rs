//! `quatcopter.sweep`'s native half: a sweep planned by the sweep library
//! (`quatcopter_sweep::Plan`, what `quatcopter sweep` runs), flown over any
//! range of its runs, its rows as `sweep.csv` lines.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quatcopter_sweep::{Backend, CHUNK, MAX_RUNS, Plan, SweepError, Vary, header, line};

use crate::error::scenario_error;
use crate::scenario::PyScenario;

/// A planned sweep: every run validated, the engine chosen as
/// ``quatcopter sweep --engine`` chooses it.
#[pyclass(name = "SweepPlan", module = "quatcopter", frozen)]
pub struct PySweepPlan {
    plan: Plan,
    engine: Backend,
    /// What a Ray worker needs to plan the same sweep.
    toml: String,
    label: String,
    specs: Vec<String>,
}

/// The sweep library's error as a ValueError, in this API's words (its
/// ``vary``, ``runs`` and ``engine`` arguments).
fn sweep_error(e: &SweepError) -> PyErr {
    PyValueError::new_err(match e {
        SweepError::Batch(why) => {
            format!("engine=\"batch\": {why} (engine=\"simulation\" or \"auto\" flies it)")
        }
        SweepError::TooManyRuns { runs, max_runs } => {
            format!("runs = {runs} is above the limit of {max_runs} runs")
        }
        other => other.to_string(),
    })
}

fn engine_of(name: &str) -> PyResult<Backend> {
    match name {
        "auto" => Ok(Backend::Auto),
        "batch" => Ok(Backend::Batch),
        "simulation" => Ok(Backend::Simulation),
        _ => Err(PyValueError::new_err(format!(
            "engine must be auto, batch or simulation; got {name:?}"
        ))),
    }
}

impl PySweepPlan {
    #[allow(clippy::too_many_arguments)]
    fn build(
        py: Python<'_>,
        scenario: quatcopter_scenario::Scenario,
        toml: String,
        label: String,
        runs: u64,
        specs: Vec<String>,
        engine: Backend,
        check: bool,
    ) -> PyResult<Self> {
        let vary = specs
            .iter()
            .map(|s| Vary::parse(s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| sweep_error(&e))?;
        let plan = Plan::new(scenario, vary, runs, MAX_RUNS).map_err(|e| sweep_error(&e))?;
        let engine = if check {
            py.detach(|| plan.backend(engine, &|_| {}))
                .map_err(|e| sweep_error(&e))?
        } else {
            engine
        };
        Ok(Self {
            plan,
            engine,
            toml,
            label,
            specs,
        })
    }
}

#[pymethods]
impl PySweepPlan {
    /// Plans ``runs`` runs of ``scenario`` with the specs ``vary``
    /// (``KEY=LO..HI``, ``KEY*=LO..HI``) and validates every run;
    /// ``engine`` is ``auto``, ``batch`` or ``simulation``. Raises
    /// ValueError naming the argument, the run and the key.
    #[new]
    fn new(
        py: Python<'_>,
        scenario: PyRef<'_, PyScenario>,
        runs: u64,
        vary: Vec<String>,
        engine: &str,
    ) -> PyResult<Self> {
        let s = &*scenario;
        Self::build(
            py,
            s.scenario.clone(),
            s.text.clone(),
            s.label.clone(),
            runs,
            vary,
            engine_of(engine)?,
            true,
        )
    }

    /// ``batch`` or ``simulation``: the engine the runs fly in.
    #[getter]
    fn engine(&self) -> &'static str {
        self.engine.name()
    }

    /// Runs per chunk of the sweep library (a Ray task's default share).
    #[getter]
    fn chunk(&self) -> u64 {
        CHUNK
    }

    /// Number of runs.
    #[getter]
    fn runs(&self) -> u64 {
        self.plan.runs()
    }

    /// ``sweep.csv``'s header line (with its newline).
    fn header(&self) -> String {
        header(&self.plan)
    }

    /// Flies runs ``start..stop`` (on every core; the GIL released) and
    /// returns their ``sweep.csv`` lines: the lines the whole sweep has for
    /// them.
    fn fly_csv(&self, py: Python<'_>, start: u64, stop: u64) -> PyResult<String> {
        if start > stop || stop > self.plan.runs() {
            return Err(PyValueError::new_err(format!(
                "runs {start}..{stop} are not within the sweep's 0..{}",
                self.plan.runs()
            )));
        }
        let rows = py
            .detach(|| self.plan.fly(start..stop, self.engine, &|_| {}))
            .map_err(|e| sweep_error(&e))?;
        Ok(rows.iter().map(|r| line(&self.plan, r)).collect())
    }

    /// What a Ray worker needs to plan the same sweep (picklable).
    fn _payload(&self) -> (String, String, u64, Vec<String>, &'static str) {
        (
            self.toml.clone(),
            self.label.clone(),
            self.plan.runs(),
            self.specs.clone(),
            self.engine.name(),
        )
    }

    /// The plan of a payload, its engine as the payload says (its runs
    /// were validated where the sweep was planned).
    #[staticmethod]
    fn _from_payload(
        py: Python<'_>,
        payload: (String, String, u64, Vec<String>, String),
    ) -> PyResult<Self> {
        let (toml, label, runs, specs, engine) = payload;
        let scenario =
            quatcopter_scenario::parse(&toml, &label).map_err(|e| scenario_error(py, &e))?;
        Self::build(
            py,
            scenario,
            toml,
            label,
            runs,
            specs,
            engine_of(&engine)?,
            false,
        )
    }
}
