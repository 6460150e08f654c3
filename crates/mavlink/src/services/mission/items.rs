//! The mission protocol's items, as the world autopilot's [`MissionItem`]s
//! (pure conversions; positions through
//! [`quatcopter_core::environment::geodetic`], headings through
//! [`quatcopter_core::math::frames`]).
//!
//! Items keep their order and count (MAVLink item `i` is world item `i`, so
//! MISSION_CURRENT and MISSION_ITEM_REACHED carry the world mission's
//! indices), and a download gives back the items exactly as uploaded.
//!
//! | MAVLink | world | parameters read |
//! |---|---|---|
//! | `NAV_WAYPOINT` (16) | waypoint | 1 hold s, 2 acceptance radius m (0: the `NAV_ACC_RAD` setting), 4 yaw ° (NaN: keep), position |
//! | `NAV_LOITER_TIME` (19) | loiter | 1 time s, position (lat = lon = 0: here) |
//! | `NAV_RETURN_TO_LAUNCH` (20) | return | — |
//! | `NAV_LAND` (21) | land | 4 yaw °, lat/lon (0 or NaN: here) |
//! | `NAV_TAKEOFF` (22) | take-off | 4 yaw °, altitude |
//! | `NAV_DELAY` (93) | delay | 1 delay s (−1, a time of day, is not supported) |
//! | `DO_CHANGE_SPEED` (178) | change speed | 2 speed m/s (≤ 0: no change) |
//!
//! Positions are in `MAV_FRAME_GLOBAL(_INT)` (altitude above mean sea
//! level) or `MAV_FRAME_GLOBAL_RELATIVE_ALT(_INT)` (above home);
//! `MAV_FRAME_MISSION` for the items without one. Yaws are MAVLink headings
//! (degrees from north, clockwise). Any
//! other command or frame makes the upload fail with
//! `MAV_MISSION_UNSUPPORTED` / `MAV_MISSION_UNSUPPORTED_FRAME`, naming the
//! item.

use mavlink::dialects::common::{
    MISSION_ITEM_DATA, MISSION_ITEM_INT_DATA, MavCmd, MavFrame, MavMissionResult,
};
use nalgebra::Vector3;
use quatcopter_core::environment::geodetic::{Geodetic, Origin, from_e7, to_e7};
use quatcopter_core::math::frames;

use crate::world::MissionItem;

/// An item the conversion refused: its sequence number, the result to
/// acknowledge with and why.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Refused {
    /// The item's `seq`.
    pub(crate) seq: u16,
    /// `MAV_MISSION_UNSUPPORTED`, `..._UNSUPPORTED_FRAME`, `..._INVALID_PARAMn`.
    pub(crate) result: MavMissionResult,
    /// What is wrong.
    pub(crate) reason: String,
}

fn yaw(deg: f32) -> Option<f64> {
    deg.is_finite()
        .then(|| frames::yaw_from_heading(f64::from(deg).to_radians()))
}

fn global(frame: MavFrame) -> Option<bool> {
    match frame {
        MavFrame::MAV_FRAME_GLOBAL | MavFrame::MAV_FRAME_GLOBAL_INT => Some(false),
        MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT => {
            Some(true)
        }
        _ => None,
    }
}

/// The local point of an item's position: `x`, `y` degrees × 10⁷, `z` m
/// above mean sea level or above home (`relative`).
fn local(
    origin: &Origin,
    home: &Vector3<f64>,
    x: i32,
    y: i32,
    z: f32,
    relative: bool,
) -> Vector3<f64> {
    let altitude = if relative {
        origin.point().altitude + home.z + f64::from(z)
    } else {
        f64::from(z)
    };
    origin.to_local(&Geodetic {
        latitude: from_e7(x),
        longitude: from_e7(y),
        altitude,
    })
}

/// The world mission of MAVLink `items` (in order), with `home` (local, m)
/// for altitudes above home.
///
/// # Errors
/// The first item with an unsupported command or frame, or a parameter
/// out of range.
pub(crate) fn to_world(
    items: &[MISSION_ITEM_INT_DATA],
    origin: &Origin,
    home: &Vector3<f64>,
) -> Result<Vec<MissionItem>, Refused> {
    items
        .iter()
        .map(|i| item_to_live(i, origin, home))
        .collect()
}

