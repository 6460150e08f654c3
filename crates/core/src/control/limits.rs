//! The limits of a real vehicle's position controller, as PX4's
//! multicopter position control keeps them
//! (`src/modules/mc_pos_control/PositionControl/PositionControl.cpp` and
//! `ControlMath.cpp` of PX4-Autopilot): an option of the cascade
//! ([`crate::control::CascadeConfig::limits`]), off in the paper and in
//! every built-in scenario.
//!
//! Eq. (9) is a position loop inside a velocity loop: with
//! `v_sp = ṙ_d + (K_pt / K_vt) (r_d − r)` it reads
//! `a = K_vt (v_sp − ṙ) (+ r̈_d)`. With limits, two laws join it:
//!
//! 1. [`velocity_setpoint`]: `v_sp` bounded — its horizontal part to
//!    `v_xy` (the position term first, the path's velocity with what is
//!    left, as PX4's `constrainXY`), its vertical part to `[−v_down, v_up]`
//!    — so a far setpoint is approached at a bounded speed instead of with
//!    an acceleration that grows with the distance;
//! 2. [`limit_thrust`]: the specific force `f = a + g e_z` the cascade asks
//!    of the rotors kept within what they give: its vertical part first,
//!    within `[f_min, f_max]`, then its horizontal part within the tilt
//!    limit `θ_max` and what is left of `f_max` (PX4's vertical priority),
//!    so a large horizontal demand tilts no further than `θ_max` and never
//!    takes the thrust that holds the altitude.
//!
//! Between them eq. (9)'s velocity term ([`velocity_command`]) turns `v_sp`
//! into `a`; after them eqs. (10)–(12) turn `f` into the thrust and the
//! tilt as without limits.
//!
//! [`velocity_command`]: crate::control::velocity_command

use nalgebra::Vector3;

use super::Gains;
use crate::math::lanes::lanes_fields;
use crate::math::real::{Real, select};
use crate::params::{ParamError, positive};
use crate::trajectory::PathPoint;

/// The limits as a scenario or a front end sets them (PX4's parameter for
/// each in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PositionLimits {
    /// The most the body z axis tilts from the vertical, rad, in
    /// `(0, π/2)` (`MPC_TILTMAX_AIR`, 45°).
    pub tilt: f64,
    /// The horizontal speed the position loop asks for at most, m/s
    /// (`MPC_XY_VEL_MAX`, 12).
    pub speed_horizontal: f64,
    /// The climb speed it asks for at most, m/s (`MPC_Z_VEL_MAX_UP`, 3).
    pub speed_up: f64,
    /// The descent speed it asks for at most, m/s (`MPC_Z_VEL_MAX_DN`,
    /// 1.5).
    pub speed_down: f64,
    /// The most collective thrust asked for, as a fraction of the rotors'
    /// full thrust `4 k Ω_max²`, in `(0, 1]` (`MPC_THR_MAX`, 1).
    pub thrust_max: f64,
    /// The least, in `[0, thrust_max)` (`MPC_THR_MIN`, 0.12): the vehicle
    /// never asks for free fall and never turns over to push down.
    pub thrust_min: f64,
}

impl PositionLimits {
    /// PX4's multicopter defaults (each field's doc names them).
    #[must_use]
    pub fn px4() -> Self {
        Self {
            tilt: 45_f64.to_radians(),
            speed_horizontal: 12.0,
            speed_up: 3.0,
            speed_down: 1.5,
            thrust_max: 1.0,
            thrust_min: 0.12,
        }
    }

    /// Checks every field, naming it as a scenario does
    /// (`controller.limits.tilt`, ...).
    ///
    /// # Errors
    /// `tilt` outside `(0, π/2)`, a speed not finite and positive,
    /// `thrust_max` outside `(0, 1]`, `thrust_min` outside
    /// `[0, thrust_max)`.
    pub fn check(&self) -> Result<(), ParamError> {
        if !(self.tilt > 0.0 && self.tilt < core::f64::consts::FRAC_PI_2) {
            return Err(ParamError::new(
                "controller.limits.tilt",
                format!("must be in (0, π/2) rad, got {}", self.tilt),
            ));
        }
        positive("controller.limits.speed_horizontal", self.speed_horizontal)?;
        positive("controller.limits.speed_up", self.speed_up)?;
        positive("controller.limits.speed_down", self.speed_down)?;
        if !(self.thrust_max > 0.0 && self.thrust_max <= 1.0) {
            return Err(ParamError::new(
                "controller.limits.thrust_max",
                format!(
                    "must be in (0, 1] (a fraction of full thrust), got {}",
                    self.thrust_max
                ),
            ));
        }
        if !(self.thrust_min >= 0.0 && self.thrust_min < self.thrust_max) {
            return Err(ParamError::new(
                "controller.limits.thrust_min",
                format!(
                    "must be in [0, thrust_max = {}), got {}",
                    self.thrust_max, self.thrust_min
                ),
            ));
        }
        Ok(())
    }
}

