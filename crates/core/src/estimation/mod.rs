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
//!   strapdown integration of `ω_m − b̂_g` and `R̂ (f_m − b̂_a) + g_i`, and
//!   the covariance through the linearised error dynamics;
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
pub use ekf::{ERROR_STATES, Ekf, ImuNoiseModel};
