//! Attitude control, the paper's eq. (8), in acceleration form.

use nalgebra::{UnitQuaternion, Vector3};

use super::Gains;
use crate::math::quaternion::{geodesic_error, paper_rotation_vector};
use crate::math::real::{Mask, Real, select};

/// How the attitude error `e` of eq. (8) is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AttitudeError {
    /// `q_e = q_d* ⊗ q` on the hemisphere `q_e.w ≥ 0`, `e = 2 ln q_e`: the
    /// shortest rotation, at any attitude, double cover handled. The default.
    #[default]
    Geodesic,
    /// The paper's literal `e = 2 ln q − 2 ln q_d` with `ln` as its eq. (1).
    /// Fragile: the log map amplifies tilt as the rotation angle nears 2π,
    /// so a long yaw rotation diverges. Kept to reproduce the paper.
    Paper,
}

/// The attitude error `e` (rad) of `q` from `q_d`, as `kind` measures it.
///
/// ```
/// # use quatcopter_core::control::{AttitudeError, attitude_error};
/// # use nalgebra::UnitQuaternion;
/// let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4);
/// let qd = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1);
/// for kind in [AttitudeError::Geodesic, AttitudeError::Paper] {
///     assert!((attitude_error(kind, &q, &qd).z - 0.3).abs() < 1e-12);
/// }
/// ```
#[must_use]
#[inline]
pub fn attitude_error(
    kind: AttitudeError,
    q: &UnitQuaternion<f64>,
    q_d: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    error_of(kind == AttitudeError::Paper, q, q_d)
}

/// [`attitude_error`] over any scalar: the paper's form in the lanes
/// `paper` sets, the geodesic one in the others.
#[must_use]
#[inline(always)]
pub(crate) fn error_of<T: Real>(
    paper: T::Mask,
    q: &UnitQuaternion<T>,
    q_d: &UnitQuaternion<T>,
) -> Vector3<T> {
    let literal = || paper_rotation_vector(q) - paper_rotation_vector(q_d);
    if paper.all() {
        return literal();
    }
    let geodesic = geodesic_error(q, q_d);
    if paper.any() {
        select(paper, literal(), geodesic)
    } else {
        geodesic
    }
}

/// Eq. (8) in acceleration form (feedback linearization of eq. 5):
///
/// `τ = ω × Iω + I (−K_pr e − K_vr (ω − ω_d))`, N·m, body frame,
///
/// so that the closed loop is `ω̇ = −K_pr e − K_vr (ω − ω_d)`. The paper
/// prints the gains without `I`; with its gains (100, 20) and a real inertia
/// that form saturates every motor.
#[must_use]
#[inline(always)]
pub fn attitude_torque<T: Real>(
    gains: &Gains<T>,
    inertia: &Vector3<T>,
    rates_b: &Vector3<T>,
    error: &Vector3<T>,
    rates_d: &Vector3<T>,
) -> Vector3<T> {
    let gyroscopic = rates_b.cross(&inertia.component_mul(rates_b));
    let wanted = -gains.kp.component_mul(error) - gains.kv.component_mul(&(rates_b - rates_d));
    gyroscopic + inertia.component_mul(&wanted)
}
