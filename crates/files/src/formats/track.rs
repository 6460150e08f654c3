//! The mapping from a run's log to the values the formats write: one
//! vehicle's columns of `log.csv` found by name ([`TrackColumns`]), and one
//! row read as typed values in quatcopter's frames ([`TrackRow`]), with the
//! ideal IMU reading derived from it ([`IdealImu`]).
//!
//! A run today has one vehicle, `vehicle`, whose columns are log.csv's. The
//! formats take a list of tracks (one namespace each: a ULog `multi_id`, an
//! MCAP topic prefix and frame), so a fleet's log maps in without changing
//! them.

use quatcopter_core::dynamics::{Exogenous, Plant, State};
use quatcopter_core::environment::{Disturbance, Loads};
use quatcopter_core::nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use quatcopter_core::sensors::specific_force_b;
use quatcopter_scenario::Scenario;

/// The battery columns a battery model adds to the log: voltage (V), state
/// of charge (0 to 1) and current (A).
pub const BATTERY_COLUMNS: [&str; 3] = ["battery_v", "battery_soc", "battery_current"];

/// A column the formats need is not in the log.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the log has no column `{0}`")]
pub struct MissingColumn(pub String);

/// Where one vehicle's values are in a row of the log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrackColumns {
    time: usize,
    position: [usize; 3],
    velocity: [usize; 3],
    attitude: [usize; 4],
    rates: [usize; 3],
    rotor_speeds: [usize; 4],
    voltages: [usize; 4],
    position_d: [usize; 3],
    yaw_d: usize,
    velocity_d: [usize; 3],
    acceleration_d: [usize; 3],
    thrust_d: usize,
    attitude_d: [usize; 4],
    rates_d: [usize; 3],
    wind: Option<[usize; 3]>,
    estimate: Option<EstimateColumns>,
    battery: Option<[usize; 3]>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct EstimateColumns {
    position: [usize; 3],
    velocity: [usize; 3],
    attitude: [usize; 4],
    rates: [usize; 3],
}

impl TrackColumns {
    /// Finds the columns in `names` (log.csv's header).
    ///
    /// # Errors
    /// A column of the fixed log (`docs/files.md`) is missing.
    pub fn find(names: &[String]) -> Result<Self, MissingColumn> {
        let at = |n: &str| {
            names
                .iter()
                .position(|c| c == n)
                .ok_or_else(|| MissingColumn(n.to_owned()))
        };
        let three = |a: &str, b: &str, c: &str| -> Result<[usize; 3], MissingColumn> {
            Ok([at(a)?, at(b)?, at(c)?])
        };
        let four = |a: &str, b: &str, c: &str, d: &str| -> Result<[usize; 4], MissingColumn> {
            Ok([at(a)?, at(b)?, at(c)?, at(d)?])
        };
        let optional = |cols: [&str; 3]| three(cols[0], cols[1], cols[2]).ok();
        let estimate = match at("x_est") {
            Ok(_) => Some(EstimateColumns {
                position: three("x_est", "y_est", "z_est")?,
                velocity: three("vx_est", "vy_est", "vz_est")?,
                attitude: four("qw_est", "qx_est", "qy_est", "qz_est")?,
                rates: three("wx_est", "wy_est", "wz_est")?,
            }),
            Err(_) => None,
        };
        Ok(Self {
            time: at("t")?,
            position: three("x", "y", "z")?,
            velocity: three("vx", "vy", "vz")?,
            attitude: four("qw", "qx", "qy", "qz")?,
            rates: three("wx", "wy", "wz")?,
            rotor_speeds: four("omega1", "omega2", "omega3", "omega4")?,
            voltages: four("u1", "u2", "u3", "u4")?,
            position_d: three("x_d", "y_d", "z_d")?,
            yaw_d: at("yaw_d")?,
            velocity_d: three("vx_d", "vy_d", "vz_d")?,
            acceleration_d: three("ax_d", "ay_d", "az_d")?,
            thrust_d: at("thrust_d")?,
            attitude_d: four("qw_d", "qx_d", "qy_d", "qz_d")?,
            rates_d: three("wx_d", "wy_d", "wz_d")?,
            wind: optional(["wind_x", "wind_y", "wind_z"]),
            estimate,
            battery: optional(BATTERY_COLUMNS),
        })
    }

