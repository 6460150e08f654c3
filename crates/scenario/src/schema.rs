//! The keys of the scenario format, read off the raw (serde) structs.
//!
//! [`schema`] walks the `Deserialize` impls of every section's raw struct
//! (the top-level tables, `Sections`) with a tracing deserializer that
//! records each field's name, whether it is required and what kind of
//! value it takes (`trace.rs`), so the set of keys the parser accepts is
//! known from the code itself. It gives the unknown-key
//! check its list of valid keys (and the closest one to suggest), type
//! errors and missing values their expected kind ("a number", "an array of
//! 3 numbers"), [`crate::Scenario::set`] its key check, and the docs test
//! (`tests/docs.rs`) the keys `docs/scenario.md` must document.
//!
//! ```
//! use quatcopter_scenario::schema::{Shape, schema};
//! let mass = schema().find("vehicle.mass", None).unwrap();
//! assert!(matches!(mass.shape, Shape::Number));
//! assert!(!mass.required, "a preset may give it");
//! assert_eq!(mass.shape.describe(), "a number");
//! let radius = schema().find("trajectory.radius", Some("circle")).unwrap();
//! assert!(radius.required);
//! assert!(schema().find("trajectory.radius", Some("hover")).is_none());
//! ```

use std::sync::OnceLock;

use serde::Deserialize;
use toml::Table;

use crate::airspace::{RawContact, RawDownwash, RawFleetVehicle, RawObstacle, RawRanger};
use crate::betaflight::RawBetaflight;
use crate::controller::RawController;
use crate::estimator::RawEstimator;
use crate::fault::RawFault;
use crate::initial::RawInitial;
use crate::sensors::RawSensors;
use crate::sim::RawSim;
use crate::trace::trace;
pub use crate::trace::{Node, Shape};
use crate::vehicle::RawVehicle;
use crate::world::{RawAero, RawDisturbance, RawEnvironment, RawGround, RawMission, RawWind};

/// The top-level tables as serde reads them; `[trajectory]` is read after,
/// by its `kind` ([`crate::trajectory`]). The schema ([`schema`]) is traced
/// from this struct.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Sections {
    pub(crate) sim: RawSim,
    pub(crate) environment: Option<RawEnvironment>,
    pub(crate) vehicle: Option<RawVehicle>,
    pub(crate) controller: Option<RawController>,
    pub(crate) trajectory: Table,
    pub(crate) initial: Option<RawInitial>,
    pub(crate) sensors: Option<RawSensors>,
    pub(crate) estimator: Option<RawEstimator>,
    pub(crate) wind: Option<RawWind>,
    pub(crate) aero: Option<RawAero>,
    pub(crate) ground: Option<RawGround>,
    pub(crate) disturbance: Option<Vec<RawDisturbance>>,
    pub(crate) fault: Option<Vec<RawFault>>,
    pub(crate) mission: Option<RawMission>,
    pub(crate) obstacles: Option<Vec<RawObstacle>>,
    pub(crate) contact: Option<RawContact>,
    pub(crate) downwash: Option<RawDownwash>,
    pub(crate) ranger: Option<RawRanger>,
    /// Read from the table itself (`Scenario::fleet_from_table`); here for
    /// the schema.
    #[allow(dead_code)]
    pub(crate) vehicles: Option<Vec<RawFleetVehicle>>,
    pub(crate) betaflight: Option<RawBetaflight>,
}

/// The whole format: the top-level tables and everything in them.
pub fn schema() -> &'static Node {
    static SCHEMA: OnceLock<Node> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        let mut root = trace::<Sections>();
        if let Shape::Table(fields) = &mut root.shape
            && let Some((_, t)) = fields.iter_mut().find(|(n, _)| *n == "trajectory")
        {
            t.shape = crate::trajectory::schema();
        }
        root
    })
}
