//! The stages of the paper's Fig. 2 as blocks: each holds the parameters of
//! one law of [`crate::control`] and calls it (no law is written twice).

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use crate::control::{
    AttitudeError, Gains, Mixer, ThrustTilt, acceleration_command, actuator_voltages,
    attitude_error, attitude_torque, thrust_and_tilt,
};
use crate::trajectory::PathPoint;
use crate::vehicle::Motor;

/// Trajectory control, eq. (9): see [`acceleration_command`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionControl {
    /// `K_pt, K_vt`, 1/s², 1/s.
    pub gains: Gains,
    /// Add the `acceleration_d` input (`r̈_d`; not in the paper).
    pub feedforward: bool,
}

impl PositionControl {
    /// `a`, m/s², inertial.
    #[must_use]
    #[inline]
    pub fn output(
        &self,
        position: &Vector3<f64>,
        velocity: &Vector3<f64>,
        position_d: Vector3<f64>,
        velocity_d: Vector3<f64>,
        acceleration_d: Vector3<f64>,
    ) -> Vector3<f64> {
        let reference = PathPoint {
            position: position_d,
            velocity: velocity_d,
            acceleration: acceleration_d,
            yaw: 0.0,
        };
        acceleration_command(
            &self.gains,
            position,
            velocity,
            &reference,
            self.feedforward,
        )
    }
}

/// Thrust and tilt, eqs. (10)–(12): see [`thrust_and_tilt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustTiltBlock {
    /// `m`, kg (the vehicle's unless given).
    pub mass: f64,
    /// `g`, m/s² (the environment's unless given).
    pub gravity: f64,
}

impl ThrustTiltBlock {
    /// `F` (N), `φ_d`, `θ_d` (rad) for the acceleration `a` and yaw `ψ_d`.
    #[must_use]
    #[inline]
    pub fn output(&self, acceleration: &Vector3<f64>, yaw: f64) -> ThrustTilt {
        thrust_and_tilt(acceleration, yaw, self.mass, self.gravity)
    }
}

/// Attitude control, eq. (8): see [`attitude_error`] and [`attitude_torque`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeControl {
    /// `K_pr, K_vr`, 1/s², 1/s.
    pub gains: Gains,
    /// How `e` is measured.
    pub error: AttitudeError,
    /// Diagonal of `I`, kg·m² (the vehicle's).
    pub inertia: Vector3<f64>,
}

impl AttitudeControl {
    /// `(e, τ)`: the error (rad) and the torque [N·m, body].
    #[must_use]
    #[inline]
    pub fn output(
        &self,
        attitude: &UnitQuaternion<f64>,
        rates: &Vector3<f64>,
        attitude_d: &UnitQuaternion<f64>,
        rates_d: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let e = attitude_error(self.error, attitude, attitude_d);
        let tau = attitude_torque(&self.gains, &self.inertia, rates, &e, rates_d);
        (e, tau)
    }
}

/// The mixer, eq. (3)⁻¹: see [`Mixer`].
pub type MixerBlock = Mixer;

/// Actuator control, eq. (13): see [`actuator_voltages`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// The vehicle's motor.
    pub motor: Motor,
    /// `k_m`, 1/s.
    pub gain: f64,
}

impl Actuator {
    /// `U1..U4`.
    #[must_use]
    #[inline]
    pub fn output(&self, speeds: &Vector4<f64>, speeds_d: &Vector4<f64>) -> Vector4<f64> {
        actuator_voltages(&self.motor, self.gain, speeds, speeds_d)
    }
}

/// Thrust from a thrust-to-weight ratio: `F = ratio · m · g` (how an
/// attitude schedule gives its thrust), N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weight {
    /// kg.
    pub mass: f64,
    /// m/s².
    pub gravity: f64,
}

impl Weight {
    /// `F`, N.
    #[must_use]
    #[inline]
    pub fn thrust(&self, ratio: f64) -> f64 {
        ratio * self.mass * self.gravity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_control_is_eq_9_with_optional_feedforward() {
        let mut p = PositionControl {
            gains: Gains::uniform(0.2, 0.75),
            feedforward: false,
        };
        let (r, v) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.0, -0.2));
        let (rd, vd, ad) = (Vector3::new(2.0, 2.0, 2.0), Vector3::zeros(), Vector3::x());
        let a = p.output(&r, &v, rd, vd, ad);
        let want = Vector3::new(0.2 - 0.075, 0.0, -0.2 + 0.15);
        assert!((a - want).norm() < 1e-15);
        p.feedforward = true;
        assert!((p.output(&r, &v, rd, vd, ad) - (want + ad)).norm() < 1e-15);
    }

    #[test]
    fn thrust_tilt_hovers_level() {
        let b = ThrustTiltBlock {
            mass: 1.5,
            gravity: 9.81,
        };
        let tt = b.output(&Vector3::zeros(), 0.3);
        assert!((tt.thrust - 1.5 * 9.81).abs() < 1e-12);
        assert_eq!((tt.roll, tt.pitch), (0.0, 0.0));
    }

    #[test]
    fn attitude_control_at_the_goal_only_cancels_the_gyroscopic_torque() {
        let b = AttitudeControl {
            gains: Gains::uniform(100.0, 20.0),
            error: AttitudeError::Geodesic,
            inertia: Vector3::new(0.025, 0.025, 0.03),
        };
        let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let w = Vector3::new(0.5, -0.2, 1.0);
        let (e, tau) = b.output(&q, &w, &q, &w);
        assert!(e.norm() < 1e-15);
        let gyro = w.cross(&b.inertia.component_mul(&w));
        assert!((tau - gyro).norm() < 1e-15);
    }

    #[test]
    fn actuator_holds_the_set_point() {
        let a = Actuator {
            motor: Motor::from_time_constant(1000.0, 0.05).unwrap(),
            gain: 100.0,
        };
        let s = Vector4::repeat(700.0);
        assert!((a.output(&s, &s) - Vector4::repeat(0.7)).norm() < 1e-15);
    }

    #[test]
    fn weight_is_ratio_times_m_g() {
        let w = Weight {
            mass: 2.0,
            gravity: 9.8,
        };
        assert!((w.thrust(1.5) - 29.4).abs() < 1e-12);
    }
}