    /// Whether the log has the estimated state (the scenario flies sensors).
    #[must_use]
    pub fn has_estimate(&self) -> bool {
        self.estimate.is_some()
    }

    /// Whether the log has the battery columns ([`BATTERY_COLUMNS`]).
    #[must_use]
    pub fn has_battery(&self) -> bool {
        self.battery.is_some()
    }

    /// Row `row` of the log as typed values.
    #[must_use]
    pub fn read(&self, row: &[f64]) -> TrackRow {
        let v3 = |c: [usize; 3]| Vector3::new(row[c[0]], row[c[1]], row[c[2]]);
        let v4 = |c: [usize; 4]| Vector4::new(row[c[0]], row[c[1]], row[c[2]], row[c[3]]);
        // The log's quaternions are unit ones, written to round trip: kept
        // bit for bit.
        let q = |c: [usize; 4]| {
            UnitQuaternion::new_unchecked(Quaternion::new(
                row[c[0]], row[c[1]], row[c[2]], row[c[3]],
            ))
        };
        let state = |p, v, a, w| State {
            position_i: v3(p),
            velocity_i: v3(v),
            attitude_ib: q(a),
            rates_b: v3(w),
            rotor_speeds: v4(self.rotor_speeds),
        };
        let position_d = v3(self.position_d);
        TrackRow {
            time: row[self.time],
            state: state(self.position, self.velocity, self.attitude, self.rates),
            voltages: v4(self.voltages),
            position_d: (!position_d.iter().any(|x| x.is_nan())).then_some(position_d),
            yaw_d: row[self.yaw_d],
            velocity_d: v3(self.velocity_d),
            acceleration_d: v3(self.acceleration_d),
            thrust_d: row[self.thrust_d],
            attitude_d: q(self.attitude_d),
            rates_d: v3(self.rates_d),
            wind_i: self.wind.map(v3),
            estimate: self
                .estimate
                .as_ref()
                .map(|e| state(e.position, e.velocity, e.attitude, e.rates)),
            battery: self.battery.map(|b| Battery {
                voltage: row[b[0]],
                state_of_charge: row[b[1]],
                current: row[b[2]],
            }),
        }
    }
}

/// A battery's logged values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    /// V.
    pub voltage: f64,
    /// 0 (empty) to 1 (full).
    pub state_of_charge: f64,
    /// A, drawn.
    pub current: f64,
}

/// One vehicle at one log row, in quatcopter's frames (ENU, FLU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackRow {
    /// s.
    pub time: f64,
    /// The true state.
    pub state: State,
    /// `U1..U4`, normalised, held over the step.
    pub voltages: Vector4<f64>,
    /// `r_d`, m (`None` while an attitude schedule flies).
    pub position_d: Option<Vector3<f64>>,
    /// `ψ_d`, rad (NaN when none).
    pub yaw_d: f64,
    /// `ṙ_d`, m/s (NaN when none).
    pub velocity_d: Vector3<f64>,
    /// The commanded acceleration, m/s².
    pub acceleration_d: Vector3<f64>,
    /// The commanded thrust `F`, N.
    pub thrust_d: f64,
    /// `q_d`.
    pub attitude_d: UnitQuaternion<f64>,
    /// `ω_d`, rad/s, body.
    pub rates_d: Vector3<f64>,
    /// Wind at the vehicle, m/s, inertial (when the run has wind).
    pub wind_i: Option<Vector3<f64>>,
    /// The estimated state the controller read (when sensors fly).
    pub estimate: Option<State>,
    /// The battery (when the log has its columns).
    pub battery: Option<Battery>,
}

impl TrackRow {
    /// The state the controller read: the estimate when sensors fly, else
    /// the true state.
    #[must_use]
    pub fn sensed(&self) -> &State {
        self.estimate.as_ref().unwrap_or(&self.state)
    }

    /// Microseconds since the start, rounded: ULog's and MCAP's clocks.
    #[must_use]
    pub fn micros(&self) -> u64 {
        micros(self.time)
    }
}

/// `t` s as whole microseconds (rounded; 0 for a negative or NaN time).
#[must_use]
pub fn micros(t: f64) -> u64 {
    (t * 1e6).round().max(0.0) as u64
}

