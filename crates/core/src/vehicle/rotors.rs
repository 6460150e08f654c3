//! Rotor geometry and the rotor-speed → thrust and torque map (paper eq. 3).

use nalgebra::{Vector3, Vector4};

use crate::math::Real;
use crate::params::{ParamError, positive};

/// Collective thrust along `z_B` and torque about the body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench<T: Real = f64> {
    /// `F`, N, along body z.
    pub thrust: T,
    /// `τ = (τx, τy, τz)`, N·m, body frame.
    pub torque_b: Vector3<T>,
}

/// Eq. (3) from squared rotor speeds `Ωi²` ((rad/s)²), over any scalar:
///
/// `F = k ΣΩi²`, `τx = (k ly) (Ω1²+Ω2²−Ω3²−Ω4²)`,
/// `τy = (k lx) (−Ω1²+Ω2²+Ω3²−Ω4²)`, `τz = b (−Ω1²+Ω2²−Ω3²+Ω4²)`.
#[must_use]
#[inline(always)]
pub fn rotor_wrench<T: Real>(k: T, k_ly: T, k_lx: T, b: T, s: &Vector4<T>) -> Wrench<T> {
    let (s1, s2, s3, s4) = (s[0], s[1], s[2], s[3]);
    Wrench {
        thrust: k * (s1 + s2 + s3 + s4),
        torque_b: Vector3::new(
            k_ly * (s1 + s2 - s3 - s4),
            k_lx * (-s1 + s2 + s3 - s4),
            b * (-s1 + s2 - s3 + s4),
        ),
    }
}

/// Where the rotors are and how hard they push: quad-X with rotor 1 at
/// `(+lx, +ly)`, 2 at `(−lx, +ly)`, 3 at `(−lx, −ly)`, 4 at `(+lx, −ly)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorGeometry {
    lx: f64,
    ly: f64,
    k: f64,
    b: f64,
}

impl RotorGeometry {
    /// Rotor coordinates `lx, ly` (m), thrust coefficient `k` [N/(rad/s)²]
    /// (`T = k Ω²`) and drag-torque coefficient `b` [N·m/(rad/s)²]
    /// (`Q = b Ω²`).
    ///
    /// # Errors
    /// `arm` when `lx` or `ly` is not finite and positive,
    /// `thrust_coefficient` or `drag_coefficient` likewise.
    pub fn new(lx: f64, ly: f64, k: f64, b: f64) -> Result<Self, ParamError> {
        positive("arm", lx)?;
        positive("arm", ly)?;
        positive("thrust_coefficient", k)?;
        positive("drag_coefficient", b)?;
        Ok(Self { lx, ly, k, b })
    }

    /// `lx`, m.
    #[must_use]
    pub fn lx(&self) -> f64 {
        self.lx
    }
    /// `ly`, m.
    #[must_use]
    pub fn ly(&self) -> f64 {
        self.ly
    }
    /// `k`, N/(rad/s)².
    #[must_use]
    pub fn thrust_coefficient(&self) -> f64 {
        self.k
    }
    /// `b`, N·m/(rad/s)².
    #[must_use]
    pub fn drag_coefficient(&self) -> f64 {
        self.b
    }

    /// Rotor positions in the body frame, m, rotors 1–4.
    #[must_use]
    pub fn positions_b(&self) -> [Vector3<f64>; 4] {
        let (x, y) = (self.lx, self.ly);
        [
            Vector3::new(x, y, 0.0),
            Vector3::new(-x, y, 0.0),
            Vector3::new(-x, -y, 0.0),
            Vector3::new(x, -y, 0.0),
        ]
    }

    /// Spin direction of each rotor about `+z_B`: `+1` counter-clockwise seen
    /// from above (rotors 1, 3), `−1` clockwise (rotors 2, 4).
    pub const SPIN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

    /// Eq. (3) from squared rotor speeds `Ωi²` [(rad/s)²]:
    ///
    /// `F = k ΣΩi²`, `τx = k ly (Ω1²+Ω2²−Ω3²−Ω4²)`,
    /// `τy = k lx (−Ω1²+Ω2²+Ω3²−Ω4²)`, `τz = b (−Ω1²+Ω2²−Ω3²+Ω4²)`.
    #[must_use]
    #[inline]
    pub fn wrench_from_squares(&self, s: &Vector4<f64>) -> Wrench {
        rotor_wrench(self.k, self.k * self.ly, self.k * self.lx, self.b, s)
    }

    /// Eq. (3) from rotor speeds `Ωi` [rad/s]. A rotor pushes along `+z_B`
    /// whichever way it is driven (`T = k Ω²`, as the paper writes it).
    #[must_use]
    #[inline]
    pub fn wrench(&self, speeds: &Vector4<f64>) -> Wrench {
        self.wrench_from_squares(&speeds.component_mul(speeds))
    }

    /// The inverse of eq. (3): squared rotor speeds that produce `wrench`
    /// exactly, unclamped (some may be negative). With `A = F/k`,
    /// `B = τx/(k ly)`, `C = τy/(k lx)`, `D = τz/b`:
    /// `Ω1² = (A+B−C−D)/4`, `Ω2² = (A+B+C+D)/4`, `Ω3² = (A−B+C−D)/4`,
    /// `Ω4² = (A−B−C+D)/4`.
    #[must_use]
    #[inline]
    pub fn squares_for(&self, wrench: &Wrench) -> Vector4<f64> {
        rotor_squares(
            1.0 / self.k,
            1.0 / (self.k * self.ly),
            1.0 / (self.k * self.lx),
            1.0 / self.b,
            wrench,
        )
    }
}

/// The inverse of eq. (3) over any scalar (see [`RotorGeometry::squares_for`]),
/// from the reciprocals `1/k`, `1/(k ly)`, `1/(k lx)`, `1/b`.
#[must_use]
#[inline(always)]
pub fn rotor_squares<T: Real>(
    inverse_k: T,
    inverse_k_ly: T,
    inverse_k_lx: T,
    inverse_b: T,
    wrench: &Wrench<T>,
) -> Vector4<T> {
    let a = wrench.thrust * inverse_k;
    let bb = wrench.torque_b.x * inverse_k_ly;
    let c = wrench.torque_b.y * inverse_k_lx;
    let d = wrench.torque_b.z * inverse_b;
    Vector4::new(
        a + bb - c - d,
        a + bb + c + d,
        a - bb + c - d,
        a - bb - c + d,
    ) * T::splat(0.25)
}
