//! The error-state EKF: its state, covariance and output.

use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3, Vector4};

use super::EstimatorConfig;
use crate::dynamics::State;

/// Number of error states: `δr, δv, δθ, δb_a, δb_g`, three each.
pub const ERROR_STATES: usize = 15;

/// Index of each error-state block.
pub(crate) const P: usize = 0;
pub(crate) const V: usize = 3;
pub(crate) const TH: usize = 6;
pub(crate) const BA: usize = 9;
pub(crate) const BG: usize = 12;

/// A 15 × 15 covariance.
pub(crate) type Cov = SMatrix<f64, ERROR_STATES, ERROR_STATES>;
/// A 15-vector (error state, measurement row).
pub(crate) type Vec15 = SVector<f64, ERROR_STATES>;

/// The IMU's noise as the filter models it: the same datasheet figures as
/// the sensors ([`crate::sensors::GyroParams`], [`crate::sensors::AccelerometerParams`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuNoiseModel {
    /// `N_g`, (rad/s)/√Hz.
    pub gyro_noise_density: f64,
    /// `K_g`, rad/s²/√Hz.
    pub gyro_bias_random_walk: f64,
    /// `N_a`, (m/s²)/√Hz.
    pub accelerometer_noise_density: f64,
    /// `K_a`, m/s³/√Hz.
    pub accelerometer_bias_random_walk: f64,
}

/// The error-state EKF (see the [module docs](super)).
///
/// Nominal state: `r̂, v̂` (inertial), `q̂` (body → inertial), `b̂_a, b̂_g`
/// (body). Error state `δx = (δr, δv, δθ, δb_a, δb_g)` with the attitude
/// error local: `q = q̂ ⊗ exp(δθ/2)`, i.e. `R = R̂ (I + [δθ]×)`.
#[derive(Debug, Clone)]
pub struct Ekf {
    pub(crate) position_i: Vector3<f64>,
    pub(crate) velocity_i: Vector3<f64>,
    pub(crate) attitude_ib: UnitQuaternion<f64>,
    pub(crate) accelerometer_bias_b: Vector3<f64>,
    pub(crate) gyro_bias_b: Vector3<f64>,
    /// `ω_m − b̂_g` of the last IMU sample, rad/s.
    pub(crate) rates_b: Vector3<f64>,
    pub(crate) covariance: Cov,
    pub(crate) noise: ImuNoiseModel,
    pub(crate) gravity: f64,
}

impl Ekf {
    /// A filter at `initial` (position, velocity, attitude, rates), zero bias
    /// estimates, covariance diagonal from `config`, gravity `g` [m/s²].
    #[must_use]
    pub fn new(
        initial: &State,
        config: &EstimatorConfig,
        noise: ImuNoiseModel,
        gravity: f64,
    ) -> Self {
        let mut diag = Vec15::zeros();
        let groups = [
            (P, config.initial_position_std),
            (V, config.initial_velocity_std),
            (TH, config.initial_attitude_std),
            (BA, config.initial_accelerometer_bias_std),
            (BG, config.initial_gyro_bias_std),
        ];
        for (at, std) in groups {
            for i in 0..3 {
                diag[at + i] = std * std;
            }
        }
        Self {
            position_i: initial.position_i,
            velocity_i: initial.velocity_i,
            attitude_ib: initial.attitude_ib,
            accelerometer_bias_b: Vector3::zeros(),
            gyro_bias_b: Vector3::zeros(),
            rates_b: initial.rates_b,
            covariance: Cov::from_diagonal(&diag),
            noise,
            gravity,
        }
    }

    /// The estimate as a [`State`]; the rotor speeds are passed through
    /// (the ESCs report them).
    #[must_use]
    pub fn state(&self, rotor_speeds: Vector4<f64>) -> State {
        State {
            position_i: self.position_i,
            velocity_i: self.velocity_i,
            attitude_ib: self.attitude_ib,
            rates_b: self.rates_b,
            rotor_speeds,
        }
    }

    /// `r̂`, m.
    #[must_use]
    pub fn position_i(&self) -> &Vector3<f64> {
        &self.position_i
    }

    /// `b̂_g`, rad/s, body.
    #[must_use]
    pub fn gyro_bias_b(&self) -> &Vector3<f64> {
        &self.gyro_bias_b
    }

    /// `b̂_a`, m/s², body.
    #[must_use]
    pub fn accelerometer_bias_b(&self) -> &Vector3<f64> {
        &self.accelerometer_bias_b
    }

    /// The error-state covariance, in the order `δr, δv, δθ, δb_a, δb_g`.
    #[must_use]
    pub fn covariance(&self) -> &SMatrix<f64, ERROR_STATES, ERROR_STATES> {
        &self.covariance
    }

    /// Adds an error-state correction to the nominal state: `r̂ += δr`,
    /// `v̂ += δv`, `q̂ ← q̂ ⊗ exp(δθ/2)`, `b̂ += δb`.
    pub(crate) fn inject(&mut self, dx: &Vec15) {
        self.position_i += dx.fixed_rows::<3>(P);
        self.velocity_i += dx.fixed_rows::<3>(V);
        let dtheta: Vector3<f64> = dx.fixed_rows::<3>(TH).into();
        self.attitude_ib = UnitQuaternion::new_normalize(
            (self.attitude_ib * UnitQuaternion::from_scaled_axis(dtheta)).into_inner(),
        );
        self.accelerometer_bias_b += dx.fixed_rows::<3>(BA);
        self.gyro_bias_b += dx.fixed_rows::<3>(BG);
    }
}
