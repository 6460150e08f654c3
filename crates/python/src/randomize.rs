//! Domain randomisation: ranges of scenario keys, checked once, and the
//! scenario of one episode's drawn values. The ranges are the sweep
//! library's ([`Vary`] specs resolved by [`Ranges`]: the key checks, the
//! factors and each episode's scenario are those of `quatcopter sweep`'s
//! runs); the numbers are drawn in Python, from the environment's
//! generator.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use quatcopter_scenario::ScenarioError;
use quatcopter_sweep::{Ranges, SweepError, Vary, VaryKind};

use crate::error::scenario_error;
use crate::scenario::PyScenario;

/// Sections a range may not change: they shape the episode (its step,
/// length, start, reference), not the vehicle or its world.
const FIXED: [&str; 3] = ["sim", "trajectory", "initial"];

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
    /// Each range as given (`vehicle.inertia*`), in the order of `ranges`.
    given: Vec<String>,
    ranges: Ranges,
}

impl PyRandomizer {
    /// An error about `key`, `message` its own words.
    fn error(label: &str, key: &str, message: String) -> ScenarioError {
        ScenarioError {
            file: label.to_owned(),
            key: Some(key.to_owned()),
            line: None,
            column: None,
            message,
            limit: None,
        }
    }

    /// The sweep library's refusal of a range, as a `ScenarioError` naming
    /// its key and the entry of ``randomize`` it came from.
    fn refused(label: &str, given: &str, key: &str, e: SweepError) -> ScenarioError {
        let (key, why) = match e {
            SweepError::Key { key, why, .. } => (key, why),
            SweepError::Spec { why, .. } => (key.to_owned(), why),
            other => (key.to_owned(), other.to_string()),
        };
        Self::error(label, &key, format!("randomize[{given:?}]: {why}"))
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
        let label = scenario.label.clone();
        let raise = |e: ScenarioError| scenario_error(py, &e);
        let mut given = Vec::with_capacity(ranges.len());
        let mut vary = Vec::with_capacity(ranges.len());
        for (k, v) in ranges.iter() {
            let g: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "randomize: a key is a dotted scenario key such as \"vehicle.mass\", got {}",
                    k.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                ))
            })?;
            let (key, kind) = match g.strip_suffix('*') {
                Some(key) => (key.trim(), VaryKind::Scale),
                None => (g.trim(), VaryKind::Set),
            };
            let pair: Option<(f64, f64)> = v.extract().ok().or_else(|| {
                let items: Vec<f64> = v.extract().ok()?;
                (items.len() == 2).then(|| (items[0], items[1]))
            });
            let Some((low, high)) = pair.filter(|(l, h)| l.is_finite() && h.is_finite()) else {
                return Err(raise(Self::error(
                    &label,
                    key,
                    format!(
                        "randomize[{g:?}] = {}: a range is a pair of finite numbers (low, high), e.g. (0.9, 1.1)",
                        v.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                    ),
                )));
            };
            let section = key.split(['.', '[']).next().unwrap_or_default();
            if FIXED.contains(&section) {
                return Err(raise(Self::error(
                    &label,
                    key,
                    format!(
                        "randomize[{g:?}]: keys under [{section}] cannot be drawn per episode (they shape the episode: its step, length, start or reference); draw keys of the vehicle, its world, controller, sensors or estimator"
                    ),
                )));
            }
            let spec = Vary::new(key, kind, low, high)
                .map_err(|e| raise(Self::refused(&label, &g, key, e)))?;
            vary.push(spec);
            given.push(g);
        }
        let ranges = Ranges::new(scenario.scenario.clone(), vary).map_err(|e| {
            let (given, key) = match &e {
                SweepError::Key { key, .. } => {
                    let i = given_of(&given, key);
                    (given[i].clone(), key.clone())
                }
                _ => (String::new(), String::new()),
            };
            raise(Self::refused(&label, &given, &key, e))
        })?;
        // Each end of each range, the other keys as the scenario has them.
        let seed = scenario.scenario.seed();
        for (i, (v, g)) in ranges.vary().iter().zip(&given).enumerate() {
            for end in [v.low, v.high] {
                ranges
                    .base()
                    .with_seed(seed, &[(v.key.as_str(), ranges.setting(i, end))])
                    .map_err(|e| {
                        let context =
                            format!("randomize[{g:?}] = ({}, {}), at {end}", v.low, v.high);
                        raise(e.context(&context))
                    })?;
            }
        }
        Ok(Self {
            base: scenario.clone(),
            given,
            ranges,
        })
    }

    /// The keys, as given (a factor's with its ``*``), in order.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.given.clone()
    }

    /// Each range's low end, in the order of :attr:`keys`.
    #[getter]
    fn lows(&self) -> Vec<f64> {
        self.ranges.vary().iter().map(|v| v.low).collect()
    }

    /// Each range's high end, in the order of :attr:`keys`.
    #[getter]
    fn highs(&self) -> Vec<f64> {
        self.ranges.vary().iter().map(|v| v.high).collect()
    }

    /// The scenario of one episode: the scenario with ``sim.seed = seed``
    /// and each key at ``values[k]`` (a factor's key scaled by it),
    /// validated once as ``Scenario.set`` validates. Raises ScenarioError
    /// naming the key when the combination is refused, ValueError for
    /// another number of values.
    fn scenario(&self, py: Python<'_>, values: Vec<f64>, seed: u64) -> PyResult<PyScenario> {
        if values.len() != self.given.len() {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{} values given for {} ranges ({})",
                values.len(),
                self.given.len(),
                self.given.join(", ")
            )));
        }
        let scenario = self.ranges.scenario(seed, &values).map_err(|e| {
            let drawn: Vec<String> = self
                .given
                .iter()
                .zip(&values)
                .map(|(g, x)| format!("{g} = {x}"))
                .collect();
            scenario_error(
                py,
                &e.context(&format!("randomize drew {}", drawn.join(", "))),
            )
        })?;
        Ok(PyScenario {
            text: scenario.to_toml(),
            scenario,
            label: self.base.label.clone(),
            name: self.base.name.clone(),
        })
    }

    fn __len__(&self) -> usize {
        self.given.len()
    }

    fn __repr__(&self) -> String {
        let r: Vec<String> = self
            .given
            .iter()
            .zip(self.ranges.vary())
            .map(|(g, v)| format!("{g:?}: ({}, {})", v.low, v.high))
            .collect();
        format!(
            "<quatcopter.Randomizer of {} {{{}}}>",
            self.base.label,
            r.join(", ")
        )
    }
}

/// The index of the range whose key is `key`.
fn given_of(given: &[String], key: &str) -> usize {
    given
        .iter()
        .position(|g| g.trim_end_matches('*').trim() == key)
        .unwrap_or(0)
}
