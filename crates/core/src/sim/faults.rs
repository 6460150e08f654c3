//! Scheduled failures: a motor that stops or loses part of its thrust, a
//! battery cell that fails, a sensor that freezes or drops out.
//!
//! Each takes effect at the first physics step that starts at or after its
//! time `at` and, but for a sensor's with a duration, lasts to the end:
//!
//! - **motor stop**: the motor gets no power: its steady speed is 0
//!   whatever its command, and the rotor runs down with its fall time
//!   constant (eq. 6's `t_c`);
//! - **thrust loss** of a fraction `f` (a damaged propeller): the rotor
//!   spins as commanded but gives `(1 − f)` of eq. (3)'s thrust `kΩ²` and of
//!   its drag torque `bΩ²` (and draws that much less shaft power);
//! - **battery cell**: one series cell fails short: the pack's open-circuit
//!   voltage and resistance lose that cell's share (`n → n − 1`);
//! - **sensor freeze**: the sensor keeps reporting its last reading;
//!   **sensor dropout**: it reports nothing (the filter predicts without
//!   its fixes; an IMU that drops out leaves the filter without its
//!   prediction, the estimate held where it was).
//!
//! The cascade is not told (it has no failure detection): it flies on,
//! with what the failure leaves it. `docs/vehicles.md` says what it
//! survives.

use crate::params::{ParamError, positive};
use crate::time::whole_ticks;

/// A sensor that can fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailingSensor {
    /// The gyroscope.
    Gyro,
    /// The accelerometer.
    Accelerometer,
    /// The position fixes (GNSS, motion capture).
    Position,
    /// The barometer.
    Barometer,
    /// The magnetometer.
    Magnetometer,
}

impl FailingSensor {
    /// Every sensor, in the order the scenario names them.
    pub const ALL: [Self; 5] = [
        Self::Gyro,
        Self::Accelerometer,
        Self::Position,
        Self::Barometer,
        Self::Magnetometer,
    ];

    /// Its name in scenarios: `gyro`, `accelerometer`, `position`,
    /// `barometer`, `magnetometer`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Gyro => "gyro",
            Self::Accelerometer => "accelerometer",
            Self::Position => "position",
            Self::Barometer => "barometer",
            Self::Magnetometer => "magnetometer",
        }
    }
}

/// How a sensor fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorFailure {
    /// It keeps reporting its last reading.
    Freeze,
    /// It reports nothing.
    Dropout,
}

/// What fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// Motor `motor` (0-based: rotor `motor + 1`) stops.
    MotorStop {
        /// 0 to 3.
        motor: usize,
    },
    /// Rotor `motor` gives `1 − fraction` of its thrust and drag torque.
    ThrustLoss {
        /// 0 to 3.
        motor: usize,
        /// In `(0, 1]`.
        fraction: f64,
    },
    /// One battery cell fails short.
    BatteryCell,
    /// A sensor fails, for `duration` seconds (`None`: to the end).
    Sensor {
        /// Which.
        sensor: FailingSensor,
        /// How.
        failure: SensorFailure,
        /// s.
        duration: Option<f64>,
    },
}

/// A failure at time `at` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    kind: FaultKind,
    at: f64,
}

impl Fault {
    /// `kind` at `at` (s).
    ///
    /// # Errors
    /// `at` unless finite and ≥ 0; `motor` unless 0 to 3; `fraction` unless
    /// in `(0, 1]`; `duration` unless finite and positive.
    pub fn new(kind: FaultKind, at: f64) -> Result<Self, ParamError> {
        if !(at.is_finite() && at >= 0.0) {
            return Err(ParamError::new(
                "at",
                format!("must be a finite time >= 0 s, got {at}"),
            ));
        }
        match kind {
            FaultKind::MotorStop { motor } | FaultKind::ThrustLoss { motor, .. } if motor > 3 => {
                return Err(ParamError::new(
                    "motor",
                    format!("a quad-X has motors 1 to 4, got {}", motor + 1),
                ));
            }
            FaultKind::ThrustLoss { fraction, .. } if !(fraction > 0.0 && fraction <= 1.0) => {
                return Err(ParamError::new(
                    "fraction",
                    format!("the thrust lost must be in (0, 1], got {fraction}"),
                ));
            }
            FaultKind::Sensor {
                duration: Some(d), ..
            } => {
                positive("duration", d)?;
            }
            _ => {}
        }
        Ok(Self { kind, at })
    }

