//! Offboard setpoints, converted: SET_POSITION_TARGET_LOCAL_NED and
//! SET_ATTITUDE_TARGET as the world autopilot's [`Setpoint`]s, at the
//! cascade stage they name (pure functions of the message and the vehicle).
//!
//! SET_POSITION_TARGET_LOCAL_NED, by its `type_mask` (a set bit ignores a
//! field):
//! - position x, y, z given: a position setpoint, with the velocity and
//!   acceleration fed forward when given too;
//! - else velocity vx, vy, vz given: a velocity setpoint (acceleration fed
//!   forward when given);
//! - yaw and yaw rate each when given (and not NaN).
//!
//! Other combinations (a position on some axes only, accelerations alone,
//! forces) are not flown: [`position_target`] says why. Frames:
//! `MAV_FRAME_LOCAL_NED` (the local origin), `MAV_FRAME_LOCAL_OFFSET_NED`
//! (position relative to the vehicle), `MAV_FRAME_BODY_NED` (vectors
//! turned by the heading, position relative to the vehicle),
//! `MAV_FRAME_BODY_OFFSET_NED` (the same).
//!
//! SET_ATTITUDE_TARGET: the attitude `q` (FRD → NED) with the body rates
//! fed forward when given, or (attitude ignored) the body rates alone;
//! both with the collective thrust, normalised 0 … 1 of full thrust (or
//! `thrust_body`'s −z when `THRUST_BODY_SET`), which is `thrust × T/W_max`
//! times the weight.

use mavlink::dialects::common::{
    AttitudeTargetTypemask as A, MavFrame, PositionTargetTypemask as P, SET_ATTITUDE_TARGET_DATA,
    SET_POSITION_TARGET_LOCAL_NED_DATA,
};
use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};
use quatcopter_core::math::frames;

use crate::ned::NedState;
use crate::world::{Setpoint, Snapshot};

/// The vehicle as a setpoint's frame needs it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Here {
    /// m, inertial (ENU).
    pub(crate) position_i: Vector3<f64>,
    /// Heading, quatcopter's yaw, rad.
    pub(crate) yaw: f64,
    /// Full collective thrust, × m g.
    pub(crate) max_thrust_to_weight: f64,
}

impl Here {
    /// The vehicle of snapshot `s`.
    pub(crate) fn of(s: &Snapshot) -> Self {
        Self {
            position_i: s.vehicle.position_i.into(),
            yaw: NedState::of(s).yaw(),
            max_thrust_to_weight: s.flight.max_thrust_to_weight,
        }
    }
}

fn all_finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn given(mask: P, bits: P) -> bool {
    !mask.intersects(bits)
}

/// The world setpoint of a SET_POSITION_TARGET_LOCAL_NED.
///
/// # Errors
/// An unsupported frame or field combination, or a value that is not
/// finite: the message says which.
pub(crate) fn position_target(
    m: &SET_POSITION_TARGET_LOCAL_NED_DATA,
    here: &Here,
) -> Result<Setpoint, String> {
    let mask = m.type_mask;
    if mask.contains(P::POSITION_TARGET_TYPEMASK_FORCE_SET) {
        return Err("force setpoints (FORCE_SET) are not supported".into());
    }
    let (offset, body) = match m.coordinate_frame {
        MavFrame::MAV_FRAME_LOCAL_NED => (false, false),
        MavFrame::MAV_FRAME_LOCAL_OFFSET_NED => (true, false),
        MavFrame::MAV_FRAME_BODY_NED | MavFrame::MAV_FRAME_BODY_OFFSET_NED => (true, true),
        f => {
            return Err(format!(
                "frame {f:?} is not supported; use MAV_FRAME_LOCAL_NED, LOCAL_OFFSET_NED, BODY_NED or BODY_OFFSET_NED"
            ));
        }
    };
    // Body frames: x forward along the heading, y right, z down.
    let turn =
        Rotation3::from_axis_angle(&Vector3::z_axis(), here.yaw - core::f64::consts::FRAC_PI_2);
    let vector = |x: f32, y: f32, z: f32| -> Vector3<f64> {
        let v = Vector3::new(f64::from(x), f64::from(y), f64::from(z));
        // In a body frame (x forward, y right) the vector is turned by the
        // heading: as NED at heading 0, then turned.
        let enu = frames::ned_to_enu(&v);
        if body { turn * enu } else { enu }
    };
    let pos_bits = P::POSITION_TARGET_TYPEMASK_X_IGNORE
        | P::POSITION_TARGET_TYPEMASK_Y_IGNORE
        | P::POSITION_TARGET_TYPEMASK_Z_IGNORE;
    let vel_bits = P::POSITION_TARGET_TYPEMASK_VX_IGNORE
        | P::POSITION_TARGET_TYPEMASK_VY_IGNORE
        | P::POSITION_TARGET_TYPEMASK_VZ_IGNORE;
    let acc_bits = P::POSITION_TARGET_TYPEMASK_AX_IGNORE
        | P::POSITION_TARGET_TYPEMASK_AY_IGNORE
        | P::POSITION_TARGET_TYPEMASK_AZ_IGNORE;
    let part = |bits: P, name: &str, values: [f32; 3]| -> Result<Option<Vector3<f64>>, String> {
        if given(mask, bits) {
            if all_finite(&values) {
                Ok(Some(vector(values[0], values[1], values[2])))
            } else {
                Err(format!("{name} has a value that is not finite: {values:?}"))
            }
        } else if mask.contains(bits) {
            Ok(None)
        } else {
            Err(format!(
                "{name} is given on some axes only (type_mask {:#06x}); give all three or none",
                mask.bits()
            ))
        }
    };
    let position = part(pos_bits, "the position", [m.x, m.y, m.z])?;
    let velocity = part(vel_bits, "the velocity", [m.vx, m.vy, m.vz])?;
    let acceleration = part(acc_bits, "the acceleration", [m.afx, m.afy, m.afz])?;
    let yaw = (given(mask, P::POSITION_TARGET_TYPEMASK_YAW_IGNORE) && m.yaw.is_finite())
        .then(|| frames::yaw_from_heading(f64::from(m.yaw)));
    let yaw_rate = (given(mask, P::POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE)
        && m.yaw_rate.is_finite())
    // A clockwise rate seen from above (NED's down axis) is negative about up.
    .then(|| -f64::from(m.yaw_rate));
    match (position, velocity) {
        (Some(p), v) => Ok(Setpoint::Position {
            position: (if offset { here.position_i + p } else { p }).into(),
            velocity: v.map(Into::into),
            acceleration: acceleration.map(Into::into),
            yaw,
            yaw_rate,
        }),
        (None, Some(v)) => Ok(Setpoint::Velocity {
            velocity: v.into(),
            acceleration: acceleration.map(Into::into),
            yaw,
            yaw_rate,
        }),
        (None, None) => Err(format!(
            "neither a position nor a velocity is given (type_mask {:#06x}): acceleration-only setpoints are not supported",
            mask.bits()
        )),
    }
}

