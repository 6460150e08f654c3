//! The transcendentals of the simulator, written once over [`Real`]: the
//! `f64` run and the batch's lanes call this same code, so they compute the
//! same bits.
//!
//! Cephes' approximations (S. L. Moshier, *Cephes Math Library*, `sin.c`,
//! `atan.c`), branch-free (every branch a [`Real::select`]), with plain `+`,
//! `−`, `×`, `÷` and `floor`: about 1 ulp, the same result on every machine
//! (no fused multiply-add). `libm` is used nowhere a lane could not follow.

use super::real::{Mask, Real};

/// `π/2`.
const FRAC_PI_2: f64 = core::f64::consts::FRAC_PI_2;
/// `π/4`.
const FRAC_PI_4: f64 = core::f64::consts::FRAC_PI_4;
/// `π`.
const PI: f64 = core::f64::consts::PI;

/// `x` rounded to the nearest whole number (ties to even), for
/// `|x| < 2⁵¹`: `(x + M) − M` with `M = 1.5 · 2⁵²`.
#[inline(always)]
fn whole<T: Real>(x: T) -> T {
    const M: f64 = 6_755_399_441_055_744.0;
    (x + T::splat(M)) - T::splat(M)
}

/// `(sin x, cos x)`, for `|x|` up to about `1e6` rad.
///
/// `|x|` is reduced to `z ∈ [−π/4, π/4]` by the nearest multiple `n` of
/// `π/2` (Cephes' `DP1 + DP2 + DP3 = π/4`, doubled: exact products), then
/// the minimax polynomials `sin z = z + z³ S(z²)`,
/// `cos z = 1 − z²/2 + z⁴ C(z²)` of Cephes' `sin.c`; the quadrant
/// `k = n mod 4` picks and signs them (odd quadrants swap sine and cosine,
/// the sine is negative in 2 and 3, the cosine in 1 and 2).
///
/// ```
/// # use quatcopter_core::math::trig::sin_cos;
/// let (s, c) = sin_cos(2.5_f64);
/// assert!((s - 2.5_f64.sin()).abs() < 4.0 * f64::EPSILON);
/// assert!((c - 2.5_f64.cos()).abs() < 4.0 * f64::EPSILON);
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    let c = T::splat;
    let ax = x.abs();
    let n = whole(ax * c(core::f64::consts::FRAC_2_PI));
    let z = ((ax - n * c(2.0 * 7.853_981_256_484_985e-1)) - n * c(2.0 * 3.774_894_707_930_798e-8))
        - n * c(2.0 * 2.695_151_429_079_059_5e-15);
    let zz = z * z;
    let s = z + z
        * zz
        * (((((c(1.589_623_015_765_465_7e-10) * zz - c(2.505_074_776_285_780_7e-8)) * zz
            + c(2.755_731_362_138_572_3e-6))
            * zz
            - c(1.984_126_982_958_954e-4))
            * zz
            + c(8.333_333_333_322_118e-3))
            * zz
            - c(1.666_666_666_666_663e-1));
    let co = c(1.0) - c(0.5) * zz
        + zz * zz
            * (((((c(-1.135_853_652_138_768_2e-11) * zz + c(2.087_570_084_197_473e-9)) * zz
                - c(2.755_731_417_929_674e-7))
                * zz
                + c(2.480_158_728_885_170_5e-5))
                * zz
                - c(1.388_888_888_887_305_6e-3))
                * zz
                + c(4.166_666_666_666_659e-2));
    // k = n mod 4: ⌊n/4⌋ = round(n/4 − 3/8) for a whole n (no ties).
    let k = n - c(4.0) * whole(n * c(0.25) - c(0.375));
    let (one, two, three) = (c(1.0), c(2.0), c(3.0));
    let odd = k.equals(one) | k.equals(three);
    let sv = T::select(odd, co, s);
    let cv = T::select(odd, s, co);
    let sin_negative = k.ge(two);
    let cos_negative = k.equals(one) | k.equals(two);
    let sv = T::select(sin_negative, -sv, sv);
    let cv = T::select(cos_negative, -cv, cv);
    (T::select(x.lt(c(0.0)), -sv, sv), cv)
}

/// `atan2(y, x)` for `y ≥ 0`, `x ≥ 0`: an angle in `[0, π/2]`; `0` when both
/// are `0`.
///
/// With `lo = min(y, x)`, `hi = max(y, x)` (at least the smallest normal
/// number), `r = lo/hi ≤ 1`, reduced by
/// `atan r = π/4 + atan((lo − hi)/(lo + hi))` when `r > 0.66`, then the
/// rational `atan r = r + r z P(z)/Q(z)`, `z = r²`, and `π/2 − atan` when
/// `y > x`.
#[inline(always)]
#[must_use]
pub fn atan_pos<T: Real>(y: T, x: T) -> T {
    let c = T::splat;
    let swap = y.gt(x);
    let hi = y.max(x);
    let lo = x.min(y);
    // hi = 0 only when both are 0: lo/hi = 0/MIN_POSITIVE = 0 keeps it finite.
    let hi = hi.max(c(f64::MIN_POSITIVE));
    let big = lo.gt(c(0.66) * hi);
    let r = T::select(big, lo - hi, lo) / T::select(big, lo + hi, hi);
    let z = r * r;
    let (p, q) = atan_rational(z);
    let a = r + r * z * p / q + T::select(big, c(FRAC_PI_4), c(0.0));
    T::select(swap, c(FRAC_PI_2) - a, a)
}

