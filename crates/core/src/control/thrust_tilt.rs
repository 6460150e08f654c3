//! Thrust and tilt from the commanded acceleration (eqs. 10–12) and the
//! desired quaternion (eq. 7).

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::EulerZyx;
use crate::math::euler::zyx_quaternion;
use crate::math::real::Real;
use crate::math::trig::{atan2, sin_cos};

/// Collective thrust and the desired roll and pitch that realise an
/// acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustTilt<T: Real = f64> {
    /// `F`, N.
    pub thrust: T,
    /// `φ_d`, rad, rotation about body x (eq. 11), in `[−π/2, π/2]`.
    pub roll: T,
    /// `θ_d`, rad, rotation about body y (eq. 12), in `(−π, π]`.
    pub pitch: T,
}

/// Eqs. (10)–(12): with `n = √(ax² + ay² + (az+g)²)`,
///
/// - `F = m n` (10),
/// - `φ_d = asin((ax sin ψ_d − ay cos ψ_d) / n)` (11),
/// - `θ_d = atan2(ax cos ψ_d + ay sin ψ_d, az + g)` (12; `atan2`, not the
///   printed `atan`, which is wrong when `az + g < 0`).
///
/// Then `R(q_d) e_z = (ax, ay, az + g)/n` for `q_d` from (7). When `n = 0`
/// (free fall commanded) the thrust is 0 and the attitude level. The same
/// numbers as [`thrust_tilt_attitude`], which computes them.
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
    thrust_tilt_attitude(acceleration_i, yaw, mass, gravity).0
}

/// Eq. (7): the desired quaternion from `(φ_d, θ_d, ψ_d)`, ZYX:
/// `q_d = q_z(ψ_d) ⊗ q_y(θ_d) ⊗ q_x(φ_d)`.
#[must_use]
#[inline]
pub fn desired_attitude(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    EulerZyx { roll, pitch, yaw }.to_quaternion()
}

/// Eqs. (10)–(12) and (7) at once, over any scalar, as the preset cascade
/// runs them: the thrust, the tilt angles and `q_d`, equal to
/// [`desired_attitude`] of the angles to rounding (a few ulp), with one
/// `sin_cos` where that takes three.
///
/// In the yaw frame (`(s, c) = (sin ψ, cos ψ)`, by the double-angle formulas
/// from `sin_cos(ψ/2)`), the thrust direction is `(u, −e, w)/n` with
/// `u = ax c + ay s`, `e = ax s − ay c`, `w = a_z + g`: so
/// `sin φ = e/n`, `cos φ = h/n` with `h = √(u² + w²) ≥ 0`, and
/// `θ = atan2(u, w)`. The half angles follow without cancellation, each
/// pair from one square root: with `d_φ = √(2n(n + h))`,
/// `cos(φ/2) = (n + h)/d_φ`, `sin(φ/2) = e/d_φ` (as `cos(φ/2) =
/// √((1 + cos φ)/2)`, `sin(φ/2) = sin φ/(2 cos(φ/2))`); with
/// `d_θ = √(2h(h + |w|))`, for `w ≥ 0` `cos(θ/2) = (h + w)/d_θ`,
/// `sin(θ/2) = u/d_θ`, and for `w < 0` (pitch past 90°)
/// `sin(θ/2) = ±(h − w)/d_θ` (the sign of `u`), `cos(θ/2) = |u|/d_θ`.
/// The angles are `φ = atan2(e, h)`, `θ = atan2(u, w)` (the project's
/// [`atan2`]). Free fall commanded (`n = 0`) gives no thrust and a level
/// `q_d`; a roll of exactly ±90° (`h = 0`) a pitch of 0.
///
/// ```
/// # use quatcopter_core::control::{desired_attitude, thrust_tilt_attitude};
/// # use nalgebra::Vector3;
/// let a = Vector3::new(1.0, -2.0, -12.0); // pitch beyond 90°
/// let (tt, q) = thrust_tilt_attitude(&a, 2.5, 1.5, 9.81);
/// assert!(q.angle_to(&desired_attitude(tt.roll, tt.pitch, 2.5)) < 1e-14);
/// let force: Vector3<f64> = q * Vector3::new(0.0, 0.0, tt.thrust);
/// assert!((force - Vector3::new(1.0, -2.0, -12.0 + 9.81) * 1.5).norm() < 1e-12);
/// ```
#[must_use]
#[inline(always)]
pub fn thrust_tilt_attitude<T: Real>(
    acceleration_i: &Vector3<T>,
    yaw: T,
    mass: T,
    gravity: T,
) -> (ThrustTilt<T>, UnitQuaternion<T>) {
    let (tilt, q) = tilt_attitude(acceleration_i, yaw, mass, gravity);
    let tt = ThrustTilt {
        thrust: tilt.thrust,
        roll: tilt.roll(),
        pitch: tilt.pitch(),
    };
    (tt, q)
}

