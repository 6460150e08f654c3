//! `L` values side by side: the lane type of the batch kernel.
//!
//! [`V`] is `[f64; LANES]` with element-wise arithmetic written as plain
//! loops. Inlined into a function compiled with AVX2 enabled (see
//! [`super::kernel`]) each loop becomes one vector instruction; without it
//! the same code runs as SSE2 pairs or scalars. Every operation is the IEEE
//! operation of the scalar code (no fused multiply-add, no reassociation),
//! so a lane computes exactly what the scalar code computes from the same
//! inputs, on any machine.
//!
//! The only approximations are [`atan_pos`] (`atan2(y, x)` for `y, x ≥ 0`)
//! and [`sin_cos`], Cephes' rational and polynomial approximations (about
//! 1 ulp), used where the scalar code calls `f64::atan2` and `f64::sin_cos`.

// Lane loops index by lane on purpose: `for i in 0..LANES` over fixed
// arrays is the form the vectoriser turns into one instruction.
#![allow(clippy::needless_range_loop)]

use core::ops::{Add, Div, Mul, Neg, Sub};

/// Lanes per block: 4 doubles, one AVX2 register.
pub const LANES: usize = 8;

/// One `f64` per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct V(pub [f64; LANES]);

impl Default for V {
    fn default() -> Self {
        Self::splat(0.0)
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for V {
            type Output = V;
            #[inline(always)]
            fn $method(self, o: V) -> V {
                let mut r = [0.0; LANES];
                for i in 0..LANES {
                    r[i] = self.0[i] $op o.0[i];
                }
                V(r)
            }
        }
        impl $trait<f64> for V {
            type Output = V;
            #[inline(always)]
            fn $method(self, o: f64) -> V {
                let mut r = [0.0; LANES];
                for i in 0..LANES {
                    r[i] = self.0[i] $op o;
                }
                V(r)
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        self.map(|x| -x)
    }
}

impl V {
    /// The same value in every lane.
    #[inline(always)]
    #[must_use]
    pub fn splat(x: f64) -> Self {
        Self([x; LANES])
    }

    /// `f` lane by lane.
    #[inline(always)]
    #[must_use]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = f(self.0[i]);
        }
        V(r)
    }

    /// IEEE square root (exact, as `f64::sqrt`).
    #[inline(always)]
    #[must_use]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// `f64::clamp` lane by lane (`lo ≤ hi`; NaN stays NaN), branch-free.
    #[inline(always)]
    #[must_use]
    pub fn clamp(self, lo: V, hi: V) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            let x = self.0[i];
            let y = if x < lo.0[i] { lo.0[i] } else { x };
            r[i] = if x > hi.0[i] { hi.0[i] } else { y };
        }
        V(r)
    }

    /// `|x|` lane by lane.
    #[inline(always)]
    #[must_use]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// The magnitude of `self` with the sign of `sign`, lane by lane.
    #[inline(always)]
    #[must_use]
    pub fn copysign(self, sign: V) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = self.0[i].copysign(sign.0[i]);
        }
        V(r)
    }

    /// `a` in the lanes where `cond(self)` holds, `b` in the others.
    #[inline(always)]
    #[must_use]
    pub fn select(self, cond: impl Fn(f64) -> bool, a: V, b: V) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = if cond(self.0[i]) { a.0[i] } else { b.0[i] };
        }
        V(r)
    }
}

/// `π/2`.
const FRAC_PI_2: f64 = core::f64::consts::FRAC_PI_2;
/// `π/4`.
const FRAC_PI_4: f64 = core::f64::consts::FRAC_PI_4;

/// `atan2(y, x)` for `y ≥ 0`, `x ≥ 0` (angle in `[0, π/2]`), lane by lane;
/// `0` when both are `0`.
///
/// With `lo = min(y, x)`, `hi = max(y, x)`, `r = lo/hi` reduced to
/// `|r| ≤ 0.66` by `atan t = π/4 + atan((lo − hi)/(lo + hi))` when
/// `lo/hi > 0.66`, then Cephes' rational approximation
/// `atan r = r + r z P(z)/Q(z)`, `z = r²` (Moshier, *Cephes Math Library*,
/// `atan.c`; relative error about `1e-16`), and `π/2 − atan` when `y > x`.
/// Branch-free, plain `*`, `+`, `/`: the same result on every machine.
#[inline(always)]
#[must_use]
pub fn atan_pos(y: V, x: V) -> V {
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        let (y, x) = (y.0[i], x.0[i]);
        let swap = y > x;
        let hi = if swap { y } else { x };
        let lo = if swap { x } else { y };
        // hi = 0 only when both are 0; 0/1 keeps the lane finite.
        let hi = if hi > 0.0 { hi } else { 1.0 };
        let big = lo > 0.66 * hi;
        let r = if big { lo - hi } else { lo } / if big { lo + hi } else { hi };
        let z = r * r;
        let p = (((-8.750_608_600_031_904e-1 * z - 1.615_753_718_733_365e1) * z
            - 7.500_855_792_314_705e1)
            * z
            - 1.228_866_684_490_136_2e2)
            * z
            - 6.485_021_904_942_025e1;
        let q = ((((z + 2.485_846_490_142_306e1) * z + 1.650_270_098_316_988_6e2) * z
            + 4.328_810_604_912_903e2)
            * z
            + 4.853_903_996_359_137e2)
            * z
            + 1.945_506_571_482_614e2;
        let a = r + r * z * p / q;
        let a = if big { a + FRAC_PI_4 } else { a };
        out[i] = if swap { FRAC_PI_2 - a } else { a };
    }
    V(out)
}

