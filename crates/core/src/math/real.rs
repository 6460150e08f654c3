//! The scalar the physics is written over: `f64` for one vehicle, or a lane
//! type holding one vehicle per lane ([`super::lanes::V`]) for the batch.
//!
//! Every law of the simulator (the plant, RK4, the cascade, the trajectories,
//! the wind, the ground, the estimator, the stop checks) is written once,
//! generic over a [`Real`], with nalgebra's vectors and quaternions as its
//! containers (`Vector3<T>`, `UnitQuaternion<T>`: for `T = f64` exactly the
//! types of the public API). A `Real` offers the IEEE operations (`+ − × ÷`,
//! `√`, `floor`, comparisons) lane by lane and nothing fused or reordered, so
//! a lane computes exactly the bits the `f64` code computes from the same
//! inputs. The transcendentals are written once too, over `Real`
//! ([`super::trig`]): the `f64` run and the lanes call the same code.
//!
//! Branches are [`Mask`]s and [`Real::select`]: for `f64` a mask is a `bool`
//! and a select an `if` (the single run skips what it does not need, as
//! `if T::Mask::any(m)` guards do); for lanes both sides are computed and
//! each lane takes its own.
//!
//! Per-vehicle values that are not numbers (a random stream, a trajectory,
//! a status) are kept [`Real::Each`]: one for `f64`, one per lane for lanes.

use core::fmt::Debug;
use core::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

/// A lane mask: `bool` for one vehicle, one `bool` per lane for lanes.
pub trait Mask:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + Not<Output = Self>
{
    /// The same value in every lane.
    fn splat(b: bool) -> Self;
    /// Lane `i` is `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> bool) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> bool;
    /// Whether some lane is set.
    fn any(self) -> bool;
    /// Whether every lane is set.
    fn all(self) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        b
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> bool) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _: usize) -> bool {
        self
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
}

/// One number per vehicle: `f64`, or one `f64` per lane.
///
/// The arithmetic operators are the IEEE ones, lane by lane. `min`, `max`
/// and `clamp` are written `a < b ? a : b` (the semantics of the x86
/// `minpd`), identically for both, so that NaN and `±0` come out the same.
pub trait Real:
    nalgebra::Scalar
    + Copy
    + Default
    + Send
    + Sync
    + num_traits::Zero
    + num_traits::One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// Its mask.
    type Mask: Mask;
    /// One `X` per lane (`[X; 1]` for `f64`).
    type Each<X>: AsRef<[X]> + AsMut<[X]> + Clone + Debug
    where
        X: Clone + Debug;
    /// Lanes (1 for `f64`).
    const LANES: usize;

    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `i` is `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// Sets lane `i`.
    fn set_lane(&mut self, i: usize, x: f64);
    /// One `X` per lane, lane `i` being `f(i)`.
    fn each<X: Clone + Debug>(f: impl FnMut(usize) -> X) -> Self::Each<X>;

    /// IEEE square root (exact).
    fn sqrt(self) -> Self;
    /// `|x|`.
    fn abs(self) -> Self;
    /// The largest whole number `≤ x` ([`floor`]'s formula, the same for
    /// `f64` and lanes: no rounding instruction the baseline x86-64 lacks).
    fn floor(self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// `self < o ? self : o`.
    fn min(self, o: Self) -> Self;
    /// `self > o ? self : o`.
    fn max(self, o: Self) -> Self;
    /// `lo` below it, `hi` above it (`lo ≤ hi`; NaN stays NaN).
    fn clamp(self, lo: Self, hi: Self) -> Self;

    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self ≤ o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self ≥ o`.
    fn ge(self, o: Self) -> Self::Mask;
    /// `self == o`.
    fn equals(self, o: Self) -> Self::Mask;
    /// Neither infinite nor NaN.
    fn finite(self) -> Self::Mask;
    /// `a` where `m` is set, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    type Each<X>
        = [X; 1]
    where
        X: Clone + Debug;
    const LANES: usize = 1;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _: usize, x: f64) {
        *self = x;
    }
    #[inline(always)]
    fn each<X: Clone + Debug>(mut f: impl FnMut(usize) -> X) -> [X; 1] {
        [f(0)]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        floor(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        if self < o { self } else { o }
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        if self > o { self } else { o }
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        let y = if self < lo { lo } else { self };
        if self > hi { hi } else { y }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn equals(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

/// `⌊x⌋` by round-to-nearest: `r = (x + M) − M` with `M = 1.5 · 2⁵²` rounds
/// `x` to a whole number (exact for `|x| < 2⁵¹`), less 1 where that rounded
/// up; `x` itself where `|x| ≥ 2⁵¹` (already whole) or NaN. Plain `+`, `−`
/// and comparisons: a vector instruction on every x86-64, where `floor` on
/// the baseline is a library call.
#[inline(always)]
#[must_use]
pub fn floor(x: f64) -> f64 {
    const M: f64 = 6_755_399_441_055_744.0;
    let r = (x + M) - M;
    let r = if r > x { r - 1.0 } else { r };
    if x.abs() < 2_251_799_813_685_248.0 {
        r
    } else {
        x
    }
}

/// `a` where every lane of `m` is set, `b` where none is, and lane by lane
/// otherwise: [`select`] that costs one test when the lanes agree (always,
/// for `f64`).
#[inline(always)]
pub fn choose<T: Real, S: Select<T>>(m: T::Mask, a: S, b: S) -> S {
    if m.all() {
        a
    } else if !m.any() {
        b
    } else {
        S::select(m, a, b)
    }
}

/// `SMatrix::from_fn`, always inlined: entry `(r, c)` is `f(r, c)`.
///
/// nalgebra's `from_fn` (and `core::array::from_fn`) is only an inlining
/// hint, which LLVM declines for matrices of lanes; a function called from
/// the batch's AVX-512 build but left out of line is compiled for the
/// baseline, so each of its lane operations takes four instructions and the
/// matrix goes through memory. The laws build their matrices with this.
#[inline(always)]
#[must_use]
pub fn matrix<T: Real, const R: usize, const C: usize>(
    mut f: impl FnMut(usize, usize) -> T,
) -> nalgebra::SMatrix<T, R, C> {
    // Zeros overwritten entry by entry: the loops unroll, the zeros are dead.
    let mut columns = [[T::splat(0.0); R]; C];
    for (c, column) in columns.iter_mut().enumerate() {
        for (r, x) in column.iter_mut().enumerate() {
            *x = f(r, c);
        }
    }
    nalgebra::SMatrix::from_data(nalgebra::ArrayStorage(columns))
}

/// Values that can be chosen lane by lane: numbers, and the vectors,
/// quaternions and states built from them.
pub trait Select<T: Real>: Sized {
    /// `a` in the lanes where `m` is set, `b` in the others.
    fn select(m: T::Mask, a: Self, b: Self) -> Self;
}

impl<T: Real> Select<T> for T {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        T::select(m, a, b)
    }
}

impl<T: Real, const R: usize, const C: usize> Select<T> for nalgebra::SMatrix<T, R, C> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        matrix(|r, c| T::select(m, a[(r, c)], b[(r, c)]))
    }
}

