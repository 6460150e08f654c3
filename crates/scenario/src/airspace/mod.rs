//! The shared airspace: what a vehicle shares the air with and how it
//! meets it. `[[obstacles]]` (boxes, cylinders, spheres, fixed or moving),
//! `[contact]` (each vehicle's collision sphere and what a touch does),
//! `[downwash]` (the wake of a vehicle above), `[ranger]` (ray-cast range
//! sensors) and `[[vehicles]]` (several vehicles in one file). The laws
//! are `crates/world`'s; these are the format and its checks.

pub mod fleet;
pub mod obstacle;
pub mod rules;

use quatcopter_core::nalgebra::Vector3;
use serde::Serialize;

pub use fleet::{FleetVehicle, PilotName, RawFleetVehicle};
pub use obstacle::{Obstacle, ObstacleShapeName, RawObstacle, Solid};
pub use rules::{
    Contact, ContactResponse, Downwash, Ranger, RangerDirection, RawContact, RawDownwash,
    RawRanger, default_radius,
};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// One vehicle's view of the shared airspace, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Airspace {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Its collision sphere and what a touch does.
    pub contact: Contact,
    /// The wake model, when on.
    pub downwash: Option<Downwash>,
    /// Its range sensors, when it has them.
    pub ranger: Option<Ranger>,
}

/// The raw airspace sections of a scenario.
pub(crate) struct RawAirspace<'a> {
    pub(crate) obstacles: Option<&'a [RawObstacle]>,
    pub(crate) contact: Option<&'a RawContact>,
    pub(crate) downwash: Option<&'a RawDownwash>,
    pub(crate) ranger: Option<&'a RawRanger>,
}

/// The airspace of a vehicle with rotors at `arm` stepping at `dt` from
/// `start`: its sections resolved, and no obstacle where it starts.
pub(crate) fn resolve(
    raw: &RawAirspace<'_>,
    arm: (f64, f64),
    dt: f64,
    start: &Vector3<f64>,
    cx: &Ctx<'_>,
) -> Result<Airspace, ScenarioError> {
    let obstacles = obstacle::resolve(raw.obstacles.unwrap_or(&[]), cx)?;
    let contact = rules::resolve_contact(raw.contact, arm, cx)?;
    for (i, o) in obstacles.iter().enumerate() {
        let d = (start - o.centre(0.0)).norm();
        if d < o.solid.bounding_radius() + contact.radius && inside(o, start, contact.radius) {
            return Err(cx.error(
                format!("obstacles[{i}]"),
                format!(
                    "the vehicle starts at ({}, {}, {}) m, inside `{}` or touching it (its sphere has radius {} m): move one of them",
                    start.x, start.y, start.z, o.name, contact.radius
                ),
            ));
        }
    }
    Ok(Airspace {
        obstacles,
        contact,
        downwash: raw
            .downwash
            .map(|d| rules::resolve_downwash(d, cx))
            .transpose()?,
        ranger: raw
            .ranger
            .map(|r| rules::resolve_ranger(r, dt, cx))
            .transpose()?,
    })
}

/// Whether a sphere of `radius` at `p` reaches into obstacle `o` at
/// `t = 0` (an exact test for each solid, in the obstacle's frame); a
/// centre on or over a box's or a cylinder's top stands on it.
fn inside(o: &Obstacle, p: &Vector3<f64>, radius: f64) -> bool {
    let d = p - o.centre(0.0);
    let (s, c) = o.yaw.sin_cos();
    let local = Vector3::new(c * d.x + s * d.y, -s * d.x + c * d.y, d.z);
    // On or over a flat top is standing on it (as on the ground), not in it.
    let over = match o.solid {
        Solid::Box { size } => local.x.abs() <= 0.5 * size[0] && local.y.abs() <= 0.5 * size[1],
        Solid::Cylinder { radius: r, .. } => local.xy().norm() <= r,
        Solid::Sphere { .. } => false,
    };
    if over && local.z >= o.solid.half_height() {
        return false;
    }
    let gap = match o.solid {
        Solid::Sphere { radius: r } => local.norm() - r,
        Solid::Box { size } => {
            let q = local.abs() - 0.5 * Vector3::from(size);
            q.map(|x| x.max(0.0)).norm() + q.max().min(0.0)
        }
        Solid::Cylinder { radius: r, height } => {
            let qx = local.xy().norm() - r;
            let qz = local.z.abs() - 0.5 * height;
            qx.max(0.0).hypot(qz.max(0.0)) + qx.max(qz).min(0.0)
        }
    };
    gap < radius
}
