//! Vector, quaternion and 3 × 3 matrix operations over [`Real`], on
//! nalgebra's containers (`Vector3<T>`, `Quaternion<T>`, `Matrix3<T>`).
//!
//! nalgebra's own `+`, `−`, scalar `×`, `component_mul` and `cross` are used
//! as they are (they are generic over any scalar); the operations it offers
//! only for `f64`-like fields (norms, quaternion products and rotations) are
//! written here, once, for `f64` and lanes alike. Conventions as
//! [`crate::math`]: Hamilton products, `v_I = R(q) v_B`.

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};

use super::real::{Mask, Real, matrix};
use super::trig::sin_cos;

/// `Σ vᵢ²`, summed in index order.
#[inline(always)]
#[must_use]
pub fn norm_squared<T: Real, const R: usize>(v: &SVector<T, R>) -> T {
    let mut s = v[0] * v[0];
    for i in 1..R {
        s += v[i] * v[i];
    }
    s
}

/// `‖v‖`.
#[inline(always)]
#[must_use]
pub fn norm<T: Real, const R: usize>(v: &SVector<T, R>) -> T {
    norm_squared(v).sqrt()
}

/// `a · b`, summed in index order.
#[inline(always)]
#[must_use]
pub fn dot<T: Real, const R: usize>(a: &SVector<T, R>, b: &SVector<T, R>) -> T {
    let mut s = a[0] * b[0];
    for i in 1..R {
        s += a[i] * b[i];
    }
    s
}

/// The largest component.
#[inline(always)]
#[must_use]
pub fn max_component<T: Real, const R: usize>(v: &SVector<T, R>) -> T {
    let mut m = v[0];
    for i in 1..R {
        m = m.max(v[i]);
    }
    m
}

/// `(w, x, y, z)` of `q`.
#[inline(always)]
#[must_use]
pub fn parts<T: Real>(q: &Quaternion<T>) -> (T, T, T, T) {
    let c = &q.coords;
    (c.w, c.x, c.y, c.z)
}

/// The quaternion `(w, x, y, z)`.
#[inline(always)]
#[must_use]
pub fn quaternion<T: Real>(w: T, x: T, y: T, z: T) -> Quaternion<T> {
    Quaternion::new(w, x, y, z)
}

/// The Hamilton product `a ⊗ b`.
#[inline(always)]
#[must_use]
pub fn qmul<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    let (aw, ax, ay, az) = parts(a);
    let (bw, bx, by, bz) = parts(b);
    quaternion(
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )
}

/// `q ⊗ (0, v)`: the Hamilton product with a pure quaternion (the zero
/// terms left out).
#[inline(always)]
#[must_use]
pub fn qmul_pure<T: Real>(q: &Quaternion<T>, v: &Vector3<T>) -> Quaternion<T> {
    let (w, x, y, z) = parts(q);
    quaternion(
        -(x * v.x + y * v.y + z * v.z),
        w * v.x + y * v.z - z * v.y,
        w * v.y - x * v.z + z * v.x,
        w * v.z + x * v.y - y * v.x,
    )
}

/// `q*`: `(w, −x, −y, −z)`.
#[inline(always)]
#[must_use]
pub fn conjugate<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    let (w, x, y, z) = parts(q);
    quaternion(w, -x, -y, -z)
}

/// `R(q) v`: `v + w t + q_v × t` with `t = 2 q_v × v`.
#[inline(always)]
#[must_use]
pub fn rotate<T: Real>(q: &UnitQuaternion<T>, v: &Vector3<T>) -> Vector3<T> {
    let (w, x, y, z) = parts(q.as_ref());
    let qv = Vector3::new(x, y, z);
    let t = qv.cross(v) * T::splat(2.0);
    v + t * w + qv.cross(&t)
}

/// `R(q)ᵀ v`: [`rotate`] by the conjugate.
#[inline(always)]
#[must_use]
pub fn rotate_back<T: Real>(q: &UnitQuaternion<T>, v: &Vector3<T>) -> Vector3<T> {
    let (w, x, y, z) = parts(q.as_ref());
    let qv = Vector3::new(-x, -y, -z);
    let t = qv.cross(v) * T::splat(2.0);
    v + t * w + qv.cross(&t)
}

