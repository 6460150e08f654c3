//! [`LANES`] vehicles side by side: the lane type of the batch engine.
//!
//! [`V`] is `[f64; LANES]` with element-wise arithmetic written as plain
//! loops, [`M`] its mask. Inlined into a function compiled with AVX-512 or
//! AVX2 enabled (the batch picks one at run time, `crate::batch`), each loop
//! becomes one or two vector instructions; without them the same code runs
//! as SSE2 pairs. Every operation is the IEEE operation of the `f64` code
//! (no fused multiply-add, no reassociation), so a lane computes exactly
//! what [`Real`] for `f64` computes from the same inputs, on any machine and
//! in every build.
//!
//! [`Lanes`] moves a value between its one-vehicle form (`X<f64>`) and its
//! lane form (`X<V>`): the gather and scatter of the batch.

// Lane loops index by lane on purpose: `for i in 0..LANES` over fixed
// arrays is the form the vectoriser turns into one instruction.
#![allow(clippy::needless_range_loop)]

use core::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

use nalgebra::{Quaternion, SMatrix, SVector, Unit};

use super::real::{Mask, Real};

/// Vehicles per block: 8 doubles, one AVX-512 register (two AVX2 ones).
pub const LANES: usize = 8;

/// One `f64` per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct V(pub [f64; LANES]);

/// One `bool` per lane, held as a lane's bits: all ones for `true`, zero for
/// `false` (what a vector comparison gives, so that masks stay in vector
/// registers and selects are bitwise).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct M(pub [u64; LANES]);

/// `true` as a lane mask.
const ON: u64 = u64::MAX;

impl M {
    /// The mask of `lanes` (`true` on).
    #[must_use]
    pub fn of(lanes: [bool; LANES]) -> Self {
        M(lanes.map(|b| if b { ON } else { 0 }))
    }
}

impl Default for V {
    #[inline(always)]
    fn default() -> Self {
        Self([0.0; LANES])
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $assign:ident, $assign_method:ident, $op:tt) => {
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
        impl $assign for V {
            #[inline(always)]
            fn $assign_method(&mut self, o: V) {
                *self = *self $op o;
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, +);
binary!(Sub, sub, SubAssign, sub_assign, -);
binary!(Mul, mul, MulAssign, mul_assign, *);
binary!(Div, div, DivAssign, div_assign, /);

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        self.map(|x| -x)
    }
}

impl num_traits::Zero for V {
    #[inline(always)]
    fn zero() -> Self {
        Self([0.0; LANES])
    }
    fn is_zero(&self) -> bool {
        self.0.iter().all(|x| *x == 0.0)
    }
}

impl num_traits::One for V {
    #[inline(always)]
    fn one() -> Self {
        Self([1.0; LANES])
    }
}

impl V {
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

    /// `f` on two lanes' values, lane by lane.
    #[inline(always)]
    fn zip(self, o: V, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = f(self.0[i], o.0[i]);
        }
        V(r)
    }

    /// `f` on two lanes' values, a mask.
    #[inline(always)]
    fn test(self, o: V, f: impl Fn(f64, f64) -> bool) -> M {
        let mut r = [0; LANES];
        for i in 0..LANES {
            r[i] = if f(self.0[i], o.0[i]) { ON } else { 0 };
        }
        M(r)
    }
}

macro_rules! mask_binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for M {
            type Output = M;
            #[inline(always)]
            fn $method(self, o: M) -> M {
                let mut r = [0; LANES];
                for i in 0..LANES {
                    r[i] = self.0[i] $op o.0[i];
                }
                M(r)
            }
        }
    };
}

mask_binary!(BitAnd, bitand, &);
mask_binary!(BitOr, bitor, |);

impl Not for M {
    type Output = M;
    #[inline(always)]
    fn not(self) -> M {
        let mut r = [0; LANES];
        for i in 0..LANES {
            r[i] = !self.0[i];
        }
        M(r)
    }
}

