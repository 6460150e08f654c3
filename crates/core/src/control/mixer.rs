//! The mixer: the inverse of eq. (3), limited to what the rotors can give.

use nalgebra::Vector4;

use crate::math::lanes::lanes_fields;
use crate::math::real::{Mask, Real, select};
use crate::vehicle::{RotorGeometry, Wrench, rotor_squares};

/// What the mixer does when the exact inverse of eq. (3) asks a rotor for a
/// speed outside `[0, Ω_max]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Allocation {
    /// Clamp each `Ωi²` to `[0, Ω_max²]` (the paper's scheme). The default.
    #[default]
    Clamp,
    /// Keep roll and pitch torque, give up yaw torque first, then collective
    /// thrust, and only then scale roll and pitch down (as PX4 desaturates).
    Prioritized,
}

/// Rotor speeds the mixer asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixerOutput<T: Real = f64> {
    /// `Ω_d,1..4`, rad/s, in `[0, Ω_max]`.
    pub rotor_speeds_d: Vector4<T>,
    /// Whether the exact inverse was out of range and had to be limited.
    pub saturated: T::Mask,
}

/// The inverse of eq. (3) for one vehicle (or lanes of them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixer<T: Real = f64> {
    /// `1/k`, `1/(k ly)`, `1/(k lx)`, `1/b`.
    inverse_k: T,
    inverse_k_ly: T,
    inverse_k_lx: T,
    inverse_b: T,
    max_square: T,
    prioritized: T::Mask,
}

lanes_fields!(Mixer {
    inverse_k,
    inverse_k_ly,
    inverse_k_lx,
    inverse_b,
    max_square,
    prioritized
});

/// Directions, in `Ω²` space, along which each wrench component moves the
/// four rotors (columns of the inverse of eq. 3, times 4).
const ROLL: [f64; 4] = [1.0, 1.0, -1.0, -1.0];
const PITCH: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const YAW: [f64; 4] = [-1.0, 1.0, -1.0, 1.0];

impl Mixer {
    /// A mixer for `geometry` with rotor speeds limited to `[0, max_speed]`
    /// (rad/s).
    #[must_use]
    pub fn new(geometry: RotorGeometry, max_speed: f64, allocation: Allocation) -> Self {
        let k = geometry.thrust_coefficient();
        Self {
            inverse_k: 1.0 / k,
            inverse_k_ly: 1.0 / (k * geometry.ly()),
            inverse_k_lx: 1.0 / (k * geometry.lx()),
            inverse_b: 1.0 / geometry.drag_coefficient(),
            max_square: max_speed * max_speed,
            prioritized: allocation == Allocation::Prioritized,
        }
    }
}

impl<T: Real> Mixer<T> {
    /// Rotor speeds for the wrench `(F, τ)`.
    ///
    /// Within the limits, `geometry.wrench(mix(w).rotor_speeds_d) == w`.
    #[must_use]
    #[inline(always)]
    pub fn mix(&self, wrench: &Wrench<T>) -> MixerOutput<T> {
        let squares = rotor_squares(
            self.inverse_k,
            self.inverse_k_ly,
            self.inverse_k_lx,
            self.inverse_b,
            wrench,
        );
        let (zero, m) = (T::splat(0.0), self.max_square);
        let mut inside = T::Mask::splat(true);
        for i in 0..4 {
            inside = inside & squares[i].ge(zero) & squares[i].le(m);
        }
        let limited = if inside.all() {
            squares
        } else {
            let clamped = Vector4::new(
                squares[0].clamp(zero, m),
                squares[1].clamp(zero, m),
                squares[2].clamp(zero, m),
                squares[3].clamp(zero, m),
            );
            let limited = if self.prioritized.any() {
                select(self.prioritized, self.prioritized(wrench), clamped)
            } else {
                clamped
            };
            select(inside, squares, limited)
        };
        MixerOutput {
            rotor_speeds_d: Vector4::new(
                limited[0].sqrt(),
                limited[1].sqrt(),
                limited[2].sqrt(),
                limited[3].sqrt(),
            ),
            saturated: !inside,
        }
    }

    /// Roll and pitch first, then yaw, then thrust (see [`Allocation::Prioritized`]).
    #[inline(always)]
    fn prioritized(&self, wrench: &Wrench<T>) -> Vector4<T> {
        let c = T::splat;
        let (zero, m) = (c(0.0), self.max_square);
        let quarter = c(0.25);
        let thrust = quarter * wrench.thrust * self.inverse_k;
        let b = quarter * wrench.torque_b.x * self.inverse_k_ly;
        let cc = quarter * wrench.torque_b.y * self.inverse_k_lx;
        let d = quarter * wrench.torque_b.z * self.inverse_b;
        let rp: [T; 4] = core::array::from_fn(|i| b * c(ROLL[i]) + cc * c(PITCH[i]));
        let (lo, hi) = min_max(&rp);
        // Even roll and pitch alone do not fit: scale them to the range.
        let over = (hi - lo).gt(m);
        let scale = m / (hi - lo);
        let rp: [T; 4] = core::array::from_fn(|i| T::select(over, rp[i] * scale, rp[i]));
        let lo = T::select(over, lo * scale, lo);
        let hi = T::select(over, hi * scale, hi);
        // Thrust as close to the demand as roll and pitch allow.
        // (max-then-min, not clamp: after scaling, rounding may leave −lo a hair above m − hi.)
        let t = thrust.max(-lo).min(m - hi);
        // The largest share of yaw that still fits.
        let mut yaw_share = c(1.0);
        for i in 0..4 {
            let y = d * c(YAW[i]);
            let base = t + rp[i];
            let up = (m - base) / y;
            let down = -base / y;
            let bound = T::select(y.gt(zero), up, T::select(y.lt(zero), down, yaw_share));
            yaw_share = yaw_share.min(bound);
        }
        let yaw_share = yaw_share.max(zero);
        crate::math::real::matrix(|i, _| (t + rp[i] + yaw_share * d * c(YAW[i])).clamp(zero, m))
    }
}

fn min_max<T: Real>(v: &[T; 4]) -> (T, T) {
    let (mut lo, mut hi) = (v[0], v[0]);
    for x in &v[1..] {
        lo = lo.min(*x);
        hi = hi.max(*x);
    }
    (lo, hi)
}