/// Cephes' `P(z)`, `Q(z)` of `atan r = r + r z P(z)/Q(z)`, `z = r²`,
/// `|r| ≤ 0.66` (`atan.c`), in Horner form.
#[inline(always)]
fn atan_rational<T: Real>(z: T) -> (T, T) {
    let c = T::splat;
    let p = (((c(-8.750_608_600_031_904e-1) * z - c(1.615_753_718_733_365e1)) * z
        - c(7.500_855_792_314_705e1))
        * z
        - c(1.228_866_684_490_136_2e2))
        * z
        - c(6.485_021_904_942_025e1);
    let q = ((((z + c(2.485_846_490_142_306e1)) * z + c(1.650_270_098_316_988_6e2)) * z
        + c(4.328_810_604_912_903e2))
        * z
        + c(4.853_903_996_359_137e2))
        * z
        + c(1.945_506_571_482_614e2);
    (p, q)
}

/// `atan2(y, x)/y` for `y ≥ 0` from `y²` (`y = √y2`), `x ≠ 0` or `y > 0`:
/// what a log map multiplies a vector part of norm `y` by.
///
/// With `z = y²/x²` and `0 < x`:
/// - `z ≤ 10⁻³` (a rotation of under 3.6° in the log map of a unit
///   quaternion, where a tracking controller's error lives):
///   `atan(y/x)/y = (1 − z/3 + z²/5 − z³/7 + z⁴/9 − z⁵/11)/x`, the series
///   cut where its rest (`< z⁶/13 ≤ 8·10⁻²⁰`) is below rounding: one
///   division (`1/x`), no square root;
/// - `z ≤ 0.4356` (`y ≤ 0.66 x`, the rational's range, no reduction):
///   `(1 + z P(z)/Q(z))/x`, computed as `(Q + z P)/(Q x)`: no square root;
///
/// elsewhere [`atan2`]`(y, x)/y`. Equal to `atan2(y, x)/y` to a few ulp.
///
/// ```
/// # use quatcopter_core::math::trig::atan2_over;
/// let cases = [(0.0_f64, 1.0), (1e-3, 0.99), (0.03, 0.9995), (0.3, 0.95), (0.9, 0.4), (0.6, -0.8)];
/// for (y, x) in cases {
///     let want = if y == 0.0 { 1.0 / x } else { y.atan2(x) / y };
///     assert!((atan2_over(y * y, x) - want).abs() < 8.0 * f64::EPSILON * want.abs());
/// }
/// ```
#[inline(always)]
#[must_use]
pub fn atan2_over<T: Real>(y2: T, x: T) -> T {
    let c = T::splat;
    let positive = x.gt(c(0.0));
    let r = c(1.0) / x;
    let z = y2 * (r * r);
    let small = z.le(c(1e-3)) & positive;
    let series = (((((c(-1.0 / 11.0) * z + c(1.0 / 9.0)) * z - c(1.0 / 7.0)) * z + c(0.2)) * z
        - c(1.0 / 3.0))
        * z
        + c(1.0))
        * r;
    if small.all() {
        return series;
    }
    let near = z.le(c(0.4356)) & positive;
    let (p, q) = atan_rational(T::select(near, z, c(0.0)));
    let fast = (q + z * p) / (q * x);
    let y = y2.sqrt();
    let far = atan2(y, x) / T::select(y.equals(c(0.0)), c(1.0), y);
    T::select(small, series, T::select(near, fast, far))
}

/// `atan2(y, x)`: the angle of `(x, y)`, in `[−π, π]`, signed as `y` (`±0`
/// included), `0` for `(0, 0)`.
///
/// ```
/// # use quatcopter_core::math::trig::atan2;
/// for (y, x) in [(1.0_f64, 2.0), (3.0, -1.0), (-0.5, -4.0), (-2.0, 0.1)] {
///     assert!((atan2(y, x) - y.atan2(x)).abs() < 4.0 * f64::EPSILON);
/// }
/// ```
#[inline(always)]
#[must_use]
pub fn atan2<T: Real>(y: T, x: T) -> T {
    let a = atan_pos(y.abs(), x.abs());
    let a = T::select(x.lt(T::splat(0.0)), T::splat(PI) - a, a);
    a.copysign(y)
}