fn item_to_live(
    i: &MISSION_ITEM_INT_DATA,
    origin: &Origin,
    home: &Vector3<f64>,
) -> Result<MissionItem, Refused> {
    let refuse = |result, reason: String| Refused {
        seq: i.seq,
        result,
        reason: format!("mission item {} ({:?}): {reason}", i.seq, i.command),
    };
    let positioned = |i: &MISSION_ITEM_INT_DATA| -> Result<Vector3<f64>, Refused> {
        let relative = global(i.frame).ok_or_else(|| {
            refuse(
                MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME,
                format!(
                    "frame {:?} is not supported; use MAV_FRAME_GLOBAL_RELATIVE_ALT_INT or MAV_FRAME_GLOBAL_INT",
                    i.frame
                ),
            )
        })?;
        if !i.z.is_finite() {
            return Err(refuse(
                MavMissionResult::MAV_MISSION_INVALID_PARAM7,
                format!("altitude must be a finite number of m, got {}", i.z),
            ));
        }
        Ok(local(origin, home, i.x, i.y, i.z, relative))
    };
    let here = |i: &MISSION_ITEM_INT_DATA| i.x == 0 && i.y == 0;
    Ok(match i.command {
        MavCmd::MAV_CMD_NAV_WAYPOINT => {
            let hold = if i.param1.is_finite() {
                f64::from(i.param1).max(0.0)
            } else {
                0.0
            };
            let radius = (i.param2.is_finite() && i.param2 > 0.0).then(|| f64::from(i.param2));
            MissionItem::Waypoint {
                position: positioned(i)?.into(),
                hold,
                acceptance_radius: radius,
                yaw: yaw(i.param4),
            }
        }
        MavCmd::MAV_CMD_NAV_LOITER_TIME => {
            if !(i.param1.is_finite() && i.param1 >= 0.0) {
                return Err(refuse(
                    MavMissionResult::MAV_MISSION_INVALID_PARAM1,
                    format!("loiter time must be >= 0 s, got {}", i.param1),
                ));
            }
            MissionItem::LoiterTime {
                position: if here(i) {
                    None
                } else {
                    Some(positioned(i)?.into())
                },
                time: f64::from(i.param1),
                yaw: None,
            }
        }
        MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH => MissionItem::ReturnToLaunch,
        MavCmd::MAV_CMD_NAV_LAND => MissionItem::Land {
            position: if here(i) {
                None
            } else {
                let p = positioned(i)?;
                Some([p.x, p.y])
            },
            yaw: yaw(i.param4),
        },
        MavCmd::MAV_CMD_NAV_TAKEOFF => {
            let relative = global(i.frame).unwrap_or(true);
            if !i.z.is_finite() {
                return Err(refuse(
                    MavMissionResult::MAV_MISSION_INVALID_PARAM7,
                    format!(
                        "take-off altitude must be a finite number of m, got {}",
                        i.z
                    ),
                ));
            }
            let z = if relative {
                home.z + f64::from(i.z)
            } else {
                f64::from(i.z) - origin.point().altitude
            };
            MissionItem::Takeoff {
                altitude: z,
                yaw: yaw(i.param4),
            }
        }
        MavCmd::MAV_CMD_NAV_DELAY => {
            if !(i.param1.is_finite() && i.param1 >= 0.0) {
                return Err(refuse(
                    MavMissionResult::MAV_MISSION_INVALID_PARAM1,
                    format!(
                        "only a delay in s (param1 >= 0) is supported, not a time of day; got {}",
                        i.param1
                    ),
                ));
            }
            MissionItem::Delay {
                time: f64::from(i.param1),
            }
        }
        MavCmd::MAV_CMD_DO_CHANGE_SPEED => {
            if i.param2.is_finite() && i.param2 > 0.0 {
                MissionItem::ChangeSpeed {
                    speed: f64::from(i.param2),
                }
            } else {
                // "No change": a delay of nothing keeps the item's place.
                MissionItem::Delay { time: 0.0 }
            }
        }
        other => {
            return Err(refuse(
                MavMissionResult::MAV_MISSION_UNSUPPORTED,
                format!(
                    "{other:?} is not supported; supported: NAV_WAYPOINT, NAV_LOITER_TIME, NAV_RETURN_TO_LAUNCH, NAV_LAND, NAV_TAKEOFF, NAV_DELAY, DO_CHANGE_SPEED"
                ),
            ));
        }
    })
}

/// A legacy MISSION_ITEM (degrees as floats) as a MISSION_ITEM_INT.
#[must_use]
pub(crate) fn from_float(i: &MISSION_ITEM_DATA) -> MISSION_ITEM_INT_DATA {
    let positioned = global(i.frame).is_some();
    let e7 = |v: f32| {
        if positioned {
            to_e7(f64::from(v))
        } else {
            v as i32
        }
    };
    MISSION_ITEM_INT_DATA {
        param1: i.param1,
        param2: i.param2,
        param3: i.param3,
        param4: i.param4,
        x: e7(i.x),
        y: e7(i.y),
        z: i.z,
        seq: i.seq,
        command: i.command,
        target_system: i.target_system,
        target_component: i.target_component,
        frame: match i.frame {
            MavFrame::MAV_FRAME_GLOBAL => MavFrame::MAV_FRAME_GLOBAL_INT,
            MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT => MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
            f => f,
        },
        current: i.current,
        autocontinue: i.autocontinue,
        mission_type: i.mission_type,
    }
}

