//! `[[vehicles]]`: several vehicles in one scenario. The top-level tables
//! are every vehicle's defaults; each entry names its vehicle and gives
//! the tables it changes, merged key by key into the defaults
//! (`[trajectory]` and `[mission]`, whose keys depend on each other, are
//! replaced whole). Each vehicle is then read and validated as a
//! one-vehicle file would be, its errors pointing at the entry's own key
//! when the entry gave it.

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use crate::document::span_of;
use crate::error::ScenarioError;
use crate::scenario::Scenario;

/// `vehicles[].pilot`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PilotName {
    /// Quatcopter's autopilot flies its trajectory (default).
    #[default]
    Autopilot,
    /// A front end sets its motor inputs each tick (Python, a firmware).
    Outside,
}

/// One `[[vehicles]]` entry as the file gives it: its name, its pilot, and
/// the tables it changes (free tables here: each is checked when merged).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawFleetVehicle {
    /// Unique in the fleet.
    pub name: String,
    /// `"autopilot"` (default) or `"outside"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pilot: Option<PilotName>,
    /// Changes `[vehicle]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<Table>,
    /// Changes `[controller]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<Table>,
    /// Replaces `[trajectory]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Table>,
    /// Replaces `[mission]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mission: Option<Table>,
    /// Changes `[initial]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Table>,
    /// Changes `[sensors]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<Table>,
    /// Changes `[estimator]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimator: Option<Table>,
    /// Changes `[aero]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<Table>,
    /// Changes `[ranger]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranger: Option<Table>,
    /// Changes `[contact]` (its `radius`: this vehicle's sphere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<Table>,
}

/// The tables an entry may give, in the order of [`RawFleetVehicle`].
const SECTIONS: [&str; 10] = [
    "vehicle",
    "controller",
    "trajectory",
    "mission",
    "initial",
    "sensors",
    "estimator",
    "aero",
    "ranger",
    "contact",
];

/// Replaced whole, not merged.
const WHOLE: [&str; 2] = ["trajectory", "mission"];

/// One vehicle of a fleet, resolved.
#[derive(Debug, Clone)]
pub struct FleetVehicle {
    /// Its name.
    pub name: String,
    /// Who flies it.
    pub pilot: PilotName,
    /// Its own scenario (the file's defaults and its entry merged).
    pub scenario: Scenario,
}

/// `a` with `b`'s keys merged in (tables key by key, other values
/// replaced).
fn merge(a: &mut Table, b: &Table) {
    for (k, v) in b {
        match (a.get_mut(k), v) {
            (Some(Value::Table(x)), Value::Table(y)) => merge(x, y),
            _ => {
                a.insert(k.clone(), v.clone());
            }
        }
    }
}

/// The entry's table `i` as a table of sections.
fn sections_of(entry: &Table) -> Table {
    entry
        .iter()
        .filter(|(k, _)| SECTIONS.contains(&k.as_str()))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// The table vehicle `i` is read from: the defaults (`base`, without
/// `vehicles`) with its entry's sections merged in.
pub(crate) fn merged(base: &Table, entry: &Table) -> Table {
    let mut t = base.clone();
    for (k, v) in sections_of(entry) {
        if WHOLE.contains(&k.as_str()) {
            t.insert(k, v);
        } else {
            match t.get_mut(&k) {
                Some(Value::Table(x)) => {
                    if let Value::Table(y) = &v {
                        merge(x, y);
                    }
                }
                _ => {
                    t.insert(k, v);
                }
            }
        }
    }
    t
}

/// Whether `table` holds the key path `key` (`initial.position[1]`: its
/// `initial.position`), or a table on its way.
fn gives(table: &Table, key: &str) -> bool {
    let mut here = Some(table);
    for part in key.split('.') {
        let name = part.split('[').next().unwrap_or(part);
        let Some(t) = here else { return true };
        match t.get(name) {
            None => return false,
            Some(Value::Table(next)) => here = Some(next),
            Some(_) => here = None,
        }
    }
    true
}

/// An error of vehicle `i`'s merged scenario, placed: at the entry's key
/// when the entry gave it, at the defaults' key otherwise; its message
/// names the vehicle.
pub(crate) fn relocate(
    e: ScenarioError,
    i: usize,
    name: &str,
    entry: &Table,
    text: Option<&str>,
    file: &str,
) -> ScenarioError {
    let key = match &e.key {
        Some(k) if gives(&sections_of(entry), k) => Some(format!("vehicles[{i}].{k}")),
        other => other.clone(),
    };
    let span = match (&key, text) {
        (Some(k), Some(t)) => span_of(t, k),
        _ => None,
    };
    let message = format!("vehicle `{name}`: {}", e.message);
    let mut out = ScenarioError::at(text, file, key, span, message);
    out.limit = e.limit;
    out
}

/// Whether an entry gives its `initial.position`.
pub(crate) fn gives_initial_position(entry: &Table) -> bool {
    gives(&sections_of(entry), "initial.position")
}