/// The speeds [`velocity_setpoint`] keeps `v_sp` within, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedLimits<T: Real = f64> {
    /// `v_xy`: the horizontal part's norm at most.
    pub horizontal: T,
    /// `v_up`: the vertical part at most.
    pub up: T,
    /// `v_down`: minus the vertical part at most.
    pub down: T,
}

lanes_fields!(SpeedLimits {
    horizontal,
    up,
    down
});

/// What [`limit_thrust`] keeps the specific force `f = a + g e_z` within.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustLimits<T: Real = f64> {
    /// `tan θ_max`.
    pub tan_tilt: T,
    /// `f_min`, `f_max`: the collective thrust per unit mass, m/s².
    pub min: T,
    pub max: T,
}

lanes_fields!(ThrustLimits { tan_tilt, min, max });

impl SpeedLimits {
    /// Those of `limits`.
    #[must_use]
    pub fn of(limits: &PositionLimits) -> Self {
        Self {
            horizontal: limits.speed_horizontal,
            up: limits.speed_up,
            down: limits.speed_down,
        }
    }
}

impl ThrustLimits {
    /// Those of `limits` for a vehicle of mass `mass` (kg) whose rotors give
    /// `full_thrust` (N) at full speed.
    #[must_use]
    pub fn of(limits: &PositionLimits, full_thrust: f64, mass: f64) -> Self {
        Self {
            tan_tilt: limits.tilt.tan(),
            min: limits.thrust_min * full_thrust / mass,
            max: limits.thrust_max * full_thrust / mass,
        }
    }
}

/// Eq. (9)'s velocity setpoint, bounded: `v_sp = v_p + ṙ_d` with the
/// position term `v_p = (K_pt / K_vt) (r_d − r)` (0 where `velocity_only`:
/// a velocity reference has no position), its horizontal part kept within
/// `v_xy` — `v_p` first (cut to `v_xy` when longer), then as much of
/// `ṙ_d` as fits (`v_p + s ṙ_d`, the largest `s ∈ [0, 1]` within `v_xy`) —
/// and its vertical part within `[−v_down, v_up]`, m/s, inertial.
///
/// Within the limits `K_vt (v_sp − ṙ)` is eq. (9)'s acceleration; a far
/// setpoint is approached at `v_xy` (and `v_up`, `v_down`).
///
/// ```
/// # use quatcopter_core::control::{Gains, SpeedLimits, velocity_setpoint};
/// # use quatcopter_core::trajectory::PathPoint;
/// # use nalgebra::Vector3;
/// let gains = Gains::uniform(1.0, 2.0);
/// let limits = SpeedLimits { horizontal: 2.0, up: 1.0, down: 0.5 };
/// // 30 m ahead and 10 m below: eq. (9) alone would ask 15 m/s and 5 m/s.
/// let far = PathPoint::hold(Vector3::new(30.0, 0.0, -10.0), 0.0);
/// let v = velocity_setpoint(&gains, &Vector3::zeros(), &far, false, &limits);
/// assert!((v - Vector3::new(2.0, 0.0, -0.5)).norm() < 1e-15);
/// // Near, it is eq. (9)'s: (K_pt / K_vt) (r_d − r).
/// let near = PathPoint::hold(Vector3::new(1.0, 0.5, 0.5), 0.0);
/// let v = velocity_setpoint(&gains, &Vector3::zeros(), &near, false, &limits);
/// assert!((v - Vector3::new(0.5, 0.25, 0.25)).norm() < 1e-15);
/// ```
#[must_use]
#[inline(always)]
pub fn velocity_setpoint<T: Real>(
    gains: &Gains<T>,
    position_i: &Vector3<T>,
    reference: &PathPoint<T>,
    velocity_only: T::Mask,
    limits: &SpeedLimits<T>,
) -> Vector3<T> {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let error = reference.position - position_i;
    let ratio = Vector3::new(
        gains.kp.x / gains.kv.x,
        gains.kp.y / gains.kv.y,
        gains.kp.z / gains.kv.z,
    );
    let p = select(
        velocity_only,
        Vector3::new(zero, zero, zero),
        ratio.component_mul(&error),
    );
    let f = &reference.velocity;
    let max = limits.horizontal;
    let (px, py, fx, fy) = (p.x, p.y, f.x, f.y);
    let (sx, sy) = (px + fx, py + fy);
    let within = (sx * sx + sy * sy).le(max * max);
    // The position term alone too long: cut to v_xy along it.
    let np = (px * px + py * py).sqrt();
    let long = np.ge(max);
    let cut = max / T::select(long, np, one);
    // Else the largest s in [0, 1] with |p + s f| = v_xy: the positive root
    // of |f|² s² + 2 (p·f) s + |p|² − v_xy² = 0 (c < 0), in the form without
    // cancellation for either sign of b.
    let a = fx * fx + fy * fy;
    let b = px * fx + py * fy;
    let c = px * px + py * py - max * max;
    let root = (b * b - a * c).max(zero).sqrt();
    let up = b.ge(zero);
    let num = T::select(up, -c, root - b);
    let den = T::select(up, b + root, a);
    let den = T::select(den.gt(zero), den, one);
    let s = (num / den).clamp(zero, one);
    let (bx, by) = (px + s * fx, py + s * fy);
    let x = T::select(within, sx, T::select(long, px * cut, bx));
    let y = T::select(within, sy, T::select(long, py * cut, by));
    let z = (p.z + f.z).clamp(-limits.down, limits.up);
    Vector3::new(x, y, z)
}

