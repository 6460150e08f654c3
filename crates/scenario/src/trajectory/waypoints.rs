//! `kind = "waypoints"`: minimum-jerk segments through timed waypoints.

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::trajectory::{
    Trajectory as CoreTrajectory, Waypoint as CoreWaypoint, Waypoints as CoreWaypoints,
};
use serde::{Deserialize, Serialize};

use super::Built;
use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::limits::Limit;
use crate::number::short;
use crate::scene::SceneObject;

/// `kind = "waypoints"` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWaypoints {
    /// `[{ time, position, yaw }, ...]`.
    pub points: Vec<RawWaypoint>,
}

/// One waypoint as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWaypoint {
    /// s.
    pub time: f64,
    /// m.
    pub position: [f64; 3],
    /// rad (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
}

/// `kind = "waypoints"`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Waypoints {
    /// In time order.
    pub points: Vec<Waypoint>,
}

/// One waypoint, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Waypoint {
    /// s.
    pub time: f64,
    /// m.
    pub position: [f64; 3],
    /// rad.
    pub yaw: f64,
}

pub(crate) fn resolve(w: &RawWaypoints, cx: &Ctx<'_>) -> Result<(Waypoints, Built), ScenarioError> {
    const KEY: &str = "trajectory.points";
    if w.points.is_empty() {
        return Err(cx.error(
            KEY,
            "needs at least one waypoint: [{ time = 0.0, position = [x, y, z] }, ...]",
        ));
    }
    if w.points.len() > cx.limits.waypoints {
        return Err(cx
            .error(
                KEY,
                format!(
                    "{} waypoints, above the limit of {} ({})",
                    w.points.len(),
                    cx.limits.waypoints,
                    Limit::Waypoints.hint()
                ),
            )
            .over(Limit::Waypoints));
    }
    let mut points: Vec<Waypoint> = Vec::with_capacity(w.points.len());
    for (i, p) in w.points.iter().enumerate() {
        let key = format!("{KEY}[{i}]");
        let time = cx.finite(&format!("{key}.time"), p.time)?;
        if let Some(prev) = points.last()
            && time <= prev.time
        {
            return Err(cx.error(
                format!("{key}.time"),
                format!(
                    "waypoint {} is at {} s, not after waypoint {} at {} s (times must increase)",
                    i + 1,
                    short(time),
                    i,
                    short(prev.time)
                ),
            ));
        }
        points.push(Waypoint {
            time,
            position: cx.each(&format!("{key}.position"), p.position, Ctx::finite)?,
            yaw: cx.finite(&format!("{key}.yaw"), p.yaw.unwrap_or(0.0))?,
        });
    }
    let core: Vec<CoreWaypoint> = points
        .iter()
        .map(|p| CoreWaypoint {
            time: p.time,
            position: Vector3::from(p.position),
            yaw: p.yaw,
        })
        .collect();
    let objects = points
        .iter()
        .enumerate()
        .map(|(i, p)| SceneObject::Marker {
            position: Vector3::from(p.position),
            label: format!("{}", i + 1),
        })
        .collect();
    let start = Vector3::from(points[0].position);
    let core = CoreWaypoints::new(core).map_err(|e| cx.param("", e))?;
    let built = Built {
        trajectory: CoreTrajectory::Waypoints(core),
        objects,
        start,
        start_key: format!("{KEY}[0].position"),
    };
    Ok((Waypoints { points }, built))
}
