//! Domain randomisation: ranges of scenario keys, checked once, and the
//! scenario of one episode's drawn values (validated as `Scenario.set`
//! validates, through `quatcopter_scenario::Scenario::with_seed`).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use quatcopter_scenario::{ScenarioError, Setting};
use toml::Value;

use crate::error::scenario_error;
use crate::scenario::PyScenario;

/// Sections a range may not change: they shape the episode (its step,
/// length, start, reference), not the vehicle or its world.
const FIXED: [&str; 3] = ["sim", "trajectory", "initial"];

/// One range: `key` set to a value in `[low, high]`, or (`key*`) scaled
/// by a factor in it.
#[derive(Debug, Clone)]
struct Range {
    /// As given (`vehicle.inertia*`).
    given: String,
    /// The scenario key (`vehicle.inertia`).
    key: String,
    /// For a factor: the scenario's value at the key.
    base: Option<Value>,
    low: f64,
    high: f64,
}

/// `value` (a number or an array of them) times `factor`; `None` for
/// anything else.
fn scale(value: &Value, factor: f64) -> Option<Value> {
    #[allow(clippy::cast_precision_loss)]
    match value {
        Value::Float(x) => Some(Value::Float(x * factor)),
        Value::Integer(i) => Some(Value::Float(*i as f64 * factor)),
        Value::Array(items) => items
            .iter()
            .map(|x| scale(x, factor))
            .collect::<Option<Vec<_>>>()
            .map(Value::Array),
        _ => None,
    }
}

impl Range {
    /// The setting for the drawn number `x`.
    fn setting(&self, x: f64) -> Setting {
        Setting(match &self.base {
            Some(b) => scale(b, x).unwrap_or(Value::Float(x)),
            None => Value::Float(x),
        })
    }
}

/// Ranges of scenario keys an environment draws per episode (its
/// ``randomize=`` argument), checked against ``scenario``.
///
/// ``ranges`` maps a key to ``(low, high)``: ``"vehicle.mass": (0.9, 1.1)``
/// sets the key to a number drawn uniformly in the range;
/// ``"vehicle.inertia*": (0.8, 1.2)`` (a ``*`` after the key) scales the
/// scenario's value (every number of an array) by a factor drawn in it;
/// ``"vehicle.inertia[2]": (0.02, 0.04)`` sets one axis. Any number of the
/// scenario format may be drawn except under ``sim``, ``trajectory`` and
/// ``initial`` (they shape the episode, not the vehicle or its world).
///
/// Raises ScenarioError (a ValueError) naming the key for a key the format
/// lacks (with the closest it has), a key under a fixed section, a range
/// that is not two finite numbers with ``low <= high``, a factor on a value
/// that is not a number, or an end of a range that the scenario does not
/// accept (each end is validated as ``Scenario.set`` would).
#[pyclass(name = "Randomizer", module = "quatcopter", frozen)]
pub struct PyRandomizer {
    base: PyScenario,
    ranges: Vec<Range>,
}

impl PyRandomizer {
    fn error(&self, key: &str, message: String) -> ScenarioError {
        ScenarioError {
            file: self.base.label.clone(),
            key: Some(key.to_owned()),
            line: None,
            column: None,
            message,
        }
    }

    /// `base` with `sim.seed = seed` and every range's key at its value.
    fn changed(&self, values: &[f64], seed: u64) -> Result<PyScenario, ScenarioError> {
        let settings: Vec<(&str, Setting)> = self
            .ranges
            .iter()
            .zip(values)
            .map(|(r, &x)| (r.key.as_str(), r.setting(x)))
            .collect();
        let scenario = self.base.scenario.with_seed(seed, &settings)?;
        Ok(PyScenario {
            text: scenario.to_toml(),
            scenario,
            label: self.base.label.clone(),
            name: self.base.name.clone(),
        })
    }
}

