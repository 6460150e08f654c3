//! Changing a scenario by key, validated as the file would be.
//!
//! A key is a path of the file format (`vehicle.mass`,
//! `controller.position_gains.kp`, `trajectory.points[2].time`). The change
//! is made in the scenario's raw sections (what the file gives, not the
//! resolved defaults), which are then validated again through the same
//! reading and checks as a file: defaults that derive from the changed key
//! follow it (a heavier vehicle starts at its own hover speed), and an
//! error names the key and what would be valid. Setting `vehicle.preset`
//! replaces the vehicle by that preset (the file's other `[vehicle]` keys
//! are dropped; keys set with it override the preset's figures).
//!
//! ```
//! use quatcopter_scenario::{EXAMPLE, parse};
//! let mut s = parse(EXAMPLE, "hover.toml").unwrap();
//! s.set("vehicle.mass", 1.2).unwrap();
//! assert_eq!(s.simulation().vehicle().mass(), 1.2);
//! s.set("vehicle.inertia", [0.03, 0.03, 0.05]).unwrap();
//! s.set("controller.attitude_error", "paper").unwrap();
//! s.set("controller.acceleration_feedforward", true).unwrap();
//! assert_eq!(s.get("controller.attitude_error").unwrap().as_str(), Some("paper"));
//!
//! let e = s.set("vehicle.mas", 1.2).unwrap_err();
//! assert!(e.message.contains("did you mean `vehicle.mass`"), "{e}");
//! let e = s.set("vehicle.mass", -1.0).unwrap_err();
//! assert_eq!(e.key.as_deref(), Some("vehicle.mass"));
//! assert!(e.message.contains("> 0"), "{e}");
//! let e = s.set("vehicle.inertia", 2.0).unwrap_err();
//! assert!(e.message.contains("an array of 3 numbers"), "{e}");
//! assert_eq!(s.simulation().vehicle().mass(), 1.2, "a refused change changes nothing");
//!
//! // A preset vehicle, one of its figures changed with it.
//! let cf = s.with(&[("vehicle.preset", "crazyflie-2.1".into()), ("vehicle.mass", 0.032.into())]).unwrap();
//! assert_eq!(cf.simulation().vehicle().mass(), 0.032);
//! assert_eq!(cf.get("vehicle.arm").unwrap(), toml::Value::try_from([0.028, 0.028]).unwrap());
//! ```

use toml::{Table, Value};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::read::closest;
use crate::scenario::Scenario;
use crate::schema::schema;

/// A value to set: a number, a whole number, `true`/`false`, a string, or
/// an array of them (any TOML value).
#[derive(Debug, Clone, PartialEq)]
pub struct Setting(pub Value);

impl From<f64> for Setting {
    fn from(x: f64) -> Self {
        Self(Value::Float(x))
    }
}
impl From<i64> for Setting {
    fn from(x: i64) -> Self {
        Self(Value::Integer(x))
    }
}
impl From<bool> for Setting {
    fn from(x: bool) -> Self {
        Self(Value::Boolean(x))
    }
}
impl From<&str> for Setting {
    fn from(x: &str) -> Self {
        Self(Value::String(x.to_owned()))
    }
}
impl From<String> for Setting {
    fn from(x: String) -> Self {
        Self(Value::String(x))
    }
}
impl<const N: usize> From<[f64; N]> for Setting {
    fn from(x: [f64; N]) -> Self {
        Self(Value::Array(x.iter().map(|v| Value::Float(*v)).collect()))
    }
}
impl From<Vec<f64>> for Setting {
    fn from(x: Vec<f64>) -> Self {
        Self(Value::Array(x.into_iter().map(Value::Float).collect()))
    }
}
impl From<Value> for Setting {
    fn from(x: Value) -> Self {
        Self(x)
    }
}

/// `a.b[2].c` → `[Key(a), Key(b), Index(2), Key(c)]`.
#[derive(Debug)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

