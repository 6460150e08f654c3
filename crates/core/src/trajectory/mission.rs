//! Take-off and landing around a path: start on the ground, climb to the
//! path's start, fly it, descend to the ground.

use nalgebra::Vector3;

use super::{Reference, Trajectory, Waypoint, Waypoints};
use crate::params::{ParamError, positive};

/// When and how a [`Mission`] lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// `t_l`, s of simulated time.
    pub at: f64,
    /// Descent time, s.
    pub duration: f64,
    /// How far below the plane the descent aims, m (≥ 0).
    pub depth: f64,
}

/// A path trajectory between a take-off and a landing, each a rest-to-rest
/// minimum-jerk segment (as [`Waypoints`]):
///
/// - take-off (`takeoff` = `T_to` s): from the ground point below the path's
///   start, `(x₀, y₀, 0)`, up to the path's start; the path's own clock
///   starts at `T_to` (it is flown at `t − T_to`);
/// - landing (from `land_at` = `t_l` s, for `landing` s): from where the
///   path's reference is at `t_l` straight down to `depth` m below the
///   ground under it, `z = −depth`, then held there. Aiming a little below
///   the plane makes the position loop ask for less than the weight once
///   the vehicle is down, so it settles and stays pressed on the ground
///   (with `depth = 0` it would hover millimetres above it); with the
///   paper's `K_pt = 0.2` a depth of 0.1 m asks for 0.98 m g.
///
/// The yaw is held at the path's through both.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    path: Trajectory,
    takeoff: Option<(f64, Waypoints)>,
    landing: Option<(f64, Waypoints)>,
}

impl Mission {
    /// # Errors
    /// `mission.takeoff`, `mission.landing` unless positive;
    /// `mission.land_at` unless after the take-off; `trajectory.kind` when the
    /// trajectory is not a path (the loop's attitude schedule).
    pub fn new(
        path: Trajectory,
        takeoff: Option<f64>,
        landing: Option<Landing>,
    ) -> Result<Self, ParamError> {
        let start = match path.reference(0.0) {
            Reference::Path(p) => p,
            Reference::Velocity(_) | Reference::Attitude(_) | Reference::Rates(_) => {
                return Err(ParamError::new(
                    "trajectory.kind",
                    "take-off and landing need a path (hover, circle or waypoints), not an attitude schedule",
                ));
            }
        };
        let takeoff = match takeoff {
            None => None,
            Some(d) => {
                positive("mission.takeoff", d)?;
                let ground = Vector3::new(start.position.x, start.position.y, 0.0);
                Some((d, segment(ground, start.position, start.yaw, 0.0, d)?))
            }
        };
        let offset = takeoff.as_ref().map_or(0.0, |(d, _)| *d);
        let landing = match landing {
            None => None,
            Some(Landing {
                at,
                duration: d,
                depth,
            }) => {
                positive("mission.landing", d)?;
                if !(depth.is_finite() && depth >= 0.0) {
                    return Err(ParamError::new(
                        "mission.landing_depth",
                        format!("must be a finite distance >= 0 m, got {depth}"),
                    ));
                }
                if !(at.is_finite() && at >= offset) {
                    return Err(ParamError::new(
                        "mission.land_at",
                        format!(
                            "must be a finite time at or after the take-off ends ({offset} s), got {at}"
                        ),
                    ));
                }
                let Reference::Path(from) = path.reference(at - offset) else {
                    return Err(ParamError::new(
                        "trajectory.kind",
                        "landing needs a path, not an attitude schedule",
                    ));
                };
                let ground = Vector3::new(from.position.x, from.position.y, -depth);
                Some((at, segment(from.position, ground, from.yaw, at, at + d)?))
            }
        };
        Ok(Self {
            path,
            takeoff,
            landing,
        })
    }

    /// The path flown between take-off and landing.
    #[must_use]
    pub fn path(&self) -> &Trajectory {
        &self.path
    }

    /// The take-off time, s (0 without a take-off): the path's clock starts
    /// then.
    #[must_use]
    pub fn path_offset(&self) -> f64 {
        self.takeoff.as_ref().map_or(0.0, |(d, _)| *d)
    }

    /// The reference at `t` (s).
    #[must_use]
    pub fn sample(&self, t: f64) -> Reference {
        if let Some((at, segment)) = &self.landing
            && t >= *at
        {
            return Reference::Path(segment.sample(t));
        }
        match &self.takeoff {
            Some((d, segment)) if t < *d => Reference::Path(segment.sample(t)),
            _ => self.path.reference(t - self.path_offset()),
        }
    }
}

fn segment(
    from: Vector3<f64>,
    to: Vector3<f64>,
    yaw: f64,
    t0: f64,
    t1: f64,
) -> Result<Waypoints, ParamError> {
    Waypoints::new(vec![
        Waypoint {
            time: t0,
            position: from,
            yaw,
        },
        Waypoint {
            time: t1,
            position: to,
            yaw,
        },
    ])
}
