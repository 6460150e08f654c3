//! Thrust and tilt from the commanded acceleration (eqs. 10–12) and the
//! desired quaternion (eq. 7).

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::EulerZyx;

/// Collective thrust and the desired roll and pitch that realise an
/// acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustTilt {
    /// `F`, N.
    pub thrust: f64,
    /// `φ_d`, rad, rotation about body x (eq. 11), in `[−π/2, π/2]`.
    pub roll: f64,
    /// `θ_d`, rad, rotation about body y (eq. 12), in `(−π, π]`.
    pub pitch: f64,
}

/// Eqs. (10)–(12): with `n = √(ax² + ay² + (az+g)²)`,
///
/// - `F = m n` (10),
/// - `φ_d = asin((ax sin ψ_d − ay cos ψ_d) / n)` (11),
/// - `θ_d = atan2(ax cos ψ_d + ay sin ψ_d, az + g)` (12; `atan2`, not the
///   printed `atan`, which is wrong when `az + g < 0`).
///
/// Then `R(q_d) e_z = (ax, ay, az + g)/n` for `q_d` from (7). When `n = 0`
/// (free fall commanded) the thrust is 0 and the attitude level.
///
/// ```
/// # use quatcopter_core::control::{desired_attitude, thrust_and_tilt};
/// # use nalgebra::Vector3;
/// let a = Vector3::new(1.0, -2.0, 0.5);
/// let tt = thrust_and_tilt(&a, 0.7, 1.5, 9.81);
/// let q = desired_attitude(tt.roll, tt.pitch, 0.7);
/// let wanted: Vector3<f64> = Vector3::new(1.0, -2.0, 0.5 + 9.81) * 1.5;
/// let force: Vector3<f64> = q * Vector3::new(0.0, 0.0, tt.thrust);
/// assert!((force - wanted).norm() < 1e-12);
/// ```
#[must_use]
#[inline]
pub fn thrust_and_tilt(
    acceleration_i: &Vector3<f64>,
    yaw: f64,
    mass: f64,
    gravity: f64,
) -> ThrustTilt {
    let (ax, ay, az_g) = (
        acceleration_i.x,
        acceleration_i.y,
        acceleration_i.z + gravity,
    );
    let n = (ax * ax + ay * ay + az_g * az_g).sqrt();
    if n == 0.0 {
        return ThrustTilt {
            thrust: 0.0,
            roll: 0.0,
            pitch: 0.0,
        };
    }
    let (s, c) = yaw.sin_cos();
    ThrustTilt {
        thrust: mass * n,
        roll: ((ax * s - ay * c) / n).clamp(-1.0, 1.0).asin(),
        pitch: (ax * c + ay * s).atan2(az_g),
    }
}

/// Eq. (7): the desired quaternion from `(φ_d, θ_d, ψ_d)`, ZYX:
/// `q_d = q_z(ψ_d) ⊗ q_y(θ_d) ⊗ q_x(φ_d)`.
#[must_use]
#[inline]
pub fn desired_attitude(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    EulerZyx { roll, pitch, yaw }.to_quaternion()
}
