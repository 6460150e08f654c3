//! Shared fixtures for the core's tests.
#![allow(dead_code)]

use nalgebra::Vector3;
use quatcopter_core::environment::Environment;
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

/// The PX4 SIH generic quad-X (1 kg), as the shipped scenarios use it.
pub fn vehicle() -> Vehicle {
    Vehicle::new(
        1.0,
        Vector3::new(0.025, 0.025, 0.030),
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).unwrap(),
        Motor::from_time_constant(1000.0, 0.05).unwrap(),
    )
    .unwrap()
}

/// An asymmetric body for tumbling tests.
pub fn asymmetric_vehicle() -> Vehicle {
    Vehicle::new(
        1.3,
        Vector3::new(0.011, 0.017, 0.024),
        RotorGeometry::new(0.17, 0.12, 5.0e-6, 1.0e-7).unwrap(),
        Motor::from_time_constant(1000.0, 0.05).unwrap(),
    )
    .unwrap()
}

pub fn earth() -> Environment {
    Environment::default()
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}
