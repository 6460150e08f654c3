//! Where the world is on Earth, as the services read it: the geodetic
//! point of the local origin, and home.
//!
//! **Home** is the world's: where the vehicle was last armed on the ground
//! (at first, its start), `Snapshot::flight.home_i`. **The origin** is, for
//! now, the vehicle's configuration ([`VehicleConfig::origin`](crate::VehicleConfig):
//! the command line's `--home`, PX4 SITL's by default), because the world
//! does not carry a geodetic anchor yet. [`Site::of`] is the one place
//! that says so: when the world engine carries its origin, it reads it
//! from the snapshot there and nothing else changes.

use nalgebra::Vector3;
use quatcopter_core::environment::geodetic::{Geodetic, Origin};

use crate::world::Snapshot;

/// The local origin on Earth, and home.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Site {
    origin: Origin,
    home_i: Vector3<f64>,
}

impl Site {
    /// The site of snapshot `s`; `configured` is the origin the vehicle
    /// was started with (the world has none of its own yet).
    pub(crate) fn of(s: &Snapshot, configured: &Origin) -> Self {
        Self {
            origin: *configured,
            home_i: Vector3::from(s.flight.home_i),
        }
    }

    /// The local origin.
    pub(crate) fn origin(&self) -> &Origin {
        &self.origin
    }

    /// Home, m, local (ENU).
    pub(crate) fn home_i(&self) -> Vector3<f64> {
        self.home_i
    }

    /// Home, geodetic.
    pub(crate) fn home(&self) -> Geodetic {
        self.origin.to_geodetic(&self.home_i)
    }

    /// The altitude above mean sea level of local height `z`, m.
    pub(crate) fn amsl(&self, z: f64) -> f64 {
        self.origin.point().altitude + z
    }

    /// The local height of altitude `amsl` above mean sea level, m.
    pub(crate) fn local_z(&self, amsl: f64) -> f64 {
        amsl - self.origin.point().altitude
    }
}
