//! Port types and the flat signal buffer they live in.
//!
//! Every signal of a scheme is a run of `f64` in one buffer, allocated when
//! the scheme is built: a scalar takes one slot, a 3-vector three
//! (`x, y, z`), a 4-vector four (`1..4`), a quaternion four (`w, x, y, z`,
//! Hamilton, unit norm, rotating body vectors into the inertial frame as in
//! [`crate::math`]).

use core::fmt;

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

/// The type of a port.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PortType {
    /// One number.
    Scalar,
    /// `(x, y, z)`.
    Vector3,
    /// `(1, 2, 3, 4)`: one value per rotor.
    Vector4,
    /// `(w, x, y, z)`, a unit quaternion.
    Quaternion,
}

impl PortType {
    /// Slots in the signal buffer.
    #[must_use]
    pub fn width(self) -> usize {
        match self {
            Self::Scalar => 1,
            Self::Vector3 => 3,
            Self::Vector4 | Self::Quaternion => 4,
        }
    }

    /// The suffixes of the components in log columns: none for a scalar,
    /// `.x .y .z`, `.1 .. .4`, `.w .x .y .z`.
    #[must_use]
    pub fn components(self) -> &'static [&'static str] {
        match self {
            Self::Scalar => &[""],
            Self::Vector3 => &[".x", ".y", ".z"],
            Self::Vector4 => &[".1", ".2", ".3", ".4"],
            Self::Quaternion => &[".w", ".x", ".y", ".z"],
        }
    }

    /// Whether arithmetic blocks (gain, sum, saturation, ...) take it:
    /// every type but the quaternion.
    #[must_use]
    pub fn is_numeric(self) -> bool {
        self != Self::Quaternion
    }

    /// The name used in files and messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Scalar => "scalar",
            Self::Vector3 => "vector3",
            Self::Vector4 => "vector4",
            Self::Quaternion => "quaternion",
        }
    }
}

impl fmt::Display for PortType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A typed value (a constant, an initial condition): the type and up to
/// four components in buffer order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    /// Its type.
    pub ty: PortType,
    /// Components; only the first `ty.width()` are meaningful.
    pub data: [f64; 4],
}

impl Value {
    /// A scalar.
    #[must_use]
    pub fn scalar(v: f64) -> Self {
        Self {
            ty: PortType::Scalar,
            data: [v, 0.0, 0.0, 0.0],
        }
    }

    /// The components in use.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.data[..self.ty.width()]
    }
}

/// Reads a scalar at `at`.
#[inline]
pub(crate) fn get1(s: &[f64], at: usize) -> f64 {
    s[at]
}

/// Reads a 3-vector at `at`.
#[inline]
pub(crate) fn get3(s: &[f64], at: usize) -> Vector3<f64> {
    Vector3::new(s[at], s[at + 1], s[at + 2])
}

/// Reads a 4-vector at `at`.
#[inline]
pub(crate) fn get4(s: &[f64], at: usize) -> Vector4<f64> {
    Vector4::new(s[at], s[at + 1], s[at + 2], s[at + 3])
}

/// Reads a quaternion `(w, x, y, z)` at `at` (stored unit, so unchecked).
#[inline]
pub(crate) fn getq(s: &[f64], at: usize) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(s[at], s[at + 1], s[at + 2], s[at + 3]))
}

/// Writes a 3-vector at `at`.
#[inline]
pub(crate) fn put3(s: &mut [f64], at: usize, v: &Vector3<f64>) {
    s[at..at + 3].copy_from_slice(v.as_slice());
}

/// Writes a 4-vector at `at`.
#[inline]
pub(crate) fn put4(s: &mut [f64], at: usize, v: &Vector4<f64>) {
    s[at..at + 4].copy_from_slice(v.as_slice());
}

/// Writes a quaternion as `(w, x, y, z)` at `at`.
#[inline]
pub(crate) fn putq(s: &mut [f64], at: usize, q: &UnitQuaternion<f64>) {
    let q = q.quaternion();
    s[at..at + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
}
