//! What a watcher sees: the world at one instant — its clock, one
//! vehicle's state, autopilot and recording, and the list of its vehicles —
//! published at display rate (latest value only: a slow watcher skips
//! frames).

use quatcopter_core::math::EulerZyx;
use quatcopter_core::math::quaternion::tilt;
use quatcopter_core::sim::{FailingSensor, Fault, FaultKind, Run, Status};
use quatcopter_core::trajectory::Reference;
use serde::Serialize;

use crate::autopilot::{AutopilotView, FlightMode};
use crate::craft::{Craft, FlownBy, PilotKind};
use crate::pacing::Pacing;

/// The vehicle's state and what its motors get.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleView {
    /// m, inertial.
    pub position_i: [f64; 3],
    /// m/s, inertial.
    pub velocity_i: [f64; 3],
    /// `[qw, qx, qy, qz]`, body to inertial.
    pub attitude_ib: [f64; 4],
    /// ZYX `[roll φ, pitch θ, yaw ψ]`, rad; `None` at gimbal lock.
    pub euler: Option<[f64; 3]>,
    /// Angle between body z and inertial z, rad.
    pub tilt: f64,
    /// rad/s, body.
    pub rates_b: [f64; 3],
    /// Ω1..Ω4, rad/s.
    pub rotor_speeds: [f64; 4],
    /// U1..U4 as applied (after the rotors' health), normalised.
    pub voltages: [f64; 4],
    /// Each rotor's health (1 healthy, 0 cut).
    pub rotor_health: [f64; 4],
    /// The battery, when the vehicle has one (`[vehicle.battery]`).
    pub battery: Option<BatteryView>,
    /// The scheduled failures in effect (`[[fault]]`), in the scenario's
    /// order.
    pub failures: Vec<FailureView>,
}

/// A failure in effect: what part failed, and the failure in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureView {
    /// The motor stopped or damaged, 1 … 4.
    pub motor: Option<u8>,
    /// The sensor failed: `gyro`, `accelerometer`, `position`,
    /// `barometer`, `magnetometer` in JSON.
    #[serde(serialize_with = "sensor_name")]
    pub sensor: Option<FailingSensor>,
    /// Whether a battery cell failed.
    pub battery: bool,
    /// What failed and when, in words.
    pub text: String,
}

fn sensor_name<S: serde::Serializer>(s: &Option<FailingSensor>, to: S) -> Result<S::Ok, S::Error> {
    match s {
        Some(s) => to.serialize_some(s.name()),
        None => to.serialize_none(),
    }
}

impl FailureView {
    fn of(f: &Fault) -> Self {
        let (mut motor, mut sensor, mut battery) = (None, None, false);
        match *f.kind() {
            FaultKind::MotorStop { motor: m } | FaultKind::ThrustLoss { motor: m, .. } => {
                motor = u8::try_from(m + 1).ok();
            }
            FaultKind::BatteryCell => battery = true,
            FaultKind::Sensor { sensor: s, .. } => sensor = Some(s),
        }
        Self {
            motor,
            sensor,
            battery,
            text: f.to_string(),
        }
    }
}

/// The vehicle's battery at the last tick (`quatcopter_core::vehicle::BatteryState`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatteryView {
    /// Terminal voltage under load, V.
    pub voltage: f64,
    /// Current drawn, A.
    pub current: f64,
    /// State of charge, 0 … 1.
    pub soc: f64,
    /// Cells in series still working.
    pub cells: u32,
    /// Energy drawn since the start, J.
    pub energy: f64,
    /// Charge drawn since the start, C.
    pub charge: f64,
    /// Whether it is empty (its charge gone, its loaded voltage below its
    /// empty voltage, or unable to deliver the motors' power).
    pub empty: bool,
}

