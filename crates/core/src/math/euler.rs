//! ZYX Euler angles: only at the edges (inputs, plots, readouts).

use nalgebra::{Quaternion, UnitQuaternion};

use super::real::Real;
use super::trig::sin_cos;

/// ZYX Euler angles, radians: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
///
/// The paper names the x angle φ and the y angle θ; this type calls them
/// `roll` (φ, about body x) and `pitch` (θ, about body y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerZyx {
    /// φ, rotation about x, applied last, rad.
    pub roll: f64,
    /// θ, rotation about y, rad, in `[−π/2, π/2]` when read back.
    pub pitch: f64,
    /// ψ, rotation about z, applied first, rad.
    pub yaw: f64,
}

impl EulerZyx {
    /// Angles from a quaternion, or `None` at gimbal lock (`|cos θ|` below
    /// `1e-6`, where roll and yaw cannot be told apart).
    #[must_use]
    pub fn from_quaternion(q: &UnitQuaternion<f64>) -> Option<Self> {
        let (w, x, y, z) = (q.w, q.i, q.j, q.k);
        let sin_pitch = 2.0 * (w * y - z * x);
        let cos_pitch_sq = 1.0 - sin_pitch * sin_pitch;
        if cos_pitch_sq < 1e-12 {
            return None;
        }
        Some(Self {
            roll: (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y)),
            pitch: sin_pitch.clamp(-1.0, 1.0).asin(),
            yaw: (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z)),
        })
    }

    /// The paper's eq. (7), written out: the quaternion of `Rz(ψ) Ry(θ) Rx(φ)`.
    ///
    /// ```
    /// # use quatcopter_core::math::EulerZyx;
    /// # use nalgebra::{UnitQuaternion, Vector3};
    /// let e = EulerZyx { roll: 0.1, pitch: -0.4, yaw: 2.0 };
    /// let q = e.to_quaternion();
    /// let composed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.0)
    ///     * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -0.4)
    ///     * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.1);
    /// assert!(q.angle_to(&composed) < 1e-12);
    /// ```
    #[must_use]
    pub fn to_quaternion(&self) -> UnitQuaternion<f64> {
        let (sr, cr) = sin_cos(self.roll * 0.5);
        let (sp, cp) = sin_cos(self.pitch * 0.5);
        let (sy, cy) = sin_cos(self.yaw * 0.5);
        UnitQuaternion::new_unchecked(zyx_quaternion((cr, sr), (cp, sp), (cy, sy)))
    }
}

/// Eq. (7) from the half angles: `q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ)` with
/// `(cos, sin)` of `φ/2`, `θ/2` and `ψ/2`.
#[inline(always)]
#[must_use]
pub fn zyx_quaternion<T: Real>(roll: (T, T), pitch: (T, T), yaw: (T, T)) -> Quaternion<T> {
    let ((cr, sr), (cp, sp), (cy, sy)) = (roll, pitch, yaw);
    Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )
}
