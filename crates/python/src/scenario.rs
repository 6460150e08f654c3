//! `quatcopter.load` / `quatcopter.parse` and the `Scenario` class.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{scenario_error, source_error};

/// A validated scenario: what `quatcopter check` accepts.
///
/// Made by :func:`quatcopter.load` (a file or a built-in name) or
/// :func:`quatcopter.parse` (TOML text). Immutable once made except through
/// :meth:`set`, which validates the new value as the file would be.
#[pyclass(name = "Scenario", module = "quatcopter")]
#[derive(Clone)]
pub struct PyScenario {
    /// The parsed, validated scenario.
    pub scenario: quatcopter_scenario::Scenario,
    /// Shown in messages: the path as given, or `NAME (built-in)`.
    pub label: String,
    /// The file's stem or the built-in's name (names `runs/<name>`).
    pub name: String,
    /// The TOML text it was parsed from (what a Ray worker parses again:
    /// the resolved text would pin defaults that derive from other keys).
    pub text: String,
}

/// A Python value as a scenario setting: a float, an int, a bool, a str,
/// or a list of numbers.
fn setting(value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    use toml::Value;
    if let Ok(b) = value.cast::<pyo3::types::PyBool>() {
        return Ok(Value::Boolean(b.is_true()));
    }
    if let Ok(i) = value.extract::<i64>()
        && value.cast::<pyo3::types::PyInt>().is_ok()
    {
        return Ok(Value::Integer(i));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(Value::Float(x));
    }
    if let Ok(t) = value.extract::<String>() {
        return Ok(Value::String(t));
    }
    if let Ok(items) = value.extract::<Vec<Bound<'_, PyAny>>>() {
        return items
            .iter()
            .map(setting)
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "a scenario value is a float, an int, a bool, a str or a list of those; got a {}",
        value.get_type().name()?
    )))
}

#[pymethods]
impl PyScenario {
    /// The name a run folder gets (`runs/<name>`): the file's stem or the
    /// built-in scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The source as messages name it: the path as given, or
    /// `NAME (built-in)`.
    #[getter]
    fn label(&self) -> &str {
        &self.label
    }

    /// The step `sim.dt`, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.scenario.simulation().clock().dt()
    }

    /// `sim.duration`, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.simulation().clock().duration()
    }

    /// `sim.seed`.
    #[getter]
    fn seed(&self) -> u64 {
        self.scenario.seed()
    }

    /// The vehicle's mass `m`, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.scenario.simulation().vehicle().mass()
    }

    /// `g`, m/s².
    #[getter]
    fn gravity(&self) -> f64 {
        self.scenario.simulation().environment().gravity()
    }

    /// The rotor speed that holds the weight, `√(m g / 4k)`, rad/s.
    #[getter]
    fn hover_rotor_speed(&self) -> f64 {
        let sim = &self.scenario.simulation();
        sim.vehicle().hover_speed(sim.environment().gravity())
    }

    /// The largest rotor speed, rad/s (the speed at full voltage unless
    /// the scenario caps it).
    #[getter]
    fn max_rotor_speed(&self) -> f64 {
        self.scenario.simulation().vehicle().motor().max_speed()
    }

    /// The state at `t = 0` as a row of :data:`STATE_COLUMNS` (a new
    /// ``(17,)`` float64 array).
    fn initial_state<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_vec(py, self.scenario.initial().to_row().to_vec())
    }

    /// Sets ``key`` (a dotted key path, e.g. ``"vehicle.mass"``) to
    /// ``value``, validated as the file would be: a bad key or value raises
    /// ScenarioError naming the key, and leaves the scenario unchanged.
    fn set(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = setting(value)?;
        self.scenario
            .set(key, quatcopter_scenario::Setting(v))
            .map_err(|e| scenario_error(py, &e))?;
        // What a Ray worker parses is now the resolved text.
        self.text = self.scenario.to_toml();
        Ok(())
    }

    /// The scenario as TOML with every default filled in (what
    /// `quatcopter check` prints and a run's `scenario.toml` holds).
    fn to_toml(&self) -> String {
        self.scenario.to_toml()
    }

    fn __repr__(&self) -> String {
        format!("<quatcopter.Scenario {}>", self.label)
    }
}

