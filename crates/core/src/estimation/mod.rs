//! State estimation: from the virtual sensors back to a [`crate::dynamics::State`]
//! the controller can fly on.
//!
//! [`Ekf`] is a 15-state error-state extended Kalman filter (the "indirect"
//! INS/GNSS filter of Solà, *Quaternion kinematics for the error-state Kalman
//! filter*, 2017, sec. 5–7; the structure of PX4's EKF2). Its nominal state is
//! position, velocity, attitude and the two IMU biases; the IMU drives the
//! prediction, the aiding sensors correct it:
//!
//! - **predict** at each IMU sample ([`Ekf::predict`], `predict.rs`):
//!   strapdown integration of `ω_m − b̂_g` and `R̂ (f_m − b̂_a) + g_i`; the
//!   covariance through the linearised error dynamics, as PX4's EKF2 does
//!   it at a filter rate below the IMU rate: from the samples' sums (delta
//!   velocity, attitude change) every few samples and before each fusion
//!   ([`Ekf::with_covariance_every`]; the simulation's sensing predicts it
//!   every [`COVARIANCE_PERIOD`] s);
//! - **correct** ([`Ekf::fuse_position`], [`Ekf::fuse_altitude`],
//!   [`Ekf::fuse_heading`], `update.rs`): sequential scalar updates,
//!   the position fix against the estimate of the instant it was measured
//!   (latency).
//!
//! Tilt needs no "the accelerometer points at gravity" assumption (which a
//! multirotor's accelerometer breaks: without drag it reads the thrust along
//! body z, whatever the tilt); it is observed through the position fixes,
//! as in every INS/GNSS filter.
//!
//! Tuning: the filter's noise model *is* the sensors' datasheet figures
//! (`[sensors]`), so nothing is hand-tuned there; `[estimator]` sets only
//! the initial uncertainty ([`EstimatorConfig`]).

mod config;
mod covariance;
mod ekf;
mod predict;
mod update;

pub use config::EstimatorConfig;

/// How often the simulation's filter predicts its covariance, s: PX4
/// EKF2's default filter period (`EKF2_PREDICT_US` = 10 000 µs). With IMU
/// samples further apart, at each sample.
pub const COVARIANCE_PERIOD: f64 = 0.01;
pub use ekf::{ERROR_STATES, Ekf, ImuNoiseModel};