/// `acos x` for `x ∈ [−1, 1]`, in `[0, π]`: `atan2(√((1 − x)(1 + x)), x)`.
#[inline(always)]
#[must_use]
pub fn acos<T: Real>(x: T) -> T {
    let one = T::splat(1.0);
    atan2(((one - x) * (one + x)).sqrt(), x)
}

/// `asin x` for `x ∈ [−1, 1]`, in `[−π/2, π/2]`: `atan2(x, √((1 − x)(1 + x)))`.
#[inline(always)]
#[must_use]
pub fn asin<T: Real>(x: T) -> T {
    let one = T::splat(1.0);
    atan2(x, ((one - x) * (one + x)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::lanes::{LANES, V};

    #[test]
    fn atan_pos_matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let n = 20_000;
        for k in 0..=n {
            // Angles over [0, π/2], radii over several decades.
            let angle = FRAC_PI_2 * f64::from(k) / f64::from(n);
            let radius = 10f64.powi((k % 7) - 3);
            let (y, x) = (radius * angle.sin(), radius * angle.cos());
            worst = worst.max((atan_pos(y, x) - y.atan2(x)).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst error {worst:e}");
        assert_eq!(atan_pos(0.0, 0.0), 0.0);
        assert_eq!(atan_pos(0.0, 2.0), 0.0);
        assert_eq!(atan_pos(3.0, 0.0), FRAC_PI_2);
    }

    #[test]
    fn atan2_acos_asin_match_libm_in_every_quadrant() {
        let mut worst: f64 = 0.0;
        for k in -1000..=1000 {
            let angle = PI * f64::from(k) / 1000.0;
            for radius in [1e-3, 1.0, 7.0, 1e5] {
                let (y, x) = (radius * angle.sin(), radius * angle.cos());
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
            let u = f64::from(k) / 1000.0;
            worst = worst.max((acos(u) - u.acos()).abs());
            worst = worst.max((asin(u) - u.asin()).abs());
        }
        assert!(worst < 8.0 * f64::EPSILON, "worst error {worst:e}");
        assert_eq!(atan2(0.0, -1.0), PI);
        assert_eq!(atan2(-0.0, -1.0), -PI);
        assert_eq!(atan2(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
        assert!(atan2(f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn sin_cos_matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for k in -n..=n {
            // Every octant, well past 2π, and some large arguments.
            let x = f64::from(k) * 1.234_567e-4 + if k % 97 == 0 { 1e4 } else { 0.0 };
            let (s, c) = sin_cos(x);
            let (ws, wc) = x.sin_cos();
            worst = worst.max((s - ws).abs()).max((c - wc).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst error {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    #[test]
    fn atan2_over_matches_libm_across_its_three_branches() {
        // The log map's factor atan2(y, x)/y at unit (x, y) = (cos a, sin a):
        // the series (a below 1.8°, z ≤ 1e-3, both sides of the cut), the
        // rational (to 33°) and atan2 beyond, on both sides of x = 0.
        let mut worst: f64 = 0.0;
        let mut branches = [0; 3];
        for k in 1..=40_000 {
            let a = PI * f64::from(k) / 40_001.0 * if k % 2 == 0 { 1.0 } else { 1e-3 };
            let (y, x) = (a.sin(), a.cos());
            let z = (y / x).powi(2);
            branches[usize::from(z > 1e-3 || x <= 0.0) + usize::from(z > 0.4356 || x <= 0.0)] += 1;
            let want = y.atan2(x) / y;
            worst = worst.max((atan2_over(y * y, x) - want).abs() / want.abs());
        }
        assert!(branches.iter().all(|&n| n > 1000), "{branches:?}");
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
        assert_eq!(atan2_over(0.0, 0.5), 2.0);
        // Lanes on different branches give each lane's f64 bits.
        let xs = [1.0, 0.999_999, 0.99, 0.9, 0.5, 0.1, -0.3, -0.9];
        let y2 = xs.map(|x: f64| (1.0 - x * x).max(0.0));
        let v = atan2_over(V(y2), V(xs));
        for i in 0..LANES {
            assert_eq!(v.0[i].to_bits(), atan2_over(y2[i], xs[i]).to_bits());
        }
    }

    #[test]
    fn lanes_compute_the_bits_of_the_f64_code() {
        let xs: [f64; LANES] = [-7.3, -1.0, -0.0, 0.0, 0.4, 1.9, 3.2, 1e4];
        let v = V(xs);
        let (s, c) = sin_cos(v);
        let a = atan2(v, V([2.0, -1.0, 0.5, -0.5, 0.0, -3.0, 1.0, 1e-3]));
        for i in 0..LANES {
            let (ss, cc) = sin_cos(xs[i]);
            assert_eq!(
                (s.0[i].to_bits(), c.0[i].to_bits()),
                (ss.to_bits(), cc.to_bits())
            );
            let y = [2.0, -1.0, 0.5, -0.5, 0.0, -3.0, 1.0, 1e-3][i];
            assert_eq!(a.0[i].to_bits(), atan2(xs[i], y).to_bits());
        }
    }
}