/// The thrust and what eqs. (11), (12) hold, from which
/// [`thrust_tilt_attitude`] takes the angles (`atan2`s a loop needs only
/// when it logs them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tilt<T: Real> {
    pub thrust: T,
    /// `e`, `h`: `φ = atan2(e, h)`.
    e: T,
    h: T,
    /// `u`, `w`: `θ = atan2(u, w)`.
    u: T,
    w: T,
    /// Free fall commanded, and a roll of ±90° (or free fall).
    free: T::Mask,
    flat: T::Mask,
}

impl<T: Real> crate::math::real::Select<T> for Tilt<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        let pick = |x: T::Mask, y: T::Mask| (m & x) | (!m & y);
        Self {
            thrust: T::select(m, a.thrust, b.thrust),
            e: T::select(m, a.e, b.e),
            h: T::select(m, a.h, b.h),
            u: T::select(m, a.u, b.u),
            w: T::select(m, a.w, b.w),
            free: pick(a.free, b.free),
            flat: pick(a.flat, b.flat),
        }
    }
}

impl<T: Real> Tilt<T> {
    /// No thrust, level.
    #[inline(always)]
    pub(crate) fn level(thrust: T) -> Self {
        let (zero, one) = (T::splat(0.0), T::splat(1.0));
        Self {
            thrust,
            e: zero,
            h: one,
            u: zero,
            w: one,
            free: crate::math::Mask::splat(false),
            flat: crate::math::Mask::splat(false),
        }
    }

    /// `φ_d = atan2(e, h)`, rad (0 in free fall).
    #[inline(always)]
    pub(crate) fn roll(&self) -> T {
        T::select(self.free, T::splat(0.0), atan2(self.e, self.h))
    }

    /// `θ_d = atan2(u, w)`, rad (0 at a roll of ±90°).
    #[inline(always)]
    pub(crate) fn pitch(&self) -> T {
        T::select(self.flat, T::splat(0.0), atan2(self.u, self.w))
    }
}

/// [`thrust_tilt_attitude`] without the angles.
#[must_use]
#[inline(always)]
pub(crate) fn tilt_attitude<T: Real>(
    acceleration_i: &Vector3<T>,
    yaw: T,
    mass: T,
    gravity: T,
) -> (Tilt<T>, UnitQuaternion<T>) {
    let c = T::splat;
    let (zero, one, two, half) = (c(0.0), c(1.0), c(2.0), c(0.5));
    let (ax, ay, w) = (
        acceleration_i.x,
        acceleration_i.y,
        acceleration_i.z + gravity,
    );
    let n = (ax * ax + ay * ay + w * w).sqrt();
    let (sy, cy) = sin_cos(yaw * half);
    let (s, co) = (two * sy * cy, cy * cy - sy * sy);
    let u = ax * co + ay * s;
    let e = ax * s - ay * co;
    let h = (u * u + w * w).sqrt();
    // Free fall commanded: nothing to tilt towards; a roll of ±90°: no pitch.
    let free = n.equals(zero);
    let flat = h.equals(zero);
    let nh = n + h;
    // One division for each pair (the reciprocal, then two products).
    let d_roll = one / T::select(free, one, (two * n * nh).sqrt());
    let cr = T::select(free, one, nh * d_roll);
    let sr = T::select(free, zero, e * d_roll);
    let ahead = w.ge(zero);
    let hw = h + w.abs();
    let d_pitch = one / T::select(flat, one, (two * h * hw).sqrt());
    let (cp_up, sp_up) = (hw * d_pitch, u * d_pitch);
    let sp = T::select(ahead, sp_up, cp_up.copysign(u));
    let cp = T::select(ahead, cp_up, sp_up.abs());
    let sp = T::select(flat, zero, sp);
    let cp = T::select(flat, one, cp);
    let tilt = Tilt {
        thrust: mass * n,
        e,
        h,
        u,
        w,
        free,
        flat,
    };
    let q = zyx_quaternion((cr, sr), (cp, sp), (cy, sy));
    (tilt, UnitQuaternion::new_unchecked(q))
}
