//! Missions: a list of items the autopilot flies one after the other
//! ([`crate::FlightMode::Mission`]), in the inertial frame (x, y horizontal, z up,
//! m). A front end converts its own form (MAVLink's geodetic items) into
//! these; their order and count are kept, so item `i` here is item `i`
//! there.

use serde::{Deserialize, Serialize};

use crate::error::{
    CommandError, MAX_DISTANCE, MAX_GO_TO_SPEED, check_above_ground, check_positive, check_range,
    check_vector, check_yaw,
};

/// At most this many items in a mission.
pub const MAX_ITEMS: usize = 1000;
/// A hold, a loiter or a delay lasts at most this long, s.
pub const MAX_WAIT: f64 = 3600.0;

/// One mission item.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "item", rename_all = "snake_case", deny_unknown_fields)]
pub enum MissionItem {
    /// Climb straight up to `altitude` m (inertial z) from where the
    /// vehicle is (from the ground: a take-off).
    Takeoff {
        /// Target z, m.
        altitude: f64,
        /// Yaw to turn to, rad (default: keep).
        #[serde(default)]
        yaw: Option<f64>,
    },
    /// Fly to `position`; reached within `acceptance_radius` m once the
    /// path has arrived; then hold there `hold` s.
    Waypoint {
        /// m, inertial.
        position: [f64; 3],
        /// s.
        #[serde(default)]
        hold: f64,
        /// m (default: the `acceptance_radius` setting).
        #[serde(default)]
        acceptance_radius: Option<f64>,
        /// rad (default: keep).
        #[serde(default)]
        yaw: Option<f64>,
    },
    /// Fly to `position` (default: stay) and hold `time` s; reached on
    /// arrival.
    LoiterTime {
        /// m, inertial (default: where the vehicle is).
        #[serde(default)]
        position: Option<[f64; 3]>,
        /// s.
        time: f64,
        /// rad (default: keep).
        #[serde(default)]
        yaw: Option<f64>,
    },
    /// Fly to above `position` (x, y; default: here) and land; reached
    /// once landed.
    Land {
        /// m, inertial (x, y).
        #[serde(default)]
        position: Option<[f64; 2]>,
        /// rad (default: keep).
        #[serde(default)]
        yaw: Option<f64>,
    },
    /// Return home and land; reached once landed.
    ReturnToLaunch,
    /// From here on, fly between waypoints at up to `speed` m/s.
    ChangeSpeed {
        /// m/s.
        speed: f64,
    },
    /// Hold where the vehicle is for `time` s.
    Delay {
        /// s.
        time: f64,
    },
}

fn check_wait(field: &str, t: f64) -> Result<f64, CommandError> {
    check_range("mission", field, t, 0.0, MAX_WAIT)
}

fn check_item_yaw(field: &str, yaw: Option<f64>) -> Result<(), CommandError> {
    if let Some(y) = yaw {
        check_yaw("mission", field, y)?;
    }
    Ok(())
}

/// Checks every item of a mission: finite numbers in range, at most
/// [`MAX_ITEMS`], positions within [`MAX_DISTANCE`] and not below a ground.
///
/// # Errors
/// The first item that is wrong, with its index and field.
pub fn check(items: &[MissionItem], ground: bool) -> Result<(), CommandError> {
    const C: &str = "mission";
    if items.len() > MAX_ITEMS {
        return Err(CommandError::new(
            C,
            "items",
            format!("has {} items; at most {MAX_ITEMS}", items.len()),
        ));
    }
    for (i, item) in items.iter().enumerate() {
        let f = |name: &str| format!("items[{i}].{name}");
        let below = |z: f64| check_above_ground(C, &f("position[2]"), z, ground);
        match *item {
            MissionItem::Takeoff { altitude, yaw } => {
                check_range(C, &f("altitude"), altitude, -MAX_DISTANCE, MAX_DISTANCE)?;
                if ground && altitude <= 0.0 {
                    return Err(CommandError::new(
                        C,
                        f("altitude"),
                        format!("must be above the ground (z > 0), got {altitude}"),
                    ));
                }
                check_item_yaw(&f("yaw"), yaw)?;
            }
            MissionItem::Waypoint {
                position,
                hold,
                acceptance_radius,
                yaw,
            } => {
                check_vector(C, &f("position"), position, MAX_DISTANCE)?;
                below(position[2])?;
                check_wait(&f("hold"), hold)?;
                if let Some(r) = acceptance_radius {
                    check_positive(C, &f("acceptance_radius"), r, MAX_DISTANCE, "m")?;
                }
                check_item_yaw(&f("yaw"), yaw)?;
            }
            MissionItem::LoiterTime {
                position,
                time,
                yaw,
            } => {
                if let Some(p) = position {
                    check_vector(C, &f("position"), p, MAX_DISTANCE)?;
                    below(p[2])?;
                }
                check_wait(&f("time"), time)?;
                check_item_yaw(&f("yaw"), yaw)?;
            }
            MissionItem::Land { position, yaw } => {
                if let Some([x, y]) = position {
                    check_vector(C, &f("position"), [x, y, 0.0], MAX_DISTANCE)?;
                }
                check_item_yaw(&f("yaw"), yaw)?;
            }
            MissionItem::ReturnToLaunch => {}
            MissionItem::ChangeSpeed { speed } => {
                check_positive(C, &f("speed"), speed, MAX_GO_TO_SPEED, "m/s")?;
            }
            MissionItem::Delay { time } => {
                check_wait(&f("time"), time)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_names_the_item_and_field() {
        let ok = [
            MissionItem::Takeoff {
                altitude: 5.0,
                yaw: None,
            },
            MissionItem::Waypoint {
                position: [10.0, 0.0, 5.0],
                hold: 1.0,
                acceptance_radius: Some(0.5),
                yaw: None,
            },
            MissionItem::ReturnToLaunch,
        ];
        check(&ok, true).unwrap();
        let mut bad = ok;
        bad[1] = MissionItem::Waypoint {
            position: [10.0, f64::NAN, 5.0],
            hold: 1.0,
            acceptance_radius: None,
            yaw: None,
        };
        let e = check(&bad, true).unwrap_err();
        assert_eq!(e.field, "items[1].position[1]");
        bad[1] = MissionItem::Waypoint {
            position: [10.0, 0.0, -1.0],
            hold: 1.0,
            acceptance_radius: None,
            yaw: None,
        };
        assert_eq!(check(&bad, true).unwrap_err().field, "items[1].position[2]");
        assert!(check(&bad, false).is_ok());
    }
}
