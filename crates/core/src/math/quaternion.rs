//! The paper's quaternion log map (eq. 1) and the attitude measures built on it.
//!
//! Conventions are those of [`crate::math`]: Hamilton, unit norm, `v_I = R(q) v_B`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The paper's eq. (1), literally: `ln q = q_v/‖q_v‖ · acos(q_w)`, and `0`
/// when `q_v = 0`.
///
/// Unlike nalgebra's `ln`, this never takes the short way: for `q_w < 0` the
/// angle `acos(q_w)` lies in `(π/2, π]`, so `2 ln q` has a norm in
/// `(π, 2π]`. The two halves of the double cover (`q` and `−q`, the same
/// rotation) give different logs. Input must have unit norm; the result is in
/// radians (half the rotation angle, along the rotation axis). Computed as
/// `atan2(‖q_v‖, q_w)`, equal to `acos(q_w)` on unit quaternions and exact to
/// rounding near `q_w = ±1`, where `acos` loses half its digits.
///
/// ```
/// # use quatcopter_core::math::quaternion::paper_ln;
/// # use nalgebra::Quaternion;
/// let q = Quaternion::new(-0.8, 0.6, 0.0, 0.0);
/// let l = paper_ln(&q);
/// assert!((l.x - (-0.8f64).acos()).abs() < 1e-15);
/// ```
#[must_use]
pub fn paper_ln(q: &Quaternion<f64>) -> Vector3<f64> {
    let v = q.imag();
    let n = v.norm();
    if n == 0.0 {
        return Vector3::zeros();
    }
    // atan2(‖q_v‖, q_w) is acos(q_w) for a unit q, without acos's loss of
    // precision near q_w = ±1 (small rotations and rotations near 2π).
    v * (n.atan2(q.w) / n)
}

/// `a = 2 ln q` with the paper's eq. (1): the rotation vector of the paper's
/// attitude representation, norm in `[0, 2π]`, radians.
#[must_use]
pub fn paper_rotation_vector(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    paper_ln(q.quaternion()) * 2.0
}

/// The inverse of [`paper_rotation_vector`]: the unit quaternion
/// `(cos(‖a‖/2), sin(‖a‖/2) a/‖a‖)` that rotates by `‖a‖` about `a/‖a‖`.
///
/// `paper_exp(paper_rotation_vector(q)) == q` for every unit `q`, both halves
/// of the double cover included (up to rounding).
#[must_use]
pub fn paper_exp(a: &Vector3<f64>) -> UnitQuaternion<f64> {
    let angle = a.norm();
    if angle == 0.0 {
        return UnitQuaternion::identity();
    }
    let (s, c) = (angle * 0.5).sin_cos();
    UnitQuaternion::new_unchecked(Quaternion::from_parts(c, a * (s / angle)))
}

/// The shortest rotation vector from `q_d` to `q` in the body frame: the
/// geodesic attitude error `e = 2 ln q_e` with `q_e = q_d* ⊗ q`, taken on the
/// hemisphere `q_e.w ≥ 0` so that `‖e‖ ≤ π` (both halves of the double cover
/// give the same error). Radians.
///
/// ```
/// # use quatcopter_core::math::quaternion::geodesic_error;
/// # use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0);
/// let e = geodesic_error(&q, &UnitQuaternion::identity());
/// assert!((e - Vector3::new(0.3, 0.0, 0.0)).norm() < 1e-12);
/// ```
#[must_use]
pub fn geodesic_error(q: &UnitQuaternion<f64>, q_d: &UnitQuaternion<f64>) -> Vector3<f64> {
    let qe = (q_d.inverse() * q).into_inner();
    let qe = if qe.w < 0.0 { -qe } else { qe };
    paper_ln(&qe) * 2.0
}

/// Tilt: the angle between the body z axis and the inertial z axis, in
/// `[0, π]` radians (`0` level, `π/2` on its side, `π` upside down).
///
/// `cos(tilt) = R₃₃ = 1 − 2 (qx² + qy²)`.
#[must_use]
pub fn tilt(q: &UnitQuaternion<f64>) -> f64 {
    body_z_up_component(q).clamp(-1.0, 1.0).acos()
}

/// `R₃₃`: the inertial z component of the body z axis, `1 − 2 (qx² + qy²)`.
#[must_use]
pub fn body_z_up_component(q: &UnitQuaternion<f64>) -> f64 {
    1.0 - 2.0 * (q.i * q.i + q.j * q.j)
}