#[pymethods]
impl PyRandomizer {
    #[new]
    fn new(
        py: Python<'_>,
        scenario: PyRef<'_, PyScenario>,
        ranges: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        let mut this = Self {
            base: scenario.clone(),
            ranges: Vec::with_capacity(ranges.len()),
        };
        for (k, v) in ranges.iter() {
            let given: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "randomize: a key is a dotted scenario key such as \"vehicle.mass\", got {}",
                    k.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                ))
            })?;
            let (key, factor) = match given.strip_suffix('*') {
                Some(key) => (key.trim().to_owned(), true),
                None => (given.trim().to_owned(), false),
            };
            let bad = |message: String| scenario_error(py, &this.error(&key, message));
            let pair: Option<(f64, f64)> = v.extract().ok().or_else(|| {
                let items: Vec<f64> = v.extract().ok()?;
                (items.len() == 2).then(|| (items[0], items[1]))
            });
            let Some((low, high)) = pair.filter(|(l, h)| l.is_finite() && h.is_finite()) else {
                return Err(bad(format!(
                    "randomize[{given:?}] = {}: a range is a pair of finite numbers (low, high), e.g. (0.9, 1.1)",
                    v.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                )));
            };
            if low > high {
                return Err(bad(format!(
                    "randomize[{given:?}] = ({low}, {high}): the low end is above the high end"
                )));
            }
            let section = key.split(['.', '[']).next().unwrap_or_default();
            if FIXED.contains(&section) {
                return Err(bad(format!(
                    "randomize[{given:?}]: keys under [{section}] cannot be drawn per episode (they shape the episode: its step, length, start or reference); draw keys of the vehicle, its world, controller, sensors or estimator"
                )));
            }
            let s = &this.base.scenario;
            s.check_key(&key)
                .map_err(|e| scenario_error(py, &e.context(&format!("randomize[{given:?}]"))))?;
            let base = if factor {
                let value = s.get(&key).map_err(|e| {
                    scenario_error(py, &e.context(&format!("randomize[{given:?}]")))
                })?;
                if scale(&value, 1.0).is_none() {
                    return Err(bad(format!(
                        "randomize[{given:?}]: `{key}` is {value}, not a number or an array of numbers, so it cannot be scaled"
                    )));
                }
                Some(value)
            } else {
                None
            };
            this.ranges.push(Range {
                given: given.clone(),
                key,
                base,
                low,
                high,
            });
        }
        // Each end of each range, the other keys as the scenario has them.
        let seed = this.base.scenario.seed();
        for r in &this.ranges {
            for end in [r.low, r.high] {
                this.base
                    .scenario
                    .with_seed(seed, &[(r.key.as_str(), r.setting(end))])
                    .map_err(|e| {
                        let context = format!(
                            "randomize[{:?}] = ({}, {}), at {end}",
                            r.given, r.low, r.high
                        );
                        scenario_error(py, &e.context(&context))
                    })?;
            }
        }
        Ok(this)
    }

    /// The keys, as given (a factor's with its ``*``), in order.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.ranges.iter().map(|r| r.given.clone()).collect()
    }

    /// Each range's low end, in the order of :attr:`keys`.
    #[getter]
    fn lows(&self) -> Vec<f64> {
        self.ranges.iter().map(|r| r.low).collect()
    }

    /// Each range's high end, in the order of :attr:`keys`.
    #[getter]
    fn highs(&self) -> Vec<f64> {
        self.ranges.iter().map(|r| r.high).collect()
    }

    /// The scenario of one episode: the scenario with ``sim.seed = seed``
    /// and each key at ``values[k]`` (a factor's key scaled by it),
    /// validated once as ``Scenario.set`` validates. Raises ScenarioError
    /// naming the key when the combination is refused, ValueError for
    /// another number of values.
    fn scenario(&self, py: Python<'_>, values: Vec<f64>, seed: u64) -> PyResult<PyScenario> {
        if values.len() != self.ranges.len() {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{} values given for {} ranges ({})",
                values.len(),
                self.ranges.len(),
                self.keys().join(", ")
            )));
        }
        self.changed(&values, seed).map_err(|e| {
            let drawn: Vec<String> = self
                .ranges
                .iter()
                .zip(&values)
                .map(|(r, x)| format!("{} = {x}", r.given))
                .collect();
            scenario_error(
                py,
                &e.context(&format!("randomize drew {}", drawn.join(", "))),
            )
        })
    }

    fn __len__(&self) -> usize {
        self.ranges.len()
    }

    fn __repr__(&self) -> String {
        let r: Vec<String> = self
            .ranges
            .iter()
            .map(|r| format!("{:?}: ({}, {})", r.given, r.low, r.high))
            .collect();
        format!(
            "<quatcopter.Randomizer of {} {{{}}}>",
            self.base.label,
            r.join(", ")
        )
    }
}
