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

/// Eqs. (10)–(12) and (7) at once, as the preset cascade runs them: the same
/// thrust, tilt and `q_d` as [`thrust_and_tilt`] followed by
/// [`desired_attitude`], to rounding (a few ulp), with one `sin_cos` where
/// those take four.
///
/// The half angles come from the sines and cosines the equations already
/// hold: `sin ψ = 2 s c`, `cos ψ = c² − s²` from `(s, c) = sin_cos(ψ/2)`;
/// `sin φ` is eq. (11)'s argument and `cos φ = √(1 − sin²φ) ≥ 0`;
/// `(sin θ, cos θ) = (b, a_z + g)/√(b² + (a_z + g)²)` with `b` eq. (12)'s
/// numerator; then `cos(α/2) = √((1 + cos α)/2)` and
/// `sin(α/2) = sin α / (2 cos(α/2))`, or for `cos θ < 0` (pitch past 90°)
/// the same with sine and cosine swapped, so no division loses digits.
///
/// ```
/// # use quatcopter_core::control::{desired_attitude, thrust_and_tilt, thrust_tilt_attitude};
/// # use nalgebra::Vector3;
/// let a = Vector3::new(1.0, -2.0, -12.0); // pitch beyond 90°
/// let (tt, q) = thrust_tilt_attitude(&a, 2.5, 1.5, 9.81);
/// let slow = thrust_and_tilt(&a, 2.5, 1.5, 9.81);
/// assert!((tt.roll - slow.roll).abs() < 1e-14 && (tt.pitch - slow.pitch).abs() < 1e-14);
/// assert!(q.angle_to(&desired_attitude(slow.roll, slow.pitch, 2.5)) < 1e-14);
/// ```
#[must_use]
#[inline]
pub fn thrust_tilt_attitude(
    acceleration_i: &Vector3<f64>,
    yaw: f64,
    mass: f64,
    gravity: f64,
) -> (ThrustTilt, UnitQuaternion<f64>) {
    let (ax, ay, az_g) = (
        acceleration_i.x,
        acceleration_i.y,
        acceleration_i.z + gravity,
    );
    let n = (ax * ax + ay * ay + az_g * az_g).sqrt();
    let (sy, cy) = (yaw * 0.5).sin_cos();
    let (s, c) = (2.0 * sy * cy, cy * cy - sy * sy);
    let b = ax * c + ay * s;
    let pitch_norm = (b * b + az_g * az_g).sqrt();
    if n == 0.0 || pitch_norm == 0.0 {
        // Free fall commanded, or a tilt of exactly 90° in roll: the
        // angles' own path handles the degenerate atan2.
        let tt = thrust_and_tilt(acceleration_i, yaw, mass, gravity);
        return (tt, desired_attitude(tt.roll, tt.pitch, yaw));
    }
    let sin_roll = ((ax * s - ay * c) / n).clamp(-1.0, 1.0);
    let tt = ThrustTilt {
        thrust: mass * n,
        roll: sin_roll.asin(),
        pitch: b.atan2(az_g),
    };
    let cos_roll = (1.0 - sin_roll * sin_roll).max(0.0).sqrt();
    let cr = ((1.0 + cos_roll) * 0.5).sqrt();
    let sr = sin_roll / (2.0 * cr);
    let (sin_pitch, cos_pitch) = (b / pitch_norm, az_g / pitch_norm);
    let (sp, cp) = if cos_pitch >= 0.0 {
        let cp = ((1.0 + cos_pitch) * 0.5).sqrt();
        (sin_pitch / (2.0 * cp), cp)
    } else {
        let sp = ((1.0 - cos_pitch) * 0.5).sqrt().copysign(b);
        (sp, sin_pitch / (2.0 * sp))
    };
    let q = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ));
    (tt, q)
}
