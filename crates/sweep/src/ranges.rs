//! Specs resolved against the scenario they vary: each key checked once,
//! each factor's base value read once, and the scenario of any drawn
//! values. What a sweep's runs and a Python environment's episodes
//! (`quatcopter.Randomizer`) are both built from.

use quatcopter_scenario::{Scenario, ScenarioError, Setting};
use toml::Value;

use crate::error::SweepError;
use crate::vary::{Vary, VaryKind};

/// A scenario and the specs that vary it, checked against it.
///
/// ```
/// use quatcopter_sweep::{Ranges, Vary};
/// let base = quatcopter_scenario::parse(quatcopter_scenario::EXAMPLE, "hover.toml").unwrap();
/// let vary = vec![Vary::parse("vehicle.mass=0.9..1.1").unwrap(), Vary::parse("vehicle.inertia*=0.5..2").unwrap()];
/// let ranges = Ranges::new(base, vary).unwrap();
/// let s = ranges.scenario(7, &[1.05, 2.0]).unwrap();
/// assert_eq!(s.seed(), 7);
/// assert_eq!(s.simulation().vehicle().mass(), 1.05);
/// assert_eq!(s.get("vehicle.inertia[2]").unwrap().as_float(), Some(0.06));
/// ```
#[derive(Debug, Clone)]
pub struct Ranges {
    base: Scenario,
    vary: Vec<Vary>,
    /// For each [`VaryKind::Scale`] spec, the scenario's value at its key.
    scaled: Vec<Option<Value>>,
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

impl Ranges {
    /// The specs `vary` of `base`.
    ///
    /// # Errors
    /// [`SweepError::Key`] for a spec whose key the format does not have
    /// (with the closest that it has) or that scales a value that is not a
    /// number.
    pub fn new(base: Scenario, vary: Vec<Vary>) -> Result<Self, SweepError> {
        let key_error = |v: &Vary, why: String| SweepError::Key {
            spec: v.spec(),
            key: v.key.clone(),
            why,
        };
        let mut scaled = Vec::with_capacity(vary.len());
        for v in &vary {
            base.check_key(&v.key)
                .map_err(|e| key_error(v, e.message))?;
            scaled.push(match v.kind {
                VaryKind::Set => None,
                VaryKind::Scale => {
                    let value = base.get(&v.key).map_err(|e| key_error(v, e.message))?;
                    if scale(&value, 1.0).is_none() {
                        return Err(key_error(
                            v,
                            format!(
                                "the value is {value}, not a number or an array of numbers, so it cannot be scaled"
                            ),
                        ));
                    }
                    Some(value)
                }
            });
        }
        Ok(Self { base, vary, scaled })
    }

    /// The scenario the specs vary.
    #[must_use]
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The specs, in order.
    #[must_use]
    pub fn vary(&self) -> &[Vary] {
        &self.vary
    }

    /// What spec `i` sets its key to for the drawn number `x`: `x`, or the
    /// scenario's value times `x`.
    ///
    /// # Panics
    /// When `i` is not the index of a spec.
    #[must_use]
    pub fn setting(&self, i: usize, x: f64) -> Setting {
        Setting(match &self.scaled[i] {
            Some(b) => scale(b, x).unwrap_or(Value::Float(x)),
            None => Value::Float(x),
        })
    }

    /// The base with `sim.seed = seed` and spec `i`'s key at `values[i]`
    /// (through [`Scenario::with_seed`]: typed, validated as a file would
    /// be, defaults that derive from a key following it).
    ///
    /// # Errors
    /// The scenario's error, naming the key ([`Ranges::drawn_by`] gives
    /// the spec that drew it); values beyond the specs are ignored.
    pub fn scenario(&self, seed: u64, values: &[f64]) -> Result<Scenario, ScenarioError> {
        let settings: Vec<(&str, Setting)> = self
            .vary
            .iter()
            .zip(values)
            .enumerate()
            .map(|(i, (v, &x))| (v.key.as_str(), self.setting(i, x)))
            .collect();
        self.base.with_seed(seed, &settings)
    }

    /// The spec whose key `error` names (the key itself or an entry of
    /// it), if any.
    #[must_use]
    pub fn drawn_by(&self, error: &ScenarioError) -> Option<&Vary> {
        let k = error.key.as_deref()?;
        self.vary
            .iter()
            .find(|v| k == v.key || k.starts_with(&format!("{}[", v.key)))
    }
}