    /// What fails.
    #[must_use]
    pub fn kind(&self) -> &FaultKind {
        &self.kind
    }

    /// When, s.
    #[must_use]
    pub fn at(&self) -> f64 {
        self.at
    }

    /// The first tick (of steps `dt`) at or after `at`.
    #[must_use]
    pub(crate) fn tick(&self, dt: f64) -> u64 {
        first_tick_at(self.at, dt)
    }

    /// Whether it is in effect at `tick` (of steps `dt`): from its first
    /// tick on, a sensor's for its duration.
    ///
    /// ```
    /// use quatcopter_core::sim::{FailingSensor, Fault, FaultKind, SensorFailure};
    /// let stop = Fault::new(FaultKind::MotorStop { motor: 0 }, 0.5).unwrap();
    /// assert!(!stop.active_at(499, 0.001) && stop.active_at(500, 0.001));
    /// let frozen = FaultKind::Sensor {
    ///     sensor: FailingSensor::Gyro,
    ///     failure: SensorFailure::Freeze,
    ///     duration: Some(0.1),
    /// };
    /// let f = Fault::new(frozen, 0.5).unwrap();
    /// assert!(f.active_at(599, 0.001) && !f.active_at(600, 0.001));
    /// assert_eq!(f.to_string(), "the gyro frozen at t = 0.5 s for 0.1 s");
    /// ```
    #[must_use]
    pub fn active_at(&self, tick: u64, dt: f64) -> bool {
        let ended = match self.kind {
            FaultKind::Sensor {
                duration: Some(d), ..
            } => tick >= first_tick_at(self.at + d, dt),
            _ => false,
        };
        tick >= self.tick(dt) && !ended
    }
}

/// What failed and when, in words (motors numbered 1 to 4, as the scenario
/// numbers them): for front ends that report failures.
impl core::fmt::Display for Fault {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let at = self.at;
        match self.kind {
            FaultKind::MotorStop { motor } => {
                write!(f, "motor {} stopped at t = {at} s", motor + 1)
            }
            FaultKind::ThrustLoss { motor, fraction } => write!(
                f,
                "rotor {} lost {}% of its thrust at t = {at} s",
                motor + 1,
                fraction * 100.0
            ),
            FaultKind::BatteryCell => write!(f, "a battery cell failed at t = {at} s"),
            FaultKind::Sensor {
                sensor,
                failure,
                duration,
            } => {
                let how = match failure {
                    SensorFailure::Freeze => "frozen",
                    SensorFailure::Dropout => "dropped out",
                };
                write!(f, "the {} {how} at t = {at} s", sensor.name())?;
                match duration {
                    Some(d) => write!(f, " for {d} s"),
                    None => Ok(()),
                }
            }
        }
    }
}

/// The first tick `k` with `k dt ≥ t` (a time on a tick, to rounding, is
/// that tick).
fn first_tick_at(t: f64, dt: f64) -> u64 {
    whole_ticks(t / dt).unwrap_or_else(|| (t / dt).ceil() as u64)
}

/// A sensor's outage in ticks: from `start` to `end` (exclusive; `None`:
/// to the end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Outage {
    pub sensor: FailingSensor,
    pub failure: SensorFailure,
    pub start: u64,
    pub end: Option<u64>,
}

impl Outage {
    /// The outages of `faults` on steps of `dt`.
    pub(crate) fn of(faults: &[Fault], dt: f64) -> Vec<Self> {
        faults
            .iter()
            .filter_map(|f| match f.kind {
                FaultKind::Sensor {
                    sensor,
                    failure,
                    duration,
                } => Some(Self {
                    sensor,
                    failure,
                    start: f.tick(dt),
                    end: duration.map(|d| first_tick_at(f.at + d, dt)),
                }),
                _ => None,
            })
            .collect()
    }

    /// How `sensor` has failed at `tick`, if it has (a dropout wins over a
    /// freeze).
    pub(crate) fn at(outages: &[Self], sensor: FailingSensor, tick: u64) -> Option<SensorFailure> {
        let mut found = None;
        for o in outages {
            if o.sensor == sensor && tick >= o.start && o.end.is_none_or(|e| tick < e) {
                if o.failure == SensorFailure::Dropout {
                    return Some(SensorFailure::Dropout);
                }
                found = Some(o.failure);
            }
        }
        found
    }
}