/// The commanded acceleration `a` (m/s², inertial) kept within what the
/// rotors give, vertical first: with `f = a + g e_z` (the specific force
/// asked of the rotors),
///
/// - `f_z ← clamp(f_z, f_min, f_max)`,
/// - `‖f_xy‖ ← min(‖f_xy‖, f_z tan θ_max, √(f_max² − f_z²))` (its
///   direction kept),
///
/// and `a ← f − g e_z`. So the thrust direction tilts at most `θ_max`, the
/// collective thrust `m ‖f‖` stays within `[m f_min, m f_max]`, and a
/// horizontal demand is cut before the vertical one: the altitude is held
/// whenever the rotors can hold it.
///
/// ```
/// # use quatcopter_core::control::{ThrustLimits, limit_thrust};
/// # use nalgebra::Vector3;
/// let g = 9.81;
/// let limits = ThrustLimits { tan_tilt: 35_f64.to_radians().tan(), min: 1.0, max: 18.0 };
/// // 20 m/s² sideways asked while holding altitude.
/// let a = limit_thrust(&Vector3::new(20.0, 0.0, 0.0), g, &limits);
/// let f = a + Vector3::new(0.0, 0.0, g);
/// assert!((f.z - g).abs() < 1e-12, "the vertical part is kept");
/// assert!((f.x.atan2(f.z) - 35_f64.to_radians()).abs() < 1e-12, "tilted to the limit");
/// // A climb and a sideways demand beyond the rotors: the climb first.
/// let a = limit_thrust(&Vector3::new(0.0, 30.0, 15.0), g, &limits);
/// let f = a + Vector3::new(0.0, 0.0, g);
/// assert!((f.z - 18.0).abs() < 1e-12 && f.y.abs() < 1e-12);
/// ```
#[must_use]
#[inline(always)]
pub fn limit_thrust<T: Real>(
    acceleration_i: &Vector3<T>,
    gravity: T,
    limits: &ThrustLimits<T>,
) -> Vector3<T> {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let fz = (acceleration_i.z + gravity).clamp(limits.min, limits.max);
    let (fx, fy) = (acceleration_i.x, acceleration_i.y);
    let h = (fx * fx + fy * fy).sqrt();
    let left = (limits.max * limits.max - fz * fz).max(zero).sqrt();
    let most = (fz * limits.tan_tilt).min(left);
    let over = h.gt(most);
    let scale = T::select(over, most / T::select(over, h, one), one);
    Vector3::new(fx * scale, fy * scale, fz - gravity)
}