/// The world setpoint of a SET_ATTITUDE_TARGET.
///
/// # Errors
/// Ignored thrust, no attitude and no rates, or a value that is not
/// finite.
pub(crate) fn attitude_target(
    m: &SET_ATTITUDE_TARGET_DATA,
    here: &Here,
) -> Result<Setpoint, String> {
    let mask = m.type_mask;
    let thrust = if mask.contains(A::ATTITUDE_TARGET_TYPEMASK_THRUST_BODY_SET) {
        -m.thrust_body[2]
    } else if mask.contains(A::ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE) {
        return Err("the thrust is ignored (THROTTLE_IGNORE): this vehicle needs one".into());
    } else {
        m.thrust
    };
    if !(thrust.is_finite() && (0.0..=1.0).contains(&thrust)) {
        return Err(format!(
            "the thrust must be in [0, 1] of full thrust, got {thrust}"
        ));
    }
    let thrust = f64::from(thrust) * here.max_thrust_to_weight;
    let rate_bits = A::ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
        | A::ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
        | A::ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE;
    let rates = if mask.intersects(rate_bits) {
        if !mask.contains(rate_bits) {
            return Err("body rates are given on some axes only; give all three or none".into());
        }
        None
    } else {
        let r = [m.body_roll_rate, m.body_pitch_rate, m.body_yaw_rate];
        if !all_finite(&r) {
            return Err(format!("the body rates are not finite: {r:?}"));
        }
        let frd = Vector3::new(f64::from(r[0]), f64::from(r[1]), f64::from(r[2]));
        Some(frames::frd_to_flu(&frd))
    };
    if mask.contains(A::ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE) {
        let rates = rates.ok_or("both the attitude and the body rates are ignored")?;
        return Ok(Setpoint::Rates {
            rates: rates.into(),
            thrust,
        });
    }
    let q = m.q.map(f64::from);
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(n.is_finite() && (0.5..=2.0).contains(&n)) {
        return Err(format!(
            "the attitude q = {:?} is not a unit quaternion",
            m.q
        ));
    }
    let q_ned = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    let q = frames::attitude_from_ned(&q_ned);
    Ok(Setpoint::Attitude {
        attitude: [q.w, q.i, q.j, q.k],
        thrust,
        rates: rates.map(Into::into),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use core::f64::consts::FRAC_PI_2;

    fn here() -> Here {
        Here {
            position_i: Vector3::new(1.0, 2.0, 3.0),
            yaw: FRAC_PI_2,
            max_thrust_to_weight: 2.0,
        }
    }

    fn target(mask: P, frame: MavFrame) -> SET_POSITION_TARGET_LOCAL_NED_DATA {
        SET_POSITION_TARGET_LOCAL_NED_DATA {
            time_boot_ms: 0,
            x: 5.0,
            y: 1.0,
            z: -4.0,
            vx: 0.5,
            vy: -1.0,
            vz: 0.2,
            afx: 0.0,
            afy: 0.0,
            afz: 0.0,
            yaw: 0.0,
            yaw_rate: 0.5,
            type_mask: mask,
            target_system: 1,
            target_component: 1,
            coordinate_frame: frame,
        }
    }

    const ACC: P = P::POSITION_TARGET_TYPEMASK_AX_IGNORE
        .union(P::POSITION_TARGET_TYPEMASK_AY_IGNORE)
        .union(P::POSITION_TARGET_TYPEMASK_AZ_IGNORE);
    const VEL: P = P::POSITION_TARGET_TYPEMASK_VX_IGNORE
        .union(P::POSITION_TARGET_TYPEMASK_VY_IGNORE)
        .union(P::POSITION_TARGET_TYPEMASK_VZ_IGNORE);
    const POS: P = P::POSITION_TARGET_TYPEMASK_X_IGNORE
        .union(P::POSITION_TARGET_TYPEMASK_Y_IGNORE)
        .union(P::POSITION_TARGET_TYPEMASK_Z_IGNORE);

    #[test]
    fn a_position_in_ned_is_one_in_enu() {
        let m = target(
            ACC | VEL | P::POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE,
            MavFrame::MAV_FRAME_LOCAL_NED,
        );
        let Setpoint::Position {
            position,
            velocity,
            yaw,
            yaw_rate,
            ..
        } = position_target(&m, &here()).unwrap()
        else {
            panic!()
        };
        // North 5, east 1, down −4: x (east) 1, y (north) 5, z (up) 4.
        assert_eq!(position, [1.0, 5.0, 4.0]);
        assert_eq!(velocity, None);
        // Heading 0 (north) is our yaw 90°.
        assert_relative_eq!(yaw.unwrap(), FRAC_PI_2, epsilon = 1e-12);
        assert_eq!(yaw_rate, None);
    }

    #[test]
    fn a_body_velocity_turns_with_the_heading() {
        // Facing north (our yaw 90°): forward 0.5 is north, right −1.0 is
        // 1.0 to the left, west (x −1), down 0.2 is z −0.2.
        let m = target(
            POS | ACC | P::POSITION_TARGET_TYPEMASK_YAW_IGNORE,
            MavFrame::MAV_FRAME_BODY_NED,
        );
        let Setpoint::Velocity {
            velocity,
            yaw,
            yaw_rate,
            ..
        } = position_target(&m, &here()).unwrap()
        else {
            panic!()
        };
        assert_relative_eq!(
            Vector3::from(velocity),
            Vector3::new(-1.0, 0.5, -0.2),
            epsilon = 1e-7
        );
        assert_eq!(yaw, None);
        // 0.5 rad/s clockwise is −0.5 about up.
        assert_eq!(yaw_rate, Some(-0.5));
    }

    #[test]
    fn partial_masks_and_nans_are_refused() {
        let m = target(
            P::POSITION_TARGET_TYPEMASK_X_IGNORE | VEL | ACC,
            MavFrame::MAV_FRAME_LOCAL_NED,
        );
        assert!(
            position_target(&m, &here())
                .unwrap_err()
                .contains("some axes")
        );
        let mut m = target(VEL | ACC, MavFrame::MAV_FRAME_LOCAL_NED);
        m.y = f32::NAN;
        assert!(
            position_target(&m, &here())
                .unwrap_err()
                .contains("not finite")
        );
        let m = target(POS | VEL | ACC, MavFrame::MAV_FRAME_LOCAL_NED);
        assert!(position_target(&m, &here()).is_err());
        let m = target(VEL | ACC, MavFrame::MAV_FRAME_GLOBAL_INT);
        assert!(position_target(&m, &here()).unwrap_err().contains("frame"));
    }

    #[test]
    fn attitude_and_rates_targets() {
        // Level, heading 0 (north), half thrust: our yaw 90°, T/W 1.0.
        let mut m = SET_ATTITUDE_TARGET_DATA {
            time_boot_ms: 0,
            q: [1.0, 0.0, 0.0, 0.0],
            body_roll_rate: 0.1,
            body_pitch_rate: 0.2,
            body_yaw_rate: 0.3,
            thrust: 0.5,
            target_system: 1,
            target_component: 1,
            type_mask: A::empty(),
            thrust_body: [0.0; 3],
        };
        let Setpoint::Attitude {
            attitude,
            thrust,
            rates,
        } = attitude_target(&m, &here()).unwrap()
        else {
            panic!()
        };
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            attitude[0],
            attitude[1],
            attitude[2],
            attitude[3],
        ));
        let north = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
        assert!(q.angle_to(&north) < 1e-12);
        assert_eq!(thrust, 1.0);
        assert_relative_eq!(
            Vector3::from(rates.unwrap()),
            Vector3::new(0.1, -0.2, -0.3),
            epsilon = 1e-7
        );
        m.type_mask = A::ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE;
        assert!(matches!(
            attitude_target(&m, &here()).unwrap(),
            Setpoint::Rates { .. }
        ));
        m.thrust = 1.5;
        assert!(attitude_target(&m, &here()).unwrap_err().contains("[0, 1]"));
    }
}