/// The motors' and the battery's failures of one vehicle as it flies:
/// those still to come, in time order, and what has failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FaultSchedule {
    /// `(tick, kind)`, the next first.
    pending: Vec<(u64, FaultKind)>,
    next: usize,
    /// Each motor's power: 1 running, 0 stopped.
    pub running: [f64; 4],
    /// Each rotor's share of its thrust: 1 intact.
    pub effectiveness: [f64; 4],
    /// Battery cells failed.
    pub failed_cells: u32,
}

impl FaultSchedule {
    /// The motor and battery faults of `faults` on steps of `dt`.
    pub(crate) fn new(faults: &[Fault], dt: f64) -> Self {
        let mut pending: Vec<(u64, FaultKind)> = faults
            .iter()
            .filter(|f| !matches!(f.kind, FaultKind::Sensor { .. }))
            .map(|f| (f.tick(dt), f.kind))
            .collect();
        pending.sort_by_key(|(t, _)| *t);
        Self {
            pending,
            next: 0,
            running: [1.0; 4],
            effectiveness: [1.0; 4],
            failed_cells: 0,
        }
    }

    /// Whether any fault is scheduled (none: the flight skips all this).
    pub(crate) fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Applies the faults due by `tick`; whether any was.
    pub(crate) fn apply(&mut self, tick: u64) -> bool {
        let mut changed = false;
        while let Some((t, kind)) = self.pending.get(self.next).copied()
            && t <= tick
        {
            match kind {
                FaultKind::MotorStop { motor } => self.running[motor] = 0.0,
                FaultKind::ThrustLoss { motor, fraction } => {
                    self.effectiveness[motor] *= 1.0 - fraction;
                }
                FaultKind::BatteryCell => self.failed_cells += 1,
                FaultKind::Sensor { .. } => {}
            }
            self.next += 1;
            changed = true;
        }
        changed
    }

    /// Whether some rotor lost thrust.
    pub(crate) fn damaged(&self) -> bool {
        self.effectiveness.iter().any(|e| *e != 1.0)
    }

    /// Whether some motor stopped.
    pub(crate) fn stopped(&self) -> bool {
        self.running.iter().any(|r| *r != 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_take_effect_at_their_tick_and_sensors_recover_after_their_duration() {
        let faults = [
            Fault::new(FaultKind::MotorStop { motor: 2 }, 0.5).unwrap(),
            Fault::new(
                FaultKind::ThrustLoss {
                    motor: 0,
                    fraction: 0.25,
                },
                0.0105,
            )
            .unwrap(),
            Fault::new(
                FaultKind::Sensor {
                    sensor: FailingSensor::Position,
                    failure: SensorFailure::Freeze,
                    duration: Some(0.2),
                },
                1.0,
            )
            .unwrap(),
        ];
        let mut s = FaultSchedule::new(&faults, 0.001);
        assert!(!s.apply(10));
        assert!(s.apply(11)); // 10.5 ms: the first step starting after it
        assert_eq!(s.effectiveness, [0.75, 1.0, 1.0, 1.0]);
        assert!(!s.apply(499));
        assert!(s.apply(500));
        assert_eq!(s.running, [1.0, 1.0, 0.0, 1.0]);
        let o = Outage::of(&faults, 0.001);
        assert_eq!(Outage::at(&o, FailingSensor::Position, 999), None);
        assert_eq!(
            Outage::at(&o, FailingSensor::Position, 1000),
            Some(SensorFailure::Freeze)
        );
        assert_eq!(
            Outage::at(&o, FailingSensor::Position, 1199),
            Some(SensorFailure::Freeze)
        );
        assert_eq!(Outage::at(&o, FailingSensor::Position, 1200), None);
        assert_eq!(Outage::at(&o, FailingSensor::Gyro, 1100), None);
    }

    #[test]
    fn bad_faults_name_their_field() {
        assert_eq!(
            Fault::new(FaultKind::MotorStop { motor: 4 }, 1.0)
                .unwrap_err()
                .field,
            "motor"
        );
        let loss = FaultKind::ThrustLoss {
            motor: 0,
            fraction: 1.5,
        };
        assert_eq!(Fault::new(loss, 1.0).unwrap_err().field, "fraction");
        assert_eq!(
            Fault::new(FaultKind::BatteryCell, -1.0).unwrap_err().field,
            "at"
        );
    }
}