/// `(sin x, cos x)` lane by lane, for `|x|` up to about `1e6` rad.
///
/// Cephes' `sin.c`/`cos.c` (Moshier): `x` reduced to `z ∈ [−π/4, π/4]` by
/// the nearest even multiple `y` of `π/4`, subtracted in three parts
/// (`DP1 + DP2 + DP3 = π/4`, exact products), then the minimax polynomials
/// `sin z = z + z³ S(z²)`, `cos z = 1 − z²/2 + z⁴ C(z²)` (about 1 ulp), and
/// the quadrant of `y` picks and signs them. Branch-free.
#[inline(always)]
#[must_use]
pub fn sin_cos(x: V) -> (V, V) {
    const FOUR_OVER_PI: f64 = 1.273_239_544_735_162_7;
    const DP1: f64 = 7.853_981_256_484_985e-1;
    const DP2: f64 = 3.774_894_707_930_798e-8;
    const DP3: f64 = 2.695_151_429_079_059_5e-15;
    let mut s_out = [0.0; LANES];
    let mut c_out = [0.0; LANES];
    for i in 0..LANES {
        let x = x.0[i];
        let ax = x.abs();
        let j = (ax * FOUR_OVER_PI).floor();
        // Round up to even: j + (j mod 2).
        let y = j + (j - 2.0 * (j * 0.5).floor());
        let z = ((ax - y * DP1) - y * DP2) - y * DP3;
        let zz = z * z;
        let s = z + z
            * zz
            * (((((1.589_623_015_765_465_7e-10 * zz - 2.505_074_776_285_780_7e-8) * zz
                + 2.755_731_362_138_572_3e-6)
                * zz
                - 1.984_126_982_958_954e-4)
                * zz
                + 8.333_333_333_322_118e-3)
                * zz
                - 1.666_666_666_666_663e-1);
        let c = 1.0 - 0.5 * zz
            + zz * zz
                * (((((-1.135_853_652_138_768_2e-11 * zz + 2.087_570_084_197_473e-9) * zz
                    - 2.755_731_417_929_674e-7)
                    * zz
                    + 2.480_158_728_885_170_5e-5)
                    * zz
                    - 1.388_888_888_887_305_6e-3)
                    * zz
                    + 4.166_666_666_666_659e-2);
        // Quadrant k = (y/2) mod 4 of the angle k π/2 + z: odd quadrants
        // swap sin and cos; sin is negative in 2, 3, cos in 1, 2 (all
        // computed, no branch).
        let half = y * 0.5;
        let k = half - 4.0 * (half * 0.25).floor();
        let odd = k - 2.0 * (k * 0.5).floor();
        let sv = if odd != 0.0 { c } else { s };
        let cv = if odd != 0.0 { s } else { c };
        let sin_sign = 1.0 - 2.0 * (k * 0.5).floor();
        let m = k + 1.0;
        let m = m - 4.0 * (m * 0.25).floor();
        let cos_sign = 1.0 - 2.0 * (m * 0.5).floor();
        let sin_sign = if x < 0.0 { -sin_sign } else { sin_sign };
        s_out[i] = sv * sin_sign;
        c_out[i] = cv * cos_sign;
    }
    (V(s_out), V(c_out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan_pos_matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let n = 20_000;
        for k in 0..=n {
            // Angles over [0, π/2], radii over several decades.
            let angle = FRAC_PI_2 * f64::from(k) / f64::from(n);
            let radius = 10f64.powi((k % 7) - 3);
            let (y, x) = (radius * angle.sin(), radius * angle.cos());
            let got = atan_pos(V::splat(y), V::splat(x)).0[0];
            let want = y.atan2(x);
            worst = worst.max((got - want).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst error {worst:e}");
        assert_eq!(atan_pos(V::splat(0.0), V::splat(0.0)).0[0], 0.0);
        assert_eq!(atan_pos(V::splat(0.0), V::splat(2.0)).0[0], 0.0);
        assert_eq!(atan_pos(V::splat(3.0), V::splat(0.0)).0[0], FRAC_PI_2);
    }

    #[test]
    fn sin_cos_matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for k in -n..=n {
            // Every octant, well past 2π, and some large arguments.
            let x = f64::from(k) * 1.234_567e-4 + if k % 97 == 0 { 1e4 } else { 0.0 };
            let (s, c) = sin_cos(V::splat(x));
            let (ws, wc) = x.sin_cos();
            worst = worst.max((s.0[0] - ws).abs()).max((c.0[0] - wc).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst error {worst:e}");
        let (s, c) = sin_cos(V::splat(0.0));
        assert_eq!((s.0[0], c.0[0]), (0.0, 1.0));
    }
}