/// The limits the cascade's law reads, derived once for its vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LimitLaw<T: Real> {
    pub speeds: SpeedLimits<T>,
    pub thrust: ThrustLimits<T>,
}

lanes_fields!(LimitLaw { speeds, thrust });

#[cfg(test)]
mod tests {
    use core::f64::consts::FRAC_PI_4;

    use super::*;
    use crate::control::{acceleration_command, velocity_command};
    use crate::trajectory::VelocityPoint;

    const G: f64 = 9.81;

    fn point(position: [f64; 3], velocity: [f64; 3]) -> PathPoint {
        PathPoint {
            position: position.into(),
            velocity: velocity.into(),
            acceleration: Vector3::zeros(),
            yaw: 0.0,
        }
    }

    fn speeds() -> SpeedLimits {
        SpeedLimits {
            horizontal: 3.0,
            up: 2.0,
            down: 1.0,
        }
    }

    /// Within the limits, the velocity loop gives eq. (9)'s acceleration.
    #[test]
    fn within_the_limits_it_is_eq_9() {
        let gains = Gains {
            kp: Vector3::new(1.0, 0.8, 1.5),
            kv: Vector3::new(2.0, 1.6, 2.5),
        };
        for (r, v, reference) in [
            ([0.0, 0.0, 5.0], [0.0; 3], point([0.5, -0.5, 5.2], [0.0; 3])),
            (
                [1.0, 2.0, 3.0],
                [0.3, -0.2, 0.1],
                point([1.2, 2.1, 3.0], [1.0, 0.5, 0.2]),
            ),
            (
                [0.0; 3],
                [1.0, 1.0, 0.0],
                point([0.0; 3], [-1.0, 1.0, -0.5]),
            ),
        ] {
            let (r, v) = (Vector3::from(r), Vector3::from(v));
            let sp = velocity_setpoint(&gains, &r, &reference, false, &speeds());
            let via = VelocityPoint {
                velocity: sp,
                acceleration: Vector3::zeros(),
                yaw: 0.0,
            };
            let a = velocity_command(&gains, &v, &via, false);
            let eq9 = acceleration_command(&gains, &r, &v, &reference, false);
            assert!((a - eq9).norm() < 1e-12, "{a} vs {eq9}");
        }
    }