impl PyScenario {
    /// Every `key: value` of `overrides` set at once, validated as
    /// [`PyScenario::set`] validates each.
    fn overridden(
        mut self,
        py: Python<'_>,
        vehicle: Option<&str>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let overrides = overrides.filter(|o| !o.is_empty());
        if vehicle.is_none() && overrides.is_none() {
            return Ok(self);
        }
        let mut settings = Vec::new();
        if let Some(name) = vehicle {
            // The preset first: the overrides then change its figures.
            settings.push((
                "vehicle.preset".to_owned(),
                quatcopter_scenario::Setting(toml::Value::String(name.to_owned())),
            ));
        }
        for (k, v) in overrides.iter().flat_map(|o| o.iter()) {
            let key: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "overrides: a key is a dotted scenario key such as \"vehicle.mass\", got {}",
                    k.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                ))
            })?;
            if vehicle.is_some() && key == "vehicle.preset" {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "`vehicle` and overrides[\"vehicle.preset\"] both name a preset: give one",
                ));
            }
            settings.push((key, quatcopter_scenario::Setting(setting(&v)?)));
        }
        let refs: Vec<(&str, quatcopter_scenario::Setting)> = settings
            .iter()
            .map(|(k, v)| (k.as_str(), v.clone()))
            .collect();
        self.scenario = self
            .scenario
            .with(&refs)
            .map_err(|e| scenario_error(py, &e))?;
        self.text = self.scenario.to_toml();
        Ok(self)
    }
}

/// Parses and validates TOML `text`; `file` names it in errors; `vehicle`
/// (``"crazyflie-2.1"``) flies that preset vehicle instead of the file's
/// (``quatcopter vehicles`` lists them); `overrides`
/// (``{"vehicle.mass": 1.2}``) sets keys as :meth:`Scenario.set` does,
/// after the preset.
#[pyfunction]
#[pyo3(signature = (text, file = "<string>", *, vehicle = None, overrides = None))]
pub fn parse(
    py: Python<'_>,
    text: &str,
    file: &str,
    vehicle: Option<&str>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyScenario> {
    let scenario = quatcopter_scenario::parse(text, file).map_err(|e| scenario_error(py, &e))?;
    let name = std::path::Path::new(file)
        .file_stem()
        .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned());
    PyScenario {
        scenario,
        label: file.to_owned(),
        name,
        text: text.to_owned(),
    }
    .overridden(py, vehicle, overrides)
}

/// The scenario `source` names: the file at that path, or else the
/// built-in scenario of that name (``quatcopter scenarios`` lists them),
/// validated; `vehicle` (``"crazyflie-2.1"``) flies that preset vehicle
/// instead of the scenario's (``quatcopter vehicles`` lists them; a bad
/// name raises ScenarioError listing them); `overrides`
/// (``{"vehicle.mass": 1.2}``) sets keys as :meth:`Scenario.set` does, all
/// at once, after the preset (a bad key or value raises ScenarioError
/// naming it).
#[pyfunction]
#[pyo3(signature = (source, *, vehicle = None, overrides = None))]
pub fn load(
    py: Python<'_>,
    source: std::path::PathBuf,
    vehicle: Option<&str>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyScenario> {
    let arg = source.to_string_lossy().into_owned();
    let src = quatcopter_files::source::load(&arg).map_err(|e| source_error(py, &arg, &e))?;
    let scenario =
        quatcopter_scenario::parse(&src.text, &src.label).map_err(|e| scenario_error(py, &e))?;
    PyScenario {
        scenario,
        label: src.label,
        name: src.name,
        text: src.text,
    }
    .overridden(py, vehicle, overrides)
}