/// What the controller was asked at the last control tick.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceView {
    /// The stage of the cascade it enters at: `path`, `velocity`,
    /// `attitude`, `rates`.
    pub stage: &'static str,
    /// `r_d`, m, inertial: only a path has one.
    pub position_i: Option<[f64; 3]>,
    /// `ṙ_d`, m/s, when the reference has one.
    pub velocity_i: Option<[f64; 3]>,
    /// `ψ_d`, rad, when it has one.
    pub yaw: Option<f64>,
    /// `q_d` as the controller computed it.
    pub attitude_ib: [f64; 4],
    /// `‖r − r_d‖`, m, when there is an `r_d`.
    pub position_error: Option<f64>,
    /// Whether the mixer saturated.
    pub saturated: bool,
}

/// How the run stands.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StatusView {
    /// `ok`, `diverged`, `crashed`, `nonfinite`, `battery_empty`.
    pub name: &'static str,
    /// Why it stopped, when it did.
    pub message: Option<String>,
}

/// The world at one instant, seen from one of its vehicles (the first,
/// unless asked): the JSON API's snapshot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// Counts publications (1, 2, ...).
    pub version: u64,
    /// Counts resets and loads: watchers clear their charts when it changes.
    pub session: u64,
    /// The vehicle's scenario's name.
    pub scenario: String,
    /// Physics ticks run since the reset.
    pub tick: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The physics step, s.
    pub dt: f64,
    /// How the clock advances.
    pub pacing: Pacing,
    /// Whether the clock runs (always false in lockstep).
    pub running: bool,
    /// Simulated seconds per wall second achieved over the last second
    /// (`None` while stopped).
    pub real_time_factor: Option<f64>,
    /// How the run stands; once not `ok` the clock stops (reset to fly on).
    pub status: StatusView,
    /// What the autopilot flies (`outside` for a vehicle flown from
    /// outside).
    pub mode: FlightMode,
    /// `cascade` or `scheme`.
    pub controller: &'static str,
    /// Arming, landed state, home, mission progress ([`crate::autopilot`]).
    pub flight: AutopilotView,
    /// The vehicle.
    pub vehicle: VehicleView,
    /// What it is asked.
    pub reference: ReferenceView,
    /// The wind at the vehicle, m/s, inertial; `None` in calm air.
    pub wind_i: Option<[f64; 3]>,
    /// Samples in the recording, and one log sample of `stride` kept.
    pub recording: RecordingView,
    /// Every vehicle of the world, in order (the first is the one seen
    /// unless a front end asked for another).
    pub vehicles: Vec<VehicleEntry>,
    /// What the pilot outside says of itself (a flight firmware in the
    /// loop: its mode, arming, motor outputs), when one flies the world
    /// ([`crate::OutsidePilot::view`]); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outside: Option<OutsideView>,
}

/// A pilot outside the world (a flight firmware in the loop), as watchers
/// see it: what it is, how it flies, what it outputs.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct OutsideView {
    /// Who flies (`"Betaflight SITL"`).
    pub pilot: String,
    /// Whether it is armed, when known.
    pub armed: Option<bool>,
    /// Its active flight modes, in its own names (`ARM`, `ANGLE`, ...).
    pub modes: Vec<String>,
    /// Why it refuses to arm, in its own names (empty: it would arm).
    pub arming_disabled: Vec<String>,
    /// Its motor outputs, each in [0, 1], in quatcopter's rotor order.
    pub outputs: [f64; 4],
    /// The RC channels it is sent, µs, in the receiver's order.
    pub rc: Vec<u16>,
    /// Its clock minus the world's, s, as far as the pilot can tell.
    pub clock_error: Option<f64>,
    /// Why it stopped flying, once it has (the world's clock then stops).
    pub error: Option<String>,
}

/// A vehicle of the world, as the snapshot lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct VehicleEntry {
    /// Its name.
    pub name: String,
    /// `autopilot` or `outside`.
    pub pilot: PilotKind,
}

