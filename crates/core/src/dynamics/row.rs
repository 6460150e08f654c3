//! The state as a row of numbers: the one layout of a state row, read and
//! written here for every front end (`log.csv`'s first columns, the batch's
//! [`state_rows`](crate::batch::Batch::state_rows), the Python arrays).
//!
//! ```
//! use quatcopter_core::dynamics::State;
//! use nalgebra::Vector3;
//!
//! let s = State::at_rest(Vector3::new(1.0, 2.0, 3.0), 700.0);
//! let row = s.to_row();
//! assert_eq!(State::COLUMNS[2], "z");
//! assert_eq!(row[2], 3.0);
//! assert_eq!(State::from_row(&row), Ok(s));
//! let mut zero = row;
//! zero[6..10].fill(0.0);
//! assert!(State::from_row(&zero).unwrap_err().to_string().contains("not a rotation"));
//! ```

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

use super::State;

/// Numbers in a state row ([`State::COLUMNS`]).
pub const STATE_ROW: usize = 17;

/// Quaternions of a smaller norm are refused as no rotation at all (the
/// direction of a smaller one is mostly rounding).
const MIN_QUATERNION_NORM: f64 = 1e-9;

/// `a` followed by `b`, at compile time: column lists built from the lists
/// they extend (`N` must be `A + B`; another `N` does not compile).
///
/// ```
/// use quatcopter_core::dynamics::join_columns;
/// const T: [&str; 3] = join_columns(["t"], ["x", "y"]);
/// assert_eq!(T, ["t", "x", "y"]);
/// ```
#[must_use]
pub const fn join_columns<const A: usize, const B: usize, const N: usize>(
    a: [&'static str; A],
    b: [&'static str; B],
) -> [&'static str; N] {
    assert!(A + B == N, "the joined list holds A + B columns");
    let mut out = [""; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < B {
        out[A + j] = b[j];
        j += 1;
    }
    out
}

/// Why a row of numbers is not a state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RowError {
    /// A value is NaN or infinite.
    #[error("{column} = {value}: every value of a state row must be finite")]
    NonFinite {
        /// Its column ([`State::COLUMNS`]).
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// The attitude has no direction.
    #[error(
        "the attitude (qw, qx, qy, qz) = ({}, {}, {}, {}) is not a rotation (norm 0)",
        q[0], q[1], q[2], q[3]
    )]
    NotARotation {
        /// `(qw, qx, qy, qz)` as given.
        q: [f64; 4],
    },
    /// A rotor speed is negative (speeds are magnitudes).
    #[error("rotor speed {column} = {value} must be >= 0 rad/s")]
    NegativeRotorSpeed {
        /// Its column (`omega1` .. `omega4`).
        column: &'static str,
        /// The value, rad/s.
        value: f64,
    },
}

impl State {
    /// The columns of a state row, in order: position `r` (`x, y, z`, m,
    /// inertial), velocity `v` (`vx, vy, vz`, m/s, inertial), attitude `q`
    /// (`qw, qx, qy, qz`, body to inertial), body rates `ω` (`wx, wy, wz`,
    /// rad/s), rotor speeds `Ω1..Ω4` (`omega1` .. `omega4`, rad/s). These
    /// are `log.csv`'s names (`docs/files.md`).
    pub const COLUMNS: [&'static str; STATE_ROW] = [
        "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "wx", "wy", "wz", "omega1",
        "omega2", "omega3", "omega4",
    ];

    /// `t` (s) and then [`State::COLUMNS`]: a state at its time, as the
    /// batch's rows and `log.csv` begin.
    pub const TIMED_COLUMNS: [&'static str; STATE_ROW + 1] = join_columns(["t"], Self::COLUMNS);

    /// How many of [`State::COLUMNS`] are the rigid body's (position,
    /// velocity, attitude, rates: all but the rotor speeds), what an
    /// estimate of the state holds.
    pub const BODY_COLUMNS: usize = 13;

    /// The state as a row of [`State::COLUMNS`].
    #[must_use]
    pub fn to_row(&self) -> [f64; STATE_ROW] {
        let q = self.attitude_ib.quaternion();
        let (r, v, w, o) = (
            &self.position_i,
            &self.velocity_i,
            &self.rates_b,
            &self.rotor_speeds,
        );
        [
            r.x, r.y, r.z, v.x, v.y, v.z, q.w, q.i, q.j, q.k, w.x, w.y, w.z, o[0], o[1], o[2], o[3],
        ]
    }

    /// A row of [`State::COLUMNS`] as a state, its quaternion normalised.
    ///
    /// # Errors
    /// [`RowError`] naming the column: a value that is not finite, an
    /// attitude of norm 0, a negative rotor speed.
    pub fn from_row(row: &[f64; STATE_ROW]) -> Result<Self, RowError> {
        if let Some((c, &value)) = row.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RowError::NonFinite {
                column: Self::COLUMNS[c],
                value,
            });
        }
        let q = Quaternion::new(row[6], row[7], row[8], row[9]);
        if q.norm() < MIN_QUATERNION_NORM {
            return Err(RowError::NotARotation {
                q: [row[6], row[7], row[8], row[9]],
            });
        }
        if let Some(c) = (13..STATE_ROW).find(|&c| row[c] < 0.0) {
            return Err(RowError::NegativeRotorSpeed {
                column: Self::COLUMNS[c],
                value: row[c],
            });
        }
        Ok(Self {
            position_i: Vector3::new(row[0], row[1], row[2]),
            velocity_i: Vector3::new(row[3], row[4], row[5]),
            attitude_ib: UnitQuaternion::from_quaternion(q),
            rates_b: Vector3::new(row[10], row[11], row[12]),
            rotor_speeds: Vector4::new(row[13], row[14], row[15], row[16]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_reads_back_bit_for_bit_and_bad_rows_name_their_column() {
        let s = State {
            position_i: Vector3::new(0.1, -2.0, 3.5),
            velocity_i: Vector3::new(1e-3, 2.0, -0.25),
            attitude_ib: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
            rates_b: Vector3::new(0.5, -0.6, 0.7),
            rotor_speeds: Vector4::new(600.0, 610.0, 620.0, 630.0),
        };
        let row = s.to_row();
        let back = State::from_row(&row).unwrap();
        assert_eq!(back.to_row().map(f64::to_bits), row.map(f64::to_bits));
        let mut bad = row;
        bad[4] = f64::NAN;
        assert!(matches!(
            State::from_row(&bad),
            Err(RowError::NonFinite { column: "vy", .. })
        ));
        let mut bad = row;
        bad[15] = -1.0;
        assert_eq!(
            State::from_row(&bad).unwrap_err().to_string(),
            "rotor speed omega3 = -1 must be >= 0 rad/s"
        );
        // Any other norm is normalised.
        let mut long = row;
        long[6..10].iter_mut().for_each(|q| *q *= 3.0);
        let q = State::from_row(&long).unwrap().attitude_ib;
        assert!((q.angle_to(&s.attitude_ib)).abs() < 1e-15);
        assert_eq!(State::TIMED_COLUMNS[0], "t");
        assert_eq!(&State::TIMED_COLUMNS[1..], &State::COLUMNS);
        assert_eq!(State::COLUMNS[State::BODY_COLUMNS], "omega1");
    }
}
