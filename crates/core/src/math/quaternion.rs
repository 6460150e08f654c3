//! The paper's quaternion log map (eq. 1) and the attitude measures built on it.
//!
//! Conventions are those of [`crate::math`]: Hamilton, unit norm, `v_I = R(q) v_B`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::real::{Real, select};
use super::trig::{acos, atan2_over};
use super::vector::{conjugate, from_rotation_vector, norm_squared, parts, qmul, up_component};

/// The paper's eq. (1), literally: `ln q = q_v/‖q_v‖ · acos(q_w)`, and `0`
/// when `q_v = 0`.
///
/// Unlike nalgebra's `ln`, this never takes the short way: for `q_w < 0` the
/// angle `acos(q_w)` lies in `(π/2, π]`, so `2 ln q` has a norm in
/// `(π, 2π]`. The two halves of the double cover (`q` and `−q`, the same
/// rotation) give different logs. Input must have unit norm; the result is in
/// radians (half the rotation angle, along the rotation axis). Computed as
/// `q_v · atan2(‖q_v‖, q_w)/‖q_v‖`, equal to `acos(q_w)` on unit quaternions
/// and exact to rounding near `q_w = ±1`, where `acos` loses half its digits
/// (the project's [`atan2_over`], from `‖q_v‖²`,
/// for `f64` and lanes alike).
///
/// ```
/// # use quatcopter_core::math::quaternion::paper_ln;
/// # use nalgebra::Quaternion;
/// let q = Quaternion::new(-0.8, 0.6, 0.0, 0.0);
/// let l = paper_ln(&q);
/// assert!((l.x - (-0.8f64).acos()).abs() < 1e-15);
/// ```
#[must_use]
#[inline(always)]
pub fn paper_ln<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    let (w, x, y, z) = parts(q);
    let v = Vector3::new(x, y, z);
    // atan2(‖q_v‖, q_w) is acos(q_w) for a unit q, without acos's loss of
    // precision near q_w = ±1 (small rotations and rotations near 2π).
    let n2 = norm_squared(&v);
    let k = atan2_over(n2, w);
    select(n2.equals(T::splat(0.0)), Vector3::zeros(), v * k)
}

/// `a = 2 ln q` with the paper's eq. (1): the rotation vector of the paper's
/// attitude representation, norm in `[0, 2π]`, radians.
#[must_use]
#[inline(always)]
pub fn paper_rotation_vector<T: Real>(q: &UnitQuaternion<T>) -> Vector3<T> {
    paper_ln(q.as_ref()) * T::splat(2.0)
}

/// The inverse of [`paper_rotation_vector`]: the unit quaternion
/// `(cos(‖a‖/2), sin(‖a‖/2) a/‖a‖)` that rotates by `‖a‖` about `a/‖a‖`.
///
/// `paper_exp(paper_rotation_vector(q)) == q` for every unit `q`, both halves
/// of the double cover included (up to rounding).
#[must_use]
pub fn paper_exp(a: &Vector3<f64>) -> UnitQuaternion<f64> {
    from_rotation_vector(a)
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
#[inline(always)]
pub fn geodesic_error<T: Real>(q: &UnitQuaternion<T>, q_d: &UnitQuaternion<T>) -> Vector3<T> {
    let qe = qmul(&conjugate(q_d.as_ref()), q.as_ref());
    let flip = qe.coords.w.lt(T::splat(0.0));
    let qe = select(flip, Quaternion::from(-qe.coords), qe);
    paper_ln(&qe) * T::splat(2.0)
}

/// Tilt: the angle between the body z axis and the inertial z axis, in
/// `[0, π]` radians (`0` level, `π/2` on its side, `π` upside down).
///
/// `cos(tilt) = R₃₃ = 1 − 2 (qx² + qy²)`.
#[must_use]
#[inline(always)]
pub fn tilt<T: Real>(q: &UnitQuaternion<T>) -> T {
    acos(body_z_up_component(q).clamp(T::splat(-1.0), T::splat(1.0)))
}

/// `R₃₃`: the inertial z component of the body z axis, `1 − 2 (qx² + qy²)`.
#[must_use]
#[inline(always)]
pub fn body_z_up_component<T: Real>(q: &UnitQuaternion<T>) -> T {
    up_component(q)
}