impl<T: Real> Select<T> for nalgebra::Quaternion<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        Self::from(Select::select(m, a.coords, b.coords))
    }
}

impl<T: Real> Select<T> for nalgebra::UnitQuaternion<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        Self::new_unchecked(Select::select(m, a.into_inner(), b.into_inner()))
    }
}

/// `a` where `m` is set, `b` elsewhere, for any [`Select`] value.
#[inline(always)]
pub fn select<T: Real, S: Select<T>>(m: T::Mask, a: S, b: S) -> S {
    S::select(m, a, b)
}

/// Implements [`Select`] for a struct generic over `T: Real`, field by field.
macro_rules! select_fields {
    ($name:ident { $($field:ident),* $(,)? }) => {
        impl<T: $crate::math::Real> $crate::math::real::Select<T> for $name<T> {
            #[inline(always)]
            fn select(m: T::Mask, a: Self, b: Self) -> Self {
                Self { $($field: $crate::math::real::Select::<T>::select(m, a.$field, b.$field)),* }
            }
        }
    };
}
pub(crate) use select_fields;

/// A value read and written one lane at a time, in its `f64` form (for the
/// per-vehicle work the lanes cannot share: random draws, queues).
pub trait PerLane<T: Real> {
    /// The value of one lane.
    type One;
    /// Lane `i`.
    fn pick(&self, i: usize) -> Self::One;
    /// Sets lane `i`.
    fn place(&mut self, i: usize, v: &Self::One);
}

impl<T: Real> PerLane<T> for T {
    type One = f64;
    #[inline(always)]
    fn pick(&self, i: usize) -> f64 {
        self.lane(i)
    }
    #[inline(always)]
    fn place(&mut self, i: usize, v: &f64) {
        self.set_lane(i, *v);
    }
}

impl<T: Real, const R: usize, const C: usize> PerLane<T> for nalgebra::SMatrix<T, R, C> {
    type One = nalgebra::SMatrix<f64, R, C>;
    #[inline(always)]
    fn pick(&self, i: usize) -> Self::One {
        matrix(|r, c| self[(r, c)].lane(i))
    }
    #[inline(always)]
    fn place(&mut self, i: usize, v: &Self::One) {
        for r in 0..R {
            for c in 0..C {
                self[(r, c)].set_lane(i, v[(r, c)]);
            }
        }
    }
}

impl<T: Real> PerLane<T> for nalgebra::UnitQuaternion<T> {
    type One = nalgebra::UnitQuaternion<f64>;
    #[inline(always)]
    fn pick(&self, i: usize) -> Self::One {
        Self::One::new_unchecked(nalgebra::Quaternion::from(self.as_ref().coords.pick(i)))
    }
    #[inline(always)]
    fn place(&mut self, i: usize, v: &Self::One) {
        self.as_mut_unchecked().coords.place(i, &v.as_ref().coords);
    }
}
