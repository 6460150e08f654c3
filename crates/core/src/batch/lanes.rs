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
//! The only approximation is [`atan_pos`], a rational approximation of
//! `atan2(y, x)` for `y, x ≥ 0` (Cephes' `atan`, about 1 ulp), used where
//! the scalar code calls `f64::atan2`.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// Lanes per block: 4 doubles, one AVX2 register.
pub const LANES: usize = 4;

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

    /// `f64::clamp` lane by lane (`lo ≤ hi`; NaN stays NaN).
    #[inline(always)]
    #[must_use]
    pub fn clamp(self, lo: V, hi: V) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            let x = self.0[i];
            r[i] = if x < lo.0[i] {
                lo.0[i]
            } else if x > hi.0[i] {
                hi.0[i]
            } else {
                x
            };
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
/// With `t = min/max ∈ [0, 1]`, reduced to `|r| ≤ 0.66` by
/// `atan t = π/4 + atan((t − 1)/(t + 1))` for `t > 0.66`, then Cephes'
/// rational approximation `atan r = r + r z P(z)/Q(z)`, `z = r²`
/// (Moshier, *Cephes Math Library*, `atan.c`; relative error about
/// `1e-16`), and `π/2 − atan t` when `y > x`. Plain `*`, `+`, `/`: the same
/// result on every machine.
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
        let t = lo / if hi > 0.0 { hi } else { 1.0 };
        let big = t > 0.66;
        let r = if big { (t - 1.0) / (t + 1.0) } else { t };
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
        let mut a = r + r * z * p / q;
        if big {
            a += FRAC_PI_4;
        }
        if swap {
            a = FRAC_PI_2 - a;
        }
        out[i] = a;
    }
    V(out)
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
}