/// `q / ‖q‖`, as `q · k` with `k = 1/‖q‖`.
///
/// Near the unit sphere (`ε = ‖q‖² − 1`, `|ε| ≤ 10⁻⁴`, as after an
/// integration step or a filter's small turn) `k` is the series of
/// `(1 + ε)^(−1/2)` to third order, `(1 − ε/2) + ε² (3/8 − 5ε/16)`: its
/// error `35ε⁴/128 < 3·10⁻¹⁷` is below half an ulp of 1, so `k` is
/// `1/‖q‖` to rounding, without a square root and a division on the
/// integrator's critical path. Farther out, `k = 1/√‖q‖²`.
///
/// ```
/// # use quatcopter_core::math::vector::normalize;
/// # use nalgebra::Quaternion;
/// for q in [Quaternion::new(1.0, 2e-3, -1e-3, 4e-3), Quaternion::new(3.0, 0.0, 4.0, 0.0)] {
///     let exact = q.coords / q.coords.norm();
///     let unit = normalize(&q);
///     assert!((unit.as_ref().coords - exact).norm() < 4.0 * f64::EPSILON);
/// }
/// ```
#[inline(always)]
#[must_use]
pub fn normalize<T: Real>(q: &Quaternion<T>) -> UnitQuaternion<T> {
    let c = T::splat;
    let one = c(1.0);
    let n2 = norm_squared(&q.coords);
    let eps = n2 - one;
    let near = eps.abs().le(c(1e-4));
    let series = (one - c(0.5) * eps) + (eps * eps) * (c(0.375) - c(0.3125) * eps);
    let k = if near.all() {
        series
    } else {
        T::select(near, series, one / n2.sqrt())
    };
    UnitQuaternion::new_unchecked(Quaternion::from(q.coords * k))
}

/// The rotation by `‖a‖` about `a/‖a‖`: `(cos(‖a‖/2), sin(‖a‖/2) a/‖a‖)`;
/// the identity for `a = 0`.
#[inline(always)]
#[must_use]
pub fn from_rotation_vector<T: Real>(a: &Vector3<T>) -> UnitQuaternion<T> {
    let angle = norm(a);
    let zero = angle.equals(T::splat(0.0));
    let (s, c) = sin_cos(angle * T::splat(0.5));
    let k = s / T::select(zero, T::splat(1.0), angle);
    let v = a * k;
    UnitQuaternion::new_unchecked(quaternion(
        T::select(zero, T::splat(1.0), c),
        T::select(zero, T::splat(0.0), v.x),
        T::select(zero, T::splat(0.0), v.y),
        T::select(zero, T::splat(0.0), v.z),
    ))
}

/// The rotation matrix `R(q)` (rows of the inertial axes' components).
#[inline(always)]
#[must_use]
pub fn rotation_matrix<T: Real>(q: &UnitQuaternion<T>) -> Matrix3<T> {
    let (w, x, y, z) = parts(q.as_ref());
    let (one, two) = (T::splat(1.0), T::splat(2.0));
    Matrix3::new(
        one - two * (y * y + z * z),
        two * (x * y - w * z),
        two * (x * z + w * y),
        two * (x * y + w * z),
        one - two * (x * x + z * z),
        two * (y * z - w * x),
        two * (x * z - w * y),
        two * (y * z + w * x),
        one - two * (x * x + y * y),
    )
}

/// `R₃₃ = 1 − 2 (qx² + qy²)`: the inertial z component of the body z axis.
#[inline(always)]
#[must_use]
pub fn up_component<T: Real>(q: &UnitQuaternion<T>) -> T {
    let (_, x, y, _) = parts(q.as_ref());
    T::splat(1.0) - (x * x + y * y) * T::splat(2.0)
}

/// `a b` for 3 × 3 matrices (each entry summed in index order).
#[inline(always)]
#[must_use]
pub fn mat3_mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    matrix(|r, c| a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)])
}

/// `a bᵀ` for 3 × 3 matrices.
#[inline(always)]
#[must_use]
pub fn mat3_mul_t<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    matrix(|r, c| a[(r, 0)] * b[(c, 0)] + a[(r, 1)] * b[(c, 1)] + a[(r, 2)] * b[(c, 2)])
}

/// `aᵀ`.
#[inline(always)]
#[must_use]
pub fn mat3_t<T: Real>(a: &Matrix3<T>) -> Matrix3<T> {
    matrix(|r, c| a[(c, r)])
}

/// `a v`.
#[inline(always)]
#[must_use]
pub fn mat3_vec<T: Real>(a: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    matrix(|r, _| a[(r, 0)] * v[0] + a[(r, 1)] * v[1] + a[(r, 2)] * v[2])
}

/// `[v]×`, the cross-product matrix: `[v]× w = v × w`.
#[inline(always)]
#[must_use]
pub fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::splat(0.0);
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_agree_with_nalgebra() {
        let q = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.4);
        let v = Vector3::new(0.7, -0.2, 1.5);
        assert!((rotate(&q, &v) - q * v).norm() < 1e-15);
        assert!((rotate_back(&q, &v) - q.inverse_transform_vector(&v)).norm() < 1e-15);
        assert!((rotation_matrix(&q) - *q.to_rotation_matrix().matrix()).norm() < 1e-15);
        let p = UnitQuaternion::from_euler_angles(-0.4, 0.2, 0.9);
        assert!((qmul(q.as_ref(), p.as_ref()) - (q * p).into_inner()).norm() < 1e-15);
        let a = Vector3::new(0.1, -0.3, 0.25);
        assert!(from_rotation_vector(&a).angle_to(&UnitQuaternion::from_scaled_axis(a)) < 1e-15);
        assert_eq!(
            from_rotation_vector(&Vector3::<f64>::zeros()),
            UnitQuaternion::identity()
        );
        assert!((up_component(&q) - (q * Vector3::z()).z).abs() < 1e-15);
    }
}
