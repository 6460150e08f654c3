//! # quatcopter-core
//!
//! The simulation core of quatcopter: a quadcopter with unit-quaternion
//! attitude and voltage-driven DC motors, flown by the feedback-linearization
//! cascade of the paper *Simulation of Quadcopter's Complex Spatial Motion in
//! Virtual Environment Systems* (its eqs. 1–13, with the misprints corrected
//! as `docs/conventions.md` lists them).
//!
//! This crate does no I/O: no files, no printing, no global random numbers.
//! Everything is a pure function or a small value type:
//!
//! | module | what it holds |
//! |---|---|
//! | [`math`] | quaternion conventions, the paper's log map (eq. 1), ZYX Euler angles (eq. 7) |
//! | [`vehicle`] | validated vehicle and motor parameters, rotor geometry (eq. 3) |
//! | [`dynamics`] | typed state, the plant derivative (eqs. 4–6), the RK4 integrator |
//! | [`control`] | one pure law per block of the paper's Fig. 2 and the cascade assembled from them |
//! | [`trajectory`] | references: hover, circle, loop, waypoints |
//! | [`sensors`] | virtual sensors: IMU, position, barometer, magnetometer |
//! | [`estimation`] | the error-state EKF that turns them back into a state |
//! | [`scheme`] | block-diagram schemes: typed blocks and wires, evaluated in an order computed once |
//! | [`sim`] | the fixed-step simulation loop, its samples and its summary |
//! | [`batch`] | many vehicles stepped together: structure of arrays, SIMD lanes, threads |
//!
//! Conventions (SI units, z-up inertial frame, Hamilton quaternions rotating
//! body vectors into the inertial frame) are written once, in [`math`].

pub mod batch;
pub mod control;
pub mod dynamics;
pub mod environment;
pub mod estimation;
pub mod math;
pub mod params;
pub mod scheme;
pub mod sensors;
pub mod sim;
pub mod time;
pub mod trajectory;
pub mod vehicle;

pub use nalgebra;