impl Mask for M {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        M([if b { ON } else { 0 }; LANES])
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> bool) -> Self {
        M(core::array::from_fn(|i| if f(i) { ON } else { 0 }))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
    #[inline(always)]
    fn any(self) -> bool {
        let mut a = 0;
        for i in 0..LANES {
            a |= self.0[i];
        }
        a != 0
    }
    #[inline(always)]
    fn all(self) -> bool {
        let mut a = ON;
        for i in 0..LANES {
            a &= self.0[i];
        }
        a == ON
    }
}

impl Real for V {
    type Mask = M;
    type Each<X>
        = [X; LANES]
    where
        X: Clone + core::fmt::Debug;
    const LANES: usize = LANES;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; LANES])
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(core::array::from_fn(f))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn set_lane(&mut self, i: usize, x: f64) {
        self.0[i] = x;
    }
    #[inline(always)]
    fn each<X: Clone + core::fmt::Debug>(f: impl FnMut(usize) -> X) -> [X; LANES] {
        core::array::from_fn(f)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        self.map(super::real::floor)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.zip(sign, f64::copysign)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, <f64 as Real>::min)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, <f64 as Real>::max)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = <f64 as Real>::clamp(self.0[i], lo.0[i], hi.0[i]);
        }
        V(r)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M {
        self.test(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M {
        self.test(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M {
        self.test(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M {
        self.test(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn equals(self, o: Self) -> M {
        self.test(o, |a, b| a == b)
    }
    #[inline(always)]
    #[allow(clippy::eq_op)]
    fn finite(self) -> M {
        // `x − x` is 0 exactly for finite `x`, NaN for ±∞ and NaN.
        let mut r = [0; LANES];
        for i in 0..LANES {
            r[i] = if self.0[i] - self.0[i] == 0.0 { ON } else { 0 };
        }
        M(r)
    }
    #[inline(always)]
    fn select(m: M, a: Self, b: Self) -> Self {
        let mut r = [0.0; LANES];
        for i in 0..LANES {
            r[i] = f64::from_bits((a.0[i].to_bits() & m.0[i]) | (b.0[i].to_bits() & !m.0[i]));
        }
        V(r)
    }
}

/// A value with a one-vehicle form (`Self`, over `f64`) and a lane form
/// ([`Lanes::Packed`], over [`V`]): what the batch gathers into its blocks
/// and scatters back out, field by field.
pub trait Lanes: Sized {
    /// The lane form: [`LANES`] of `Self` side by side.
    type Packed;
    /// Lane `i` is `lanes[i]`.
    fn pack(lanes: [&Self; LANES]) -> Self::Packed;
    /// Lane `i`.
    fn unpack(packed: &Self::Packed, i: usize) -> Self;
    /// Sets lane `i` to `value`.
    fn repack(packed: &mut Self::Packed, i: usize, value: &Self);
}

impl Lanes for f64 {
    type Packed = V;
    #[inline]
    fn pack(lanes: [&f64; LANES]) -> V {
        V(lanes.map(|x| *x))
    }
    #[inline]
    fn unpack(p: &V, i: usize) -> f64 {
        p.0[i]
    }
    #[inline]
    fn repack(p: &mut V, i: usize, v: &f64) {
        p.0[i] = *v;
    }
}

impl Lanes for bool {
    type Packed = M;
    #[inline]
    fn pack(lanes: [&bool; LANES]) -> M {
        M::of(lanes.map(|x| *x))
    }
    #[inline]
    fn unpack(p: &M, i: usize) -> bool {
        p.0[i] != 0
    }
    #[inline]
    fn repack(p: &mut M, i: usize, v: &bool) {
        p.0[i] = if *v { ON } else { 0 };
    }
}

impl<const R: usize, const C: usize> Lanes for SMatrix<f64, R, C> {
    type Packed = SMatrix<V, R, C>;
    #[inline]
    fn pack(lanes: [&Self; LANES]) -> Self::Packed {
        SMatrix::from_fn(|r, c| V(lanes.map(|x| x[(r, c)])))
    }
    #[inline]
    fn unpack(p: &Self::Packed, i: usize) -> Self {
        SMatrix::from_fn(|r, c| p[(r, c)].0[i])
    }
    #[inline]
    fn repack(p: &mut Self::Packed, i: usize, v: &Self) {
        for r in 0..R {
            for c in 0..C {
                p[(r, c)].0[i] = v[(r, c)];
            }
        }
    }
}

impl Lanes for Quaternion<f64> {
    type Packed = Quaternion<V>;
    #[inline]
    fn pack(lanes: [&Self; LANES]) -> Self::Packed {
        Quaternion::from(Lanes::pack(lanes.map(|q| &q.coords)))
    }
    #[inline]
    fn unpack(p: &Self::Packed, i: usize) -> Self {
        Quaternion::from(<SVector<f64, 4> as Lanes>::unpack(&p.coords, i))
    }
    #[inline]
    fn repack(p: &mut Self::Packed, i: usize, v: &Self) {
        Lanes::repack(&mut p.coords, i, &v.coords);
    }
}

impl Lanes for Unit<Quaternion<f64>> {
    type Packed = Unit<Quaternion<V>>;
    #[inline]
    fn pack(lanes: [&Self; LANES]) -> Self::Packed {
        Unit::new_unchecked(Lanes::pack(lanes.map(|q| q.as_ref())))
    }
    #[inline]
    fn unpack(p: &Self::Packed, i: usize) -> Self {
        Unit::new_unchecked(Lanes::unpack(p.as_ref(), i))
    }
    #[inline]
    fn repack(p: &mut Self::Packed, i: usize, v: &Self) {
        Lanes::repack(p.as_mut_unchecked(), i, v.as_ref());
    }
}

/// Implements [`Lanes`] for `$name<f64>` ↔ `$name<V>`, field by field.
macro_rules! lanes_fields {
    ($name:ident { $($field:ident),* $(,)? }) => {
        impl $crate::math::lanes::Lanes for $name<f64> {
            type Packed = $name<$crate::math::lanes::V>;
            #[inline]
            fn pack(l: [&Self; $crate::math::lanes::LANES]) -> Self::Packed {
                $name { $($field: $crate::math::lanes::Lanes::pack(l.map(|x| &x.$field))),* }
            }
            #[inline]
            fn unpack(p: &Self::Packed, i: usize) -> Self {
                $name { $($field: $crate::math::lanes::Lanes::unpack(&p.$field, i)),* }
            }
            #[inline]
            fn repack(p: &mut Self::Packed, i: usize, v: &Self) {
                $($crate::math::lanes::Lanes::repack(&mut p.$field, i, &v.$field);)*
            }
        }
    };
}
pub(crate) use lanes_fields;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_max_and_finite_follow_the_f64_code_lane_by_lane() {
        let a = V([1.0, -0.0, 0.0, f64::NAN, 2.0, f64::INFINITY, -3.0, 5.0]);
        let b = V([2.0, 0.0, -0.0, 1.0, f64::NAN, 1.0, -3.0, -5.0]);
        for i in 0..LANES {
            let (x, y) = (a.0[i], b.0[i]);
            assert_eq!(a.min(b).0[i].to_bits(), Real::min(x, y).to_bits());
            assert_eq!(a.max(b).0[i].to_bits(), Real::max(x, y).to_bits());
            assert_eq!(a.finite().lane(i), x.is_finite());
        }
    }

    #[test]
    fn lanes_round_trip() {
        let vs: [SVector<f64, 3>; LANES] =
            core::array::from_fn(|i| SVector::from([i as f64, -(i as f64), 0.5]));
        let mut p = Lanes::pack(vs.each_ref());
        for (i, v) in vs.iter().enumerate() {
            assert_eq!(&<SVector<f64, 3> as Lanes>::unpack(&p, i), v);
        }
        Lanes::repack(&mut p, 3, &SVector::from([9.0, 9.0, 9.0]));
        assert_eq!(p[1].0[3], 9.0);
        assert_eq!(p[1].0[2], -2.0);
    }
}