/// A MISSION_ITEM_INT as a legacy MISSION_ITEM (for MISSION_REQUEST).
#[must_use]
pub(crate) fn to_float(i: &MISSION_ITEM_INT_DATA) -> MISSION_ITEM_DATA {
    let positioned = global(i.frame).is_some();
    let deg = |v: i32| {
        if positioned {
            from_e7(v) as f32
        } else {
            v as f32
        }
    };
    MISSION_ITEM_DATA {
        param1: i.param1,
        param2: i.param2,
        param3: i.param3,
        param4: i.param4,
        x: deg(i.x),
        y: deg(i.y),
        z: i.z,
        seq: i.seq,
        command: i.command,
        target_system: i.target_system,
        target_component: i.target_component,
        frame: match i.frame {
            MavFrame::MAV_FRAME_GLOBAL_INT => MavFrame::MAV_FRAME_GLOBAL,
            MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT => MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            f => f,
        },
        current: i.current,
        autocontinue: i.autocontinue,
        mission_type: i.mission_type,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use mavlink::dialects::common::MavMissionType;

    fn origin() -> Origin {
        let g = Origin::PX4_SITL;
        Origin::new(g.latitude, g.longitude, g.altitude).unwrap()
    }

    fn item(
        seq: u16,
        command: MavCmd,
        frame: MavFrame,
        g: Geodetic,
        params: [f32; 4],
    ) -> MISSION_ITEM_INT_DATA {
        MISSION_ITEM_INT_DATA {
            param1: params[0],
            param2: params[1],
            param3: params[2],
            param4: params[3],
            x: to_e7(g.latitude),
            y: to_e7(g.longitude),
            z: g.altitude as f32,
            seq,
            command,
            target_system: 1,
            target_component: 1,
            frame,
            current: 0,
            autocontinue: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        }
    }

    #[test]
    fn waypoints_land_where_the_projection_says() {
        let o = origin();
        let home = Vector3::new(0.0, 0.0, 0.0);
        let target = Vector3::new(10.0, -20.0, 5.0);
        let g = o.to_geodetic(&target);
        let rel = Geodetic { altitude: 5.0, ..g };
        let items = [
            item(
                0,
                MavCmd::MAV_CMD_NAV_TAKEOFF,
                MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                rel,
                [f32::NAN; 4],
            ),
            item(
                1,
                MavCmd::MAV_CMD_NAV_WAYPOINT,
                MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                rel,
                [2.0, 0.5, 0.0, 90.0],
            ),
            item(
                2,
                MavCmd::MAV_CMD_NAV_WAYPOINT,
                MavFrame::MAV_FRAME_GLOBAL_INT,
                g,
                [0.0, 0.0, 0.0, f32::NAN],
            ),
        ];
        let world = to_world(&items, &o, &home).unwrap();
        assert_eq!(
            world[0],
            MissionItem::Takeoff {
                altitude: 5.0,
                yaw: None
            }
        );
        let MissionItem::Waypoint {
            position,
            hold,
            acceptance_radius,
            yaw,
        } = world[1]
        else {
            panic!()
        };
        // 1e-7° is about 1 cm: the integer positions round to it.
        assert_relative_eq!(Vector3::from(position), target, epsilon = 0.01);
        assert_eq!((hold, acceptance_radius), (2.0, Some(0.5)));
        // Heading 90° (east) is our yaw 0.
        assert_relative_eq!(yaw.unwrap(), 0.0, epsilon = 1e-12);
        let MissionItem::Waypoint {
            position,
            acceptance_radius,
            yaw,
            ..
        } = world[2]
        else {
            panic!()
        };
        assert_relative_eq!(Vector3::from(position), target, epsilon = 0.01);
        assert_eq!((acceptance_radius, yaw), (None, None));
    }

    #[test]
    fn unsupported_items_name_themselves() {
        let o = origin();
        let g = o.point();
        let bad = [
            item(
                0,
                MavCmd::MAV_CMD_NAV_WAYPOINT,
                MavFrame::MAV_FRAME_GLOBAL_INT,
                g,
                [0.0; 4],
            ),
            item(
                1,
                MavCmd::MAV_CMD_DO_SET_SERVO,
                MavFrame::MAV_FRAME_MISSION,
                g,
                [0.0; 4],
            ),
        ];
        let e = to_world(&bad, &o, &Vector3::zeros()).unwrap_err();
        assert_eq!(e.seq, 1);
        assert_eq!(e.result, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        assert!(e.reason.contains("DO_SET_SERVO"), "{}", e.reason);
        let frame = [item(
            0,
            MavCmd::MAV_CMD_NAV_WAYPOINT,
            MavFrame::MAV_FRAME_LOCAL_NED,
            g,
            [0.0; 4],
        )];
        let e = to_world(&frame, &o, &Vector3::zeros()).unwrap_err();
        assert_eq!(e.result, MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME);
    }

    #[test]
    fn float_items_round_trip() {
        let o = origin();
        let i = item(
            3,
            MavCmd::MAV_CMD_NAV_WAYPOINT,
            MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
            o.point(),
            [1.0, 2.0, 3.0, 4.0],
        );
        let f = to_float(&i);
        assert_eq!(f.frame, MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT);
        let back = from_float(&f);
        assert_eq!(back.frame, i.frame);
        // A float carries latitude to about 4e-6° (0.4 m) here.
        assert!(
            (back.x - i.x).abs() <= 40 && (back.y - i.y).abs() <= 40,
            "{back:?}"
        );
    }
}
