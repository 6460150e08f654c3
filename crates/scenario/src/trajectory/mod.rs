//! `[trajectory]`: the reference the vehicle flies, by `kind`: a hover, the
//! paper's circle and loop, timed waypoints.

pub mod circle;
pub mod hover;
pub mod loop_maneuver;
pub mod waypoints;

pub use circle::{Circle, RawCircle, RawYaw};
pub use hover::{Hover, RawHover};
pub use loop_maneuver::{Loop, RawLoop};
pub use waypoints::{RawWaypoint, RawWaypoints, Waypoint, Waypoints};

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::trajectory::Trajectory as CoreTrajectory;
use serde::{Serialize, de::DeserializeOwned};
use toml::{Table, Value};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::scene::SceneObject;
use crate::trace::{Node, Shape, fields_of, quoted};

/// `[trajectory]` as the file gives it, by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum RawTrajectory {
    /// `kind = "hover"`.
    Hover(RawHover),
    /// `kind = "circle"`.
    Circle(RawCircle),
    /// `kind = "loop"`.
    Loop(RawLoop),
    /// `kind = "waypoints"`.
    Waypoints(RawWaypoints),
}

/// `[trajectory]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Trajectory {
    /// A point.
    Hover(Hover),
    /// The paper's circle.
    Circle(Circle),
    /// The paper's loop.
    Loop(Loop),
    /// Timed waypoints.
    Waypoints(Waypoints),
}

/// The kinds, in the order messages list them.
pub const KINDS: &[&str] = &["hover", "circle", "loop", "waypoints"];

/// The keys of each kind (for [`crate::schema::schema`]).
pub(crate) fn schema() -> Shape {
    let fields: Vec<Vec<(&'static str, Node)>> = vec![
        fields_of::<RawHover>(),
        fields_of::<RawCircle>(),
        fields_of::<RawLoop>(),
        fields_of::<RawWaypoints>(),
    ];
    Shape::Kinds(KINDS.iter().copied().zip(fields).collect())
}

impl RawTrajectory {
    /// The kind's name.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Hover(_) => "hover",
            Self::Circle(_) => "circle",
            Self::Loop(_) => "loop",
            Self::Waypoints(_) => "waypoints",
        }
    }
}

/// Reads `[trajectory]` by its `kind`.
pub(crate) fn read(mut table: Table, cx: &Ctx<'_>) -> Result<RawTrajectory, ScenarioError> {
    const KEY: &str = "trajectory.kind";
    let kind = match table.remove("kind") {
        None => {
            return Err(cx.error(
                KEY,
                format!("missing key `kind` (one of {})", quoted(KINDS)),
            ));
        }
        Some(Value::String(s)) => s,
        Some(_) => {
            return Err(cx.error(
                KEY,
                format!("expected a string in quotes, one of {}", quoted(KINDS)),
            ));
        }
    };
    fn kind_of<T: DeserializeOwned>(
        t: Table,
        kind: &str,
        cx: &Ctx<'_>,
    ) -> Result<T, ScenarioError> {
        crate::read::value(Value::Table(t), "trajectory", Some(kind), cx)
    }
    Ok(match kind.as_str() {
        "hover" => RawTrajectory::Hover(kind_of(table, &kind, cx)?),
        "circle" => RawTrajectory::Circle(kind_of(table, &kind, cx)?),
        "loop" => RawTrajectory::Loop(kind_of(table, &kind, cx)?),
        "waypoints" => RawTrajectory::Waypoints(kind_of(table, &kind, cx)?),
        other => {
            let hint = crate::read::closest(other, KINDS.iter().copied())
                .map(|c| format!("; did you mean \"{c}\"?"))
                .unwrap_or_default();
            return Err(cx.error(
                KEY,
                format!(
                    "unknown trajectory kind \"{other}\": expected {}{hint}",
                    quoted(KINDS)
                ),
            ));
        }
    })
}

/// A trajectory built for the core, with what the rest of the scenario
/// needs of it.
pub(crate) struct Built {
    pub(crate) trajectory: CoreTrajectory,
    pub(crate) objects: Vec<SceneObject>,
    /// Where the vehicle starts by default when the reference gives no
    /// position at `t = 0` (the loop's attitude schedule), m.
    pub(crate) start: Vector3<f64>,
    /// The key the default start comes from, for errors about it.
    pub(crate) start_key: String,
}

/// `[trajectory]`, resolved and built for a vehicle whose full thrust is
/// `thrust_to_weight` times its weight.
pub(crate) fn resolve(
    raw: &RawTrajectory,
    thrust_to_weight: f64,
    cx: &Ctx<'_>,
) -> Result<(Trajectory, Built), ScenarioError> {
    Ok(match raw {
        RawTrajectory::Hover(h) => {
            let (r, b) = hover::resolve(h, cx)?;
            (Trajectory::Hover(r), b)
        }
        RawTrajectory::Circle(c) => {
            let (r, b) = circle::resolve(c, cx)?;
            (Trajectory::Circle(r), b)
        }
        RawTrajectory::Loop(l) => {
            let (r, b) = loop_maneuver::resolve(l, thrust_to_weight, cx)?;
            (Trajectory::Loop(r), b)
        }
        RawTrajectory::Waypoints(w) => {
            let (r, b) = waypoints::resolve(w, cx)?;
            (Trajectory::Waypoints(r), b)
        }
    })
}