    /// A table of setpoints and the velocity asked, as PX4's
    /// `PositionControlTest.cpp` (`VelocityLimit`) drives its law.
    #[test]
    fn far_setpoints_are_approached_at_the_bounded_speed() {
        let gains = Gains::uniform(1.0, 1.0);
        let l = speeds();
        // (position error r_d − r, path velocity, velocity asked)
        let s = 3.0 / 2.0_f64.sqrt();
        let table: [([f64; 3], [f64; 3], [f64; 3]); 7] = [
            // Far: the position term cut to 3 m/s, the vertical to its limits.
            ([10.0, 10.0, 10.0], [0.0; 3], [s, s, 2.0]),
            ([-40.0, 0.0, -10.0], [0.0; 3], [-3.0, 0.0, -1.0]),
            // Near with a path velocity: both, summed.
            ([1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 1.0, 0.0]),
            // The position term first, then what fits of the path's velocity
            // (|(2, 0) + s (0, 4)| = 3: s = √5/4).
            ([2.0, 0.0, 0.0], [0.0, 4.0, 0.0], [2.0, 5.0_f64.sqrt(), 0.0]),
            // A position term beyond the limit drops the path's velocity.
            ([5.0, 0.0, 0.0], [0.0, 4.0, 0.0], [3.0, 0.0, 0.0]),
            // A velocity alone (no position term): cut to the limit.
            ([0.0; 3], [6.0, 8.0, -3.0], [1.8, 2.4, -1.0]),
            // Against the path velocity (b < 0): |(2, 0) + s (−8, 0)|... within.
            ([2.0, 0.0, 0.0], [-8.0, 0.0, 0.0], [-3.0, 0.0, 0.0]),
        ];
        for (error, velocity, wanted) in table {
            let reference = point(error, velocity);
            let v = velocity_setpoint(&gains, &Vector3::zeros(), &reference, false, &l);
            assert!(
                (v - Vector3::from(wanted)).norm() < 1e-12,
                "{error:?} {velocity:?}: {v} vs {wanted:?}"
            );
            assert!(v.xy().norm() <= 3.0 + 1e-12);
        }
        // A velocity reference has no position term.
        let reference = point([100.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        let v = velocity_setpoint(&gains, &Vector3::zeros(), &reference, true, &l);
        assert_eq!(v, Vector3::new(1.0, 0.0, 0.0));
    }

    /// The last row above: p = (2, 0), f = (−8, 0): |p + f| = 6 > 3, and
    /// |p + s f| = 3 at s = 5/8 (p − 5 = −3).
    #[test]
    fn against_the_path_velocity_the_root_is_the_positive_one() {
        let gains = Gains::uniform(1.0, 1.0);
        let v = velocity_setpoint(
            &gains,
            &Vector3::zeros(),
            &point([2.0, 0.0, 0.0], [-8.0, 0.0, 0.0]),
            false,
            &speeds(),
        );
        assert!((v.x + 3.0).abs() < 1e-12, "{v}");
    }

    fn thrust() -> ThrustLimits {
        ThrustLimits {
            tan_tilt: FRAC_PI_4.tan(),
            min: 1.2,
            max: 2.0 * G,
        }
    }

    fn tilt(f: &Vector3<f64>) -> f64 {
        f.xy().norm().atan2(f.z)
    }

    /// A table of commanded accelerations and the specific force kept, as
    /// `PositionControlTest.cpp` (`TiltLimit`, `PositionControlMaxThrustLimit`,
    /// `PositionControlMinThrustLimit`).
    #[test]
    fn thrust_is_kept_vertical_first_within_the_tilt() {
        let l = thrust();
        let up = Vector3::new(0.0, 0.0, G);
        // Within every limit: unchanged.
        for a in [[1.0, -2.0, 0.5], [0.0; 3], [3.0, 3.0, -5.0]] {
            let a = Vector3::from(a);
            assert!((limit_thrust(&a, G, &l) - a).norm() < 1e-12);
        }
        // Beyond the tilt: tilted to 45°, the vertical part kept.
        let f = limit_thrust(&Vector3::new(30.0, 40.0, 0.0), G, &l) + up;
        assert!((tilt(&f) - FRAC_PI_4).abs() < 1e-12);
        assert!((f.z - G).abs() < 1e-12);
        assert!((f.y / f.x - 4.0 / 3.0).abs() < 1e-12, "direction kept");
        // A climb at the thrust limit: no horizontal left.
        let f = limit_thrust(&Vector3::new(5.0, 0.0, 30.0), G, &l) + up;
        assert!((f - Vector3::new(0.0, 0.0, 2.0 * G)).norm() < 1e-12);
        // A climb below it: the horizontal gets what is left of f_max.
        let f = limit_thrust(&Vector3::new(30.0, 0.0, 0.5 * G), G, &l) + up;
        assert!((f.z - 1.5 * G).abs() < 1e-12);
        assert!((f.norm() - 2.0 * G).abs() < 1e-12);
        assert!(tilt(&f) <= FRAC_PI_4 + 1e-12);
        // Free fall and a push down asked: the least thrust, upright-ish.
        let f = limit_thrust(&Vector3::new(0.0, 0.0, -30.0), G, &l) + up;
        assert!((f - Vector3::new(0.0, 0.0, 1.2)).norm() < 1e-12);
        let f = limit_thrust(&Vector3::new(10.0, 0.0, -G), G, &l) + up;
        assert!((f.z - 1.2).abs() < 1e-12 && (f.x - 1.2).abs() < 1e-12);
    }

    #[test]
    fn settings_are_checked_with_their_key() {
        assert!(PositionLimits::px4().check().is_ok());
        for (change, key) in [
            (
                PositionLimits {
                    tilt: 2.0,
                    ..PositionLimits::px4()
                },
                "controller.limits.tilt",
            ),
            (
                PositionLimits {
                    speed_up: 0.0,
                    ..PositionLimits::px4()
                },
                "controller.limits.speed_up",
            ),
            (
                PositionLimits {
                    thrust_max: 1.5,
                    ..PositionLimits::px4()
                },
                "controller.limits.thrust_max",
            ),
            (
                PositionLimits {
                    thrust_min: 0.5,
                    thrust_max: 0.4,
                    ..PositionLimits::px4()
                },
                "controller.limits.thrust_min",
            ),
        ] {
            assert_eq!(change.check().unwrap_err().field, key);
        }
    }
}
