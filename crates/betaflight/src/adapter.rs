//! The seam between quatcopter and a flight firmware's simulator protocol.
//!
//! A firmware in the loop needs four things, and each firmware's SITL
//! speaks them its own way: the **state** it senses (out), the **RC** a
//! pilot gives (out), the **actuator** commands it computes (in), and a
//! **clock** (who paces whom). [`FirmwareAdapter`] is those four, in
//! quatcopter's frames (ENU/FLU, SI, rotor order of eq. 3); an adapter
//! converts to its firmware's frames, packets and motor order and back.
//!
//! - Betaflight SITL ([`crate::betaflight::BetaflightSitl`]): UDP
//!   `fdm_packet`/`rc_packet`/`servo_packet`; its clock follows the sent
//!   timestamps ([`FirmwareClock::FollowsTimestamps`]).
//! - ArduPilot's JSON SITL backend (not built here) would be one more
//!   adapter: it sends servo PWM with a frame counter on UDP 9002 and
//!   waits for a JSON state (`timestamp`, `imu.gyro`, `imu.accel_body`,
//!   `position`, `velocity`, `quaternion`, NED/FRD) per frame:
//!   [`FirmwareClock::Lockstep`], RC over MAVLink or its own RC input.
//! - PX4's simulator MAVLink interface (not built here): HIL_SENSOR,
//!   HIL_GPS and HIL_STATE_QUATERNION out, HIL_ACTUATOR_CONTROLS in, RC
//!   as HIL_RC_INPUTS_RAW, lockstep on the sensor timestamps:
//!   [`FirmwareClock::Lockstep`].
//!
//! The flight loop ([`crate::bridge::Bridge`]) is written against this
//! trait only.

use std::time::Duration;

use nalgebra::Vector4;

use crate::rc::RcChannels;
use crate::sensing::Sensed;

/// Who paces whom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FirmwareClock {
    /// The firmware runs its own loop and scales its clock to the state
    /// timestamps it receives (Betaflight's `simRate`): the simulator sends
    /// state at its own pace and uses the latest actuator commands.
    FollowsTimestamps,
    /// The firmware computes one actuator frame per state it receives and
    /// waits for the next: the simulator waits for each answer.
    Lockstep,
}

/// Actuator commands from the firmware, in quatcopter's rotor order
/// (eq. 3: 1 front left, 2 rear left, 3 rear right, 4 front right),
/// normalised to [0, 1] (the ESC model maps them to motor inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators {
    /// Per rotor, [0, 1].
    pub motors: Vector4<f64>,
    /// Whether these came after the last state was sent (an answer to it),
    /// not before.
    pub fresh: bool,
}

/// A firmware adapter's failure (the adapter's own error, boxed).
pub type AdapterError = Box<dyn std::error::Error + Send + Sync>;

/// One firmware's simulator protocol (module docs).
pub trait FirmwareAdapter {
    /// Its name, for messages ("Betaflight SITL").
    fn name(&self) -> &'static str;

    /// How its clock relates to the state it is sent.
    fn clock(&self) -> FirmwareClock;

    /// Sends the state the firmware senses at simulated time `time` (s).
    ///
    /// # Errors
    /// The adapter's I/O error.
    fn send_state(&mut self, time: f64, sensed: &Sensed) -> Result<(), AdapterError>;

    /// Sends the pilot's RC channels at simulated time `time` (s).
    ///
    /// # Errors
    /// The adapter's I/O error.
    fn send_rc(&mut self, time: f64, rc: &RcChannels) -> Result<(), AdapterError>;

    /// The latest actuator commands, waiting up to `wait` for an answer to
    /// the last state sent (`None` before the firmware's first; the caller
    /// decides whether a stale one is an error).
    ///
    /// # Errors
    /// The adapter's I/O error, or a malformed answer.
    fn actuators(&mut self, wait: Duration) -> Result<Option<Actuators>, AdapterError>;
}
