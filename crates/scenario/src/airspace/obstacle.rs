//! `[[obstacles]]`: boxes, cylinders and spheres standing in the world,
//! each fixed or moving at a constant velocity. The vehicles can hit them
//! and their range sensors see them (`crates/world`'s airspace).

use quatcopter_core::nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `obstacles[].shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ObstacleShapeName {
    /// A box of `size` (full extents along x, y, z before the yaw).
    Box,
    /// An upright cylinder (axis along z) of `radius` and `height`.
    Cylinder,
    /// A sphere of `radius`.
    Sphere,
}

/// One `[[obstacles]]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawObstacle {
    /// Its name in collisions and drawings (default `obstacle-<i>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `"box"`, `"cylinder"` or `"sphere"`.
    pub shape: ObstacleShapeName,
    /// A box's full extents, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<[f64; 3]>,
    /// A cylinder's or a sphere's radius, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// A cylinder's height, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Its centre at `t = 0`, m.
    pub position: [f64; 3],
    /// Its heading about z, rad (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
    /// m/s (default 0: it stands still).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
}

/// An obstacle's solid, its dimensions resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Solid {
    /// Full extents along the obstacle's x, y, z, m.
    Box {
        /// m.
        size: [f64; 3],
    },
    /// Upright, axis along z.
    Cylinder {
        /// m.
        radius: f64,
        /// m.
        height: f64,
    },
    /// A sphere.
    Sphere {
        /// m.
        radius: f64,
    },
}

impl Solid {
    /// Half its height, m: its top is this far above its centre.
    #[must_use]
    pub fn half_height(&self) -> f64 {
        match *self {
            Self::Box { size } => 0.5 * size[2],
            Self::Cylinder { height, .. } => 0.5 * height,
            Self::Sphere { radius } => radius,
        }
    }

    /// Whether its top is a flat face a vehicle can stand on (a box's, a
    /// cylinder's).
    #[must_use]
    pub fn has_flat_top(&self) -> bool {
        !matches!(self, Self::Sphere { .. })
    }

    /// The radius of the sphere about its centre that holds it, m.
    #[must_use]
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Self::Box { size } => 0.5 * Vector3::from(size).norm(),
            Self::Cylinder { radius, height } => radius.hypot(0.5 * height),
            Self::Sphere { radius } => radius,
        }
    }
}

/// One `[[obstacles]]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Obstacle {
    /// Unique among the obstacles.
    pub name: String,
    /// Its shape and size.
    #[serde(flatten)]
    pub solid: Solid,
    /// Its centre at `t = 0`, m.
    pub position: [f64; 3],
    /// rad about z.
    pub yaw: f64,
    /// m/s.
    pub velocity: [f64; 3],
}

impl Obstacle {
    /// Its centre at time `t` (s), m: `position + velocity · t`.
    ///
    /// ```
    /// use quatcopter_scenario::airspace::{Obstacle, Solid};
    /// let o = Obstacle { name: "crate".into(), solid: Solid::Sphere { radius: 1.0 },
    ///     position: [1.0, 0.0, 2.0], yaw: 0.0, velocity: [0.5, 0.0, 0.0] };
    /// assert_eq!(o.centre(2.0).x, 2.0);
    /// ```
    #[must_use]
    pub fn centre(&self, t: f64) -> Vector3<f64> {
        Vector3::from(self.position) + Vector3::from(self.velocity) * t
    }

    /// Whether it moves.
    #[must_use]
    pub fn moves(&self) -> bool {
        self.velocity != [0.0; 3]
    }
}

/// The obstacles, resolved: each size positive, each name unique.
pub(crate) fn resolve(raw: &[RawObstacle], cx: &Ctx<'_>) -> Result<Vec<Obstacle>, ScenarioError> {
    let mut out: Vec<Obstacle> = Vec::with_capacity(raw.len());
    for (i, o) in raw.iter().enumerate() {
        let at = |k: &str| format!("obstacles[{i}].{k}");
        let need = |k: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
            let v = v.ok_or_else(|| {
                cx.error(
                    format!("obstacles[{i}]"),
                    format!("a {} needs `{k}` (m, > 0)", name_of(o.shape)),
                )
            })?;
            cx.positive(&at(k), v)
        };
        let unused = |k: &str, given: bool| -> Result<(), ScenarioError> {
            if given {
                Err(cx.error(
                    at(k),
                    format!(
                        "a {} has no `{k}`: {}",
                        name_of(o.shape),
                        match o.shape {
                            ObstacleShapeName::Box => "give `size = [x, y, z]` (m)",
                            ObstacleShapeName::Cylinder => "give `radius` and `height` (m)",
                            ObstacleShapeName::Sphere => "give `radius` (m)",
                        }
                    ),
                ))
            } else {
                Ok(())
            }
        };
        let solid = match o.shape {
            ObstacleShapeName::Box => {
                unused("radius", o.radius.is_some())?;
                unused("height", o.height.is_some())?;
                let size = o.size.ok_or_else(|| {
                    cx.error(
                        format!("obstacles[{i}]"),
                        "a box needs `size = [x, y, z]` (its full extents, m, each > 0)",
                    )
                })?;
                for (j, s) in size.iter().enumerate() {
                    cx.positive(&format!("obstacles[{i}].size[{j}]"), *s)?;
                }
                Solid::Box { size }
            }
            ObstacleShapeName::Cylinder => {
                unused("size", o.size.is_some())?;
                Solid::Cylinder {
                    radius: need("radius", o.radius)?,
                    height: need("height", o.height)?,
                }
            }
            ObstacleShapeName::Sphere => {
                unused("size", o.size.is_some())?;
                unused("height", o.height.is_some())?;
                Solid::Sphere {
                    radius: need("radius", o.radius)?,
                }
            }
        };
        for (j, x) in o.position.iter().enumerate() {
            cx.finite(&format!("obstacles[{i}].position[{j}]"), *x)?;
        }
        let velocity = o.velocity.unwrap_or([0.0; 3]);
        for (j, x) in velocity.iter().enumerate() {
            cx.finite(&format!("obstacles[{i}].velocity[{j}]"), *x)?;
        }
        let yaw = cx.finite(&at("yaw"), o.yaw.unwrap_or(0.0))?;
        let name = o.name.clone().unwrap_or_else(|| format!("obstacle-{i}"));
        if name.trim().is_empty() {
            return Err(cx.error(at("name"), "must not be empty"));
        }
        if let Some(j) = out.iter().position(|p| p.name == name) {
            return Err(cx.error(
                at("name"),
                format!(
                    "`{name}` is already the name of obstacles[{j}]: obstacle names are unique"
                ),
            ));
        }
        out.push(Obstacle {
            name,
            solid,
            position: o.position,
            yaw,
            velocity,
        });
    }
    Ok(out)
}

fn name_of(shape: ObstacleShapeName) -> &'static str {
    match shape {
        ObstacleShapeName::Box => "box",
        ObstacleShapeName::Cylinder => "cylinder",
        ObstacleShapeName::Sphere => "sphere",
    }
}
