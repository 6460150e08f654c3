//! The mixer: the inverse of eq. (3), limited to what the rotors can give.

use nalgebra::Vector4;

use crate::vehicle::{RotorGeometry, Wrench};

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
pub struct MixerOutput {
    /// `Ω_d,1..4`, rad/s, in `[0, Ω_max]`.
    pub rotor_speeds_d: Vector4<f64>,
    /// Whether the exact inverse was out of range and had to be limited.
    pub saturated: bool,
}

/// The inverse of eq. (3) for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixer {
    geometry: RotorGeometry,
    max_square: f64,
    allocation: Allocation,
}

/// Directions, in `Ω²` space, along which each wrench component moves the
/// four rotors (columns of the inverse of eq. 3, times 4).
const ROLL: [f64; 4] = [1.0, 1.0, -1.0, -1.0];
const PITCH: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const YAW: [f64; 4] = [-1.0, 1.0, -1.0, 1.0];

impl Mixer {
    /// A mixer for `geometry` with rotor speeds limited to `[0, max_speed]`
    /// [rad/s].
    #[must_use]
    pub fn new(geometry: RotorGeometry, max_speed: f64, allocation: Allocation) -> Self {
        Self {
            geometry,
            max_square: max_speed * max_speed,
            allocation,
        }
    }

    /// Rotor speeds for the wrench `(F, τ)`.
    ///
    /// Within the limits, `geometry.wrench(mix(w).rotor_speeds_d) == w`.
    #[must_use]
    #[inline]
    pub fn mix(&self, wrench: &Wrench) -> MixerOutput {
        let squares = self.geometry.squares_for(wrench);
        let m = self.max_square;
        let inside = squares.iter().all(|&s| (0.0..=m).contains(&s));
        let limited = if inside {
            squares
        } else {
            match self.allocation {
                Allocation::Clamp => squares.map(|s| s.clamp(0.0, m)),
                Allocation::Prioritized => self.prioritized(wrench),
            }
        };
        MixerOutput {
            rotor_speeds_d: limited.map(f64::sqrt),
            saturated: !inside,
        }
    }

    /// Roll and pitch first, then yaw, then thrust (see [`Allocation::Prioritized`]).
    fn prioritized(&self, wrench: &Wrench) -> Vector4<f64> {
        let g = &self.geometry;
        let m = self.max_square;
        let thrust = 0.25 * wrench.thrust / g.thrust_coefficient();
        let b = 0.25 * wrench.torque_b.x / (g.thrust_coefficient() * g.ly());
        let c = 0.25 * wrench.torque_b.y / (g.thrust_coefficient() * g.lx());
        let d = 0.25 * wrench.torque_b.z / g.drag_coefficient();
        let mut rp: [f64; 4] = core::array::from_fn(|i| b * ROLL[i] + c * PITCH[i]);
        let (mut lo, mut hi) = min_max(&rp);
        if hi - lo > m {
            // Even roll and pitch alone do not fit: scale them to the range.
            let scale = m / (hi - lo);
            rp.iter_mut().for_each(|v| *v *= scale);
            lo *= scale;
            hi *= scale;
        }
        // Thrust as close to the demand as roll and pitch allow.
        // (max-then-min, not clamp: after scaling, rounding may leave −lo a hair above m − hi.)
        let t = thrust.max(-lo).min(m - hi);
        // The largest share of yaw that still fits.
        let mut yaw_share: f64 = 1.0;
        for i in 0..4 {
            let y = d * YAW[i];
            let base = t + rp[i];
            if y > 0.0 {
                yaw_share = yaw_share.min((m - base) / y);
            } else if y < 0.0 {
                yaw_share = yaw_share.min(-base / y);
            }
        }
        let yaw_share = yaw_share.max(0.0);
        Vector4::from_fn(|i, _| (t + rp[i] + yaw_share * d * YAW[i]).clamp(0.0, m))
    }
}

fn min_max(v: &[f64; 4]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}