/// What watchers see of `craft`'s pilot: the autopilot's view, or (flown
/// from outside) the view of an armed vehicle with no mission.
pub(crate) fn pilot_view(craft: &Craft) -> AutopilotView {
    match craft.flown_by() {
        FlownBy::Autopilot(a) => a.view(craft.run()),
        FlownBy::Outside { .. } => crate::autopilot::outside_view(craft.run()),
    }
}

/// `cascade` or `scheme`.
pub(crate) fn controller_name(run: &Run) -> &'static str {
    match run.simulation().controller() {
        quatcopter_core::sim::Controller::Preset(_) => "cascade",
        quatcopter_core::sim::Controller::Scheme(_) => "scheme",
    }
}

/// The size of `craft`'s recording.
pub(crate) fn recording_view(craft: &Craft) -> RecordingView {
    let r = craft.recorder();
    RecordingView {
        samples: r.len(),
        capacity: r.capacity(),
        stride: r.stride(),
    }
}

/// The recording's size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RecordingView {
    /// Samples held.
    pub samples: usize,
    /// At most this many.
    pub capacity: usize,
    /// One log sample of `stride` is kept.
    pub stride: u64,
}

fn quat(q: &nalgebra::UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

fn status_view(status: Status) -> StatusView {
    let message = match status {
        Status::Completed => None,
        Status::NonFinite { time } => Some(format!(
            "the state or the controller's output went non-finite at t = {time:.3} s"
        )),
        Status::Diverged {
            time,
            position_error,
        } => Some(format!(
            "diverged at t = {time:.3} s ({position_error:.1} m from the desired position)"
        )),
        Status::Crashed { time, speed, tilt } => Some(match speed {
            Some(v) => format!(
                "crashed at t = {time:.3} s (touchdown at {v:.2} m/s, tilt {:.1}°)",
                tilt.to_degrees()
            ),
            None => format!(
                "crashed at t = {time:.3} s (tilt {:.1}°)",
                tilt.to_degrees()
            ),
        }),
        Status::Collided { time } => Some(format!("collided at t = {time:.3} s")),
        Status::BatteryEmpty { time, voltage, .. } => Some(format!(
            "the battery was empty at t = {time:.3} s ({voltage:.2} V)"
        )),
    };
    StatusView {
        name: status.name(),
        message,
    }
}

/// The parts of a snapshot the run gives.
pub(crate) fn views(run: &Run) -> (VehicleView, ReferenceView, Option<[f64; 3]>, StatusView) {
    let s = run.state();
    let c = run.control();
    let r = run.reference();
    let vehicle = VehicleView {
        position_i: s.position_i.into(),
        velocity_i: s.velocity_i.into(),
        attitude_ib: quat(&s.attitude_ib),
        euler: EulerZyx::from_quaternion(&s.attitude_ib).map(|e| [e.roll, e.pitch, e.yaw]),
        tilt: tilt(&s.attitude_ib),
        rates_b: s.rates_b.into(),
        rotor_speeds: s.rotor_speeds.into(),
        voltages: c.voltages.into(),
        rotor_health: (*run.rotor_health()).into(),
        battery: run.battery().map(|b| BatteryView {
            voltage: b.voltage,
            current: b.current,
            soc: b.soc,
            cells: b.cells,
            energy: b.energy,
            charge: b.charge,
            empty: b.empty,
        }),
        failures: run.failures().map(FailureView::of).collect(),
    };
    let stage = match r {
        Reference::Path(_) => "path",
        Reference::Velocity(_) => "velocity",
        Reference::Attitude(_) => "attitude",
        Reference::Rates(_) => "rates",
    };
    let reference = ReferenceView {
        stage,
        position_i: r.position().map(|p| (*p).into()),
        velocity_i: r.velocity().map(|v| (*v).into()),
        yaw: r.yaw(),
        attitude_ib: quat(&c.attitude_d),
        position_error: r.position().map(|p| (s.position_i - p).norm()),
        saturated: c.saturated,
    };
    (
        vehicle,
        reference,
        run.wind_i().map(Into::into),
        status_view(run.status()),
    )
}