/// What an ideal inertial measurement unit reads at a logged state: the
/// true body rates, and the specific force `f_b = Rᵀ (a_i − g_i)`
/// ([`specific_force_b`]) with `a_i` the plant's acceleration at that state
/// ([`Plant::derivative`] with the logged wind and the scenario's
/// disturbances at that time): what the simulator's accelerometer measures
/// before its noise and bias (`sensors::Accelerometer`).
pub struct IdealImu {
    plant: Plant,
    gravity: f64,
    disturbances: Vec<Disturbance>,
    dt: f64,
}

/// One ideal IMU reading, body frame (FLU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuReading {
    /// The true acceleration of the centre of mass, m/s², inertial.
    pub acceleration_i: Vector3<f64>,
    /// The specific force, m/s², body.
    pub specific_force_b: Vector3<f64>,
    /// The body rates, rad/s.
    pub rates_b: Vector3<f64>,
    /// The angular acceleration `ω̇`, rad/s², body.
    pub angular_acceleration_b: Vector3<f64>,
}

impl IdealImu {
    /// The IMU of `scenario`'s vehicle in its world.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let sim = scenario.simulation();
        Self {
            plant: Plant::new(sim.vehicle(), sim.environment()),
            gravity: sim.environment().gravity(),
            disturbances: sim.environment().disturbances().to_vec(),
            dt: sim.clock().dt(),
        }
    }

    /// The reading at `row`'s true state.
    #[must_use]
    pub fn read(&self, row: &TrackRow) -> ImuReading {
        let exogenous = Exogenous {
            wind_i: row.wind_i.unwrap_or_else(Vector3::zeros),
            loads: Loads::at(&self.disturbances, row.time, self.dt),
        };
        let s = &row.state;
        let d = self
            .plant
            .derivative(s, &row.voltages, Some((&exogenous, true)));
        ImuReading {
            acceleration_i: d.acceleration_i,
            specific_force_b: specific_force_b(&s.attitude_ib, &d.acceleration_i, self.gravity),
            rates_b: s.rates_b,
            angular_acceleration_b: d.angular_acceleration_b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hover() -> Scenario {
        let text = crate::builtin::get("hover").unwrap();
        quatcopter_scenario::parse(text, "hover").unwrap()
    }

    #[test]
    fn the_fixed_columns_are_found_and_a_missing_one_named() {
        let names = crate::log::columns(hover().simulation());
        let c = TrackColumns::find(&names).unwrap();
        assert!(!c.has_estimate() && !c.has_battery());
        let mut short = names.clone();
        short.retain(|n| n != "qz");
        assert_eq!(
            TrackColumns::find(&short).unwrap_err().to_string(),
            "the log has no column `qz`"
        );
    }

    #[test]
    fn at_hover_the_ideal_imu_reads_gravity_up() {
        // The hover built-in starts at its hover rotor speed: thrust = m g,
        // so the plant's acceleration is 0 and the specific force (0, 0, g).
        let s = hover();
        let names = crate::log::columns(s.simulation());
        let cols = TrackColumns::find(&names).unwrap();
        let mut first = None;
        s.simulation()
            .run(s.initial(), &mut |x: &quatcopter_core::sim::Sample<'_>| {
                if first.is_none() {
                    let mut row = Vec::new();
                    crate::log::row(x, &mut row);
                    first = Some(
                        row.into_iter()
                            .map(|v| v.unwrap_or(f64::NAN))
                            .collect::<Vec<_>>(),
                    );
                }
            });
        let row = cols.read(&first.unwrap());
        let imu = IdealImu::new(&s).read(&row);
        let g = s.simulation().environment().gravity();
        assert!(imu.acceleration_i.norm() < 1e-9, "{}", imu.acceleration_i);
        assert!((imu.specific_force_b - Vector3::new(0.0, 0.0, g)).norm() < 1e-9);
    }

    #[test]
    fn micros_round_to_the_nearest() {
        assert_eq!(micros(0.01), 10_000);
        assert_eq!(micros(0.029_999_999_9), 30_000);
        assert_eq!(micros(f64::NAN), 0);
    }
}