fn steps(path: &str) -> Option<Vec<Step<'_>>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return None;
        }
        out.push(Step::Key(name));
        while let Some(r) = rest.strip_prefix('[') {
            let close = r.find(']')?;
            out.push(Step::Index(r[..close].parse().ok()?));
            rest = &r[close + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

impl Scenario {
    /// Sets `key` to `value`, validated as the file would be; on an error
    /// the scenario is unchanged.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the key: a key the format does not have
    /// (with the closest that it has), a value of the wrong kind or out of
    /// range, or any error the change causes elsewhere.
    pub fn set(&mut self, key: &str, value: impl Into<Setting>) -> Result<(), ScenarioError> {
        *self = self.with(&[(key, value.into())])?;
        Ok(())
    }

    /// A copy with every `(key, value)` set, validated once.
    ///
    /// # Errors
    /// As [`Scenario::set`].
    pub fn with(&self, settings: &[(&str, Setting)]) -> Result<Self, ScenarioError> {
        self.changed(None, settings)
    }

    /// A copy with `sim.seed = seed` (any `u64`) and every `(key, value)`
    /// set, validated once: what a sweep's run flies.
    ///
    /// # Errors
    /// As [`Scenario::set`].
    pub fn with_seed(
        &self,
        seed: u64,
        settings: &[(&str, Setting)],
    ) -> Result<Self, ScenarioError> {
        self.changed(Some(seed), settings)
    }

    fn changed(
        &self,
        seed: Option<u64>,
        settings: &[(&str, Setting)],
    ) -> Result<Self, ScenarioError> {
        let mut overridden: Vec<String> = settings.iter().map(|(k, _)| (*k).to_owned()).collect();
        if seed.is_some() {
            overridden.push("sim.seed".to_owned());
        }
        let cx = Ctx {
            text: self.text.as_deref(),
            file: &self.file,
            limits: &self.limits,
            overridden: &overridden,
            schema: schema(),
        };
        // The seed is kept out of the table: TOML integers stop at 2^63 − 1,
        // a seed may be any u64.
        let mut raw = self.raw.clone();
        let kept = raw.sim.seed.take();
        let mut table = Table::try_from(&raw)
            .map_err(|e| cx.error("", format!("cannot change the scenario: {e}")))?;
        // Naming a preset starts the vehicle from it: the file's own
        // [vehicle] keys would otherwise still override every figure.
        if settings.iter().any(|(k, _)| *k == "vehicle.preset") {
            table.insert("vehicle".to_owned(), Value::Table(Table::new()));
        }
        for (key, Setting(value)) in settings {
            let kind = kind_after(&table, settings);
            self.check_key_for(key, kind.as_deref(), &cx)?;
            insert(&mut table, key, value.clone()).map_err(|why| cx.error(*key, why))?;
        }
        let mut raw = crate::scenario::read(table, &cx)?;
        if raw.sim.seed.is_none() {
            raw.sim.seed = seed.or(kept);
        } else if let Some(s) = seed {
            raw.sim.seed = Some(s);
        }
        Scenario::validate(raw, self.text.clone(), &cx)
    }

    /// The resolved value at `key` (every default filled in), as TOML
    /// prints it.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the key when the format has no such key,
    /// or this scenario does not use it (an optional table that is off).
    pub fn get(&self, key: &str) -> Result<Value, ScenarioError> {
        let cx = Ctx {
            text: None,
            file: &self.file,
            limits: &self.limits,
            overridden: &[],
            schema: schema(),
        };
        let kind = Some(self.raw.trajectory.kind());
        self.check_key_for(key, kind, &cx)?;
        let mut value = Value::try_from(self.resolved())
            .map_err(|e| cx.error(key, format!("cannot read the scenario: {e}")))?;
        for step in steps(key).unwrap_or_default() {
            let next = match step {
                Step::Key(k) => value.get(k).cloned(),
                Step::Index(i) => value.get(i).cloned(),
            };
            value = next.ok_or_else(|| {
                cx.error(
                    key,
                    "this scenario does not use the key (its table is off, or the index is past the end)",
                )
            })?;
        }
        Ok(value)
    }

    /// Whether `key` is a key of the format, for this scenario's
    /// trajectory kind.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the key and the closest valid one.
    pub fn check_key(&self, key: &str) -> Result<(), ScenarioError> {
        let cx = Ctx {
            text: None,
            file: &self.file,
            limits: &self.limits,
            overridden: &[],
            schema: schema(),
        };
        self.check_key_for(key, Some(self.raw.trajectory.kind()), &cx)
    }

    fn check_key_for(
        &self,
        key: &str,
        kind: Option<&str>,
        cx: &Ctx<'_>,
    ) -> Result<(), ScenarioError> {
        if steps(key).is_none() {
            return Err(cx.error(
                key,
                "is not a key path (expected e.g. `vehicle.mass` or `trajectory.points[0].time`)",
            ));
        }
        if schema().find(key, kind).is_some() {
            return Ok(());
        }
        let plain: String = strip(key);
        let leaves = schema().leaves();
        let mut message = "the scenario format has no such key".to_owned();
        let other_kinds: Vec<&str> = leaves
            .iter()
            .filter(|(k, p)| *p == plain && k.is_some() && *k != kind)
            .filter_map(|(k, _)| *k)
            .collect();
        if !other_kinds.is_empty() {
            message = format!(
                "is a key of a trajectory of kind = {}, not of this one (kind = \"{}\")",
                crate::trace::quoted(&other_kinds),
                kind.unwrap_or("?")
            );
            return Err(cx.error(key, message));
        }
        let here = leaves.iter().filter(|(k, _)| k.is_none() || *k == kind);
        let (parent, last) = plain.rsplit_once('.').unwrap_or(("", plain.as_str()));
        let siblings: Vec<&str> = here
            .clone()
            .filter_map(|(_, p)| {
                let (pp, l) = p.rsplit_once('.').unwrap_or(("", p.as_str()));
                (pp == parent).then_some(l)
            })
            .collect();
        let suggestion = closest(last, siblings.iter().copied())
            .map(|l| {
                if parent.is_empty() {
                    l.to_owned()
                } else {
                    format!("{parent}.{l}")
                }
            })
            .or_else(|| closest(&plain, here.map(|(_, p)| p.as_str())).map(str::to_owned));
        if let Some(c) = suggestion {
            message.push_str(&format!("; did you mean `{c}`?"));
        }
        Err(cx.error(key, message))
    }
}

/// `trajectory.kind` as it will be after `settings`.
fn kind_after(table: &Table, settings: &[(&str, Setting)]) -> Option<String> {
    settings
        .iter()
        .rev()
        .find(|(k, _)| *k == "trajectory.kind")
        .and_then(|(_, Setting(v))| v.as_str().map(str::to_owned))
        .or_else(|| {
            table
                .get("trajectory")
                .and_then(|t| t.get("kind"))
                .and_then(Value::as_str)
                .map(str::to_owned)
        })
}

fn strip(key: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in key.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// Puts `value` at `path` in `table`, making the tables on the way.
fn insert(table: &mut Table, path: &str, value: Value) -> Result<(), String> {
    let steps = steps(path).ok_or_else(|| "is not a key path".to_owned())?;
    let mut root = Value::Table(std::mem::take(table));
    let result = put(&mut root, path, &steps, value);
    if let Value::Table(t) = root {
        *table = t;
    }
    result
}

fn put(root: &mut Value, path: &str, steps: &[Step<'_>], value: Value) -> Result<(), String> {
    let mut slot = root;
    for (i, step) in steps.iter().enumerate() {
        let last = i + 1 == steps.len();
        slot = match step {
            Step::Key(k) => {
                let Value::Table(t) = slot else {
                    return Err(format!(
                        "`{k}` in `{path}` is inside a value that is not a table"
                    ));
                };
                t.entry((*k).to_owned()).or_insert_with(|| {
                    if last {
                        Value::Boolean(false)
                    } else {
                        Value::Table(Table::new())
                    }
                })
            }
            Step::Index(n) => {
                let Value::Array(a) = slot else {
                    return Err(format!("[{n}] indexes a value that is not an array"));
                };
                let len = a.len();
                a.get_mut(*n).ok_or_else(|| {
                    format!("index [{n}] is past the end (the array has {len} elements)")
                })?
            }
        };
    }
    *slot = value;
    Ok(())
}
