//! What Betaflight's SITL is told about the vehicle: each field of the state
//! packet, its frame and its sign, from quatcopter's state.
//!
//! quatcopter is ENU (inertial, z up) and FLU (body, z up);
//! `updateState()` in `src/platform/SIMULATOR/sitl.c` (Betaflight 4.6.0,
//! lines 126–231) reads the packet's fields in **different** frames, and
//! each is filled here accordingly, through `quatcopter_core::math::frames`
//! and `quatcopter_core::environment::geodetic` (one implementation of each
//! conversion):
//!
//! | field | what the bridge sends | why (source) |
//! |---|---|---|
//! | `imu_angular_velocity_rpy` | body rates in **FRD**: `(p, −q, −r)` of FLU | `sitl.c` 155–157 keeps x and negates y and z, so Betaflight's gyro gets FLU rates: its roll, pitch and yaw rates are positive for right wing down, nose down, nose left (the mixer's signs, `mixer_init.c` 76–81, and `rc.c` 773, which negates the yaw stick) |
//! | `imu_linear_acceleration_xyz` | **minus** the specific force in **FLU**, m/s²: `(−fx, −fy, −fz)`, i.e. `(0, 0, −g)` at rest level | `sitl.c` 149–151 negates all three axes and scales by 256/g, and Betaflight's accelerometer is the specific force in the gyro's (FLU) frame (+1 g on z when level). `target.h` 249 calls the field "NED, body frame", which matches only y and z: FRD would give Betaflight a backwards x |
//! | `imu_orientation_quat` | the attitude **FRD → NED**, `(w, x, y, z)` (`frames::attitude_to_ned`) | `USE_IMU_CALC` is undefined (`target.h` 48), so `imuSetAttitudeQuat` stores it (`imu.c` 811–827), and the SITL build flips the signs of `rMat[1][0]` and `rMat[2][0]` (`imu.c` 161–164): the Euler angles of `imuUpdateEulerAngles` (311–313) then come out as Betaflight's roll (right wing down +), pitch (nose down +) and yaw (clockwise from north) exactly when the quaternion is NED/FRD |
//! | `velocity_xyz` | velocity in **ENU**, m/s (quatcopter's own) | `target.h` 251 ("ENU (Ve, Vn, Vup) for virtual GPS"); `sitl.c` 200: course = atan2(v₀, v₁), speed from v₀, v₁ |
//! | `position_xyz` | **longitude**, **latitude** (degrees), **altitude** (m above mean sea level) of the local position (`geodetic::Origin::to_geodetic`) | `sitl.c` 195–204 hands them to `setVirtualGPS(latitude, longitude, altitude, …)`, which stores degrees × 10⁷ and cm (`io/gps_virtual.c`) |
//! | `pressure` | the ISA pressure at that altitude, Pa | `sitl.c` 162, `virtualBaroSet(pressure, 2500)` |
//! | `timestamp` | a clock-steering time, s ([`crate::clock`]: the simulated time's increments, adjusted) | `sitl.c` 136–226: the firmware's clock rate `simRate` = Δtimestamp / Δwall between consecutive packets (when 0 < Δ < 20 ms); a packet older than the last is dropped; after 500 ms of wall time without a packet the pairing restarts ([`crate::bridge`] documents the limits) |
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use quatcopter_betaflight::sensing::{Sensed, fdm_packet};
//! use quatcopter_core::environment::geodetic::Origin;
//! let origin = Origin::new(47.397742, 8.545594, 488.0).unwrap();
//! let level_north = Sensed {
//!     position_i: Vector3::new(0.0, 0.0, 2.0),
//!     velocity_i: Vector3::zeros(),
//!     // Facing north (ψ = 90° from east).
//!     attitude_ib: UnitQuaternion::from_euler_angles(0.0, 0.0, core::f64::consts::FRAC_PI_2),
//!     rates_b: Vector3::new(0.0, 0.0, 0.5), // turning left
//!     specific_force_b: Vector3::new(0.0, 0.0, 9.81), // at rest
//! };
//! let p = fdm_packet(3.0, &level_north, &origin);
//! assert_eq!(p.imu_angular_velocity_rpy, [0.0, -0.0, -0.5]); // FRD
//! assert_eq!(p.imu_linear_acceleration_xyz, [-0.0, -0.0, -9.81]);
//! assert!((p.imu_orientation_quat[0] - 1.0).abs() < 1e-12); // level north: identity in NED
//! assert_eq!(p.position_xyz[2], 490.0);
//! ```

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quatcopter_core::environment::geodetic::{Geodetic, Origin};
use quatcopter_core::math::frames;

use crate::wire::FdmPacket;

/// What a flight controller's sensors see, in quatcopter's frames: the true
/// state and the specific force (what an accelerometer measures).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// Position, ENU, m (local, around the geodetic origin).
    pub position_i: Vector3<f64>,
    /// Velocity, ENU, m/s.
    pub velocity_i: Vector3<f64>,
    /// Attitude, FLU → ENU.
    pub attitude_ib: UnitQuaternion<f64>,
    /// Body rates, FLU, rad/s.
    pub rates_b: Vector3<f64>,
    /// Specific force `f = R(q)ᵀ (r̈ − g)`, FLU, m/s² (`(0, 0, g)` at rest
    /// level).
    pub specific_force_b: Vector3<f64>,
}

/// The state packet of `sensed` at simulated time `time` (s), positions
/// projected around `origin` (the table at the top of this module).
#[must_use]
pub fn fdm_packet(time: f64, sensed: &Sensed, origin: &Origin) -> FdmPacket {
    let rates_frd = frames::flu_to_frd(&sensed.rates_b);
    let accel = -sensed.specific_force_b;
    let q = frames::attitude_to_ned(&sensed.attitude_ib);
    let g = origin.to_geodetic(&sensed.position_i);
    FdmPacket {
        timestamp: time,
        imu_angular_velocity_rpy: rates_frd.into(),
        imu_linear_acceleration_xyz: accel.into(),
        imu_orientation_quat: [q.w, q.i, q.j, q.k],
        velocity_xyz: sensed.velocity_i.into(),
        position_xyz: [g.longitude, g.latitude, g.altitude],
        pressure: isa_pressure(g.altitude),
    }
}

/// The inverse of [`fdm_packet`]: what a packet says, in quatcopter's
/// frames (for tests and tools that read packets).
#[must_use]
pub fn sensed_of(packet: &FdmPacket, origin: &Origin) -> Sensed {
    let [w, x, y, z] = packet.imu_orientation_quat;
    let q_ned = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
    let [lon, lat, alt] = packet.position_xyz;
    Sensed {
        position_i: origin.to_local(&Geodetic {
            latitude: lat,
            longitude: lon,
            altitude: alt,
        }),
        velocity_i: Vector3::from(packet.velocity_xyz),
        attitude_ib: frames::attitude_from_ned(&q_ned),
        rates_b: frames::frd_to_flu(&Vector3::from(packet.imu_angular_velocity_rpy)),
        specific_force_b: -Vector3::from(packet.imu_linear_acceleration_xyz),
    }
}

/// The ISA troposphere's static pressure at `altitude` m above mean sea
/// level, Pa: `p = 101 325 (1 − 2.25577·10⁻⁵ h)^5.25588` (valid below
/// 11 km). The same law as the MAVLink vehicle's HIGHRES_IMU
/// (`crates/mavlink/src/telemetry.rs`); both belong in the core's
/// environment (noted for the lead: the core is not this crate's to edit).
///
/// ```
/// use quatcopter_betaflight::sensing::isa_pressure;
/// assert!((isa_pressure(0.0) - 101_325.0).abs() < 1e-9);
/// // About 12 Pa less per metre near sea level.
/// assert!((isa_pressure(0.0) - isa_pressure(1.0) - 12.0).abs() < 0.1);
/// ```
#[must_use]
pub fn isa_pressure(altitude: f64) -> f64 {
    101_325.0 * (1.0 - 2.255_77e-5 * altitude).powf(5.255_88)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use quatcopter_core::math::EulerZyx;

    fn zurich() -> Origin {
        Origin::new(47.397_742, 8.545_594, 488.0).unwrap()
    }

    /// Betaflight's Euler angles of a packet quaternion, as the SITL build
    /// computes them: `imuComputeRotationMatrix` with its two flipped
    /// elements, then `imuUpdateEulerAngles` (degrees; yaw in [0, 360)).
    fn betaflight_euler(q: [f64; 4]) -> (f64, f64, f64) {
        let [w, x, y, z] = q;
        let r00 = 1.0 - 2.0 * y * y - 2.0 * z * z;
        let r10 = -2.0 * (x * y + w * z); // SIMULATOR_BUILD flip
        let r20 = -2.0 * (x * z - w * y); // SIMULATOR_BUILD flip
        let r21 = 2.0 * (y * z + w * x);
        let r22 = 1.0 - 2.0 * x * x - 2.0 * y * y;
        let roll = r21.atan2(r22).to_degrees();
        let pitch = (core::f64::consts::FRAC_PI_2 - (-r20).acos()).to_degrees();
        let mut yaw = -(r10.atan2(r00)).to_degrees();
        if yaw < 0.0 {
            yaw += 360.0;
        }
        (roll, pitch, yaw)
    }

    fn sensed(roll: f64, pitch: f64, yaw: f64) -> Sensed {
        Sensed {
            position_i: Vector3::new(3.0, -4.0, 10.0),
            velocity_i: Vector3::new(1.0, 2.0, -0.5),
            attitude_ib: EulerZyx { roll, pitch, yaw }.to_quaternion(),
            rates_b: Vector3::new(0.1, 0.2, 0.3),
            specific_force_b: Vector3::new(0.5, -0.25, 9.5),
        }
    }

    #[test]
    fn betaflight_reads_our_attitude_with_its_own_signs() {
        // Right wing down 20° (our roll +20° about forward), nose down 10°
        // (our pitch +10° about left), facing north-east (our yaw 45° from
        // east, counter-clockwise): Betaflight's roll +20, pitch +10 (nose
        // down positive), yaw 45 (clockwise from north).
        let deg = f64::to_radians;
        let p = fdm_packet(0.0, &sensed(deg(20.0), deg(10.0), deg(45.0)), &zurich());
        let (r, pi, y) = betaflight_euler(p.imu_orientation_quat);
        assert_relative_eq!(r, 20.0, epsilon = 1e-9);
        assert_relative_eq!(pi, 10.0, epsilon = 1e-9);
        assert_relative_eq!(y, 45.0, epsilon = 1e-9);
        // Facing west (our yaw 180°): heading 270.
        let p = fdm_packet(0.0, &sensed(0.0, 0.0, deg(180.0)), &zurich());
        assert_relative_eq!(
            betaflight_euler(p.imu_orientation_quat).2,
            270.0,
            epsilon = 1e-9
        );
    }

    #[test]
    fn betaflight_gyro_and_accelerometer_are_flu() {
        // sitl.c: gyro (x, −y, −z) of the packet; accelerometer −packet.
        let s = sensed(0.0, 0.0, 0.0);
        let p = fdm_packet(0.0, &s, &zurich());
        let g = p.imu_angular_velocity_rpy;
        assert_eq!([g[0], -g[1], -g[2]], [0.1, 0.2, 0.3]);
        let a = p.imu_linear_acceleration_xyz;
        assert_eq!([-a[0], -a[1], -a[2]], [0.5, -0.25, 9.5]);
    }

    #[test]
    fn the_gps_reads_longitude_latitude_altitude_and_enu_velocity() {
        let o = zurich();
        let p = fdm_packet(0.0, &sensed(0.0, 0.0, 0.0), &o);
        let g = o.to_geodetic(&Vector3::new(3.0, -4.0, 10.0));
        assert_eq!(p.position_xyz, [g.longitude, g.latitude, 498.0]);
        // East of the origin: a larger longitude; south: a smaller latitude.
        assert!(p.position_xyz[0] > 8.545_594 && p.position_xyz[1] < 47.397_742);
        assert_eq!(p.velocity_xyz, [1.0, 2.0, -0.5]);
        // sitl.c's course: atan2(ve, vn), clockwise from north.
        let course = p.velocity_xyz[0].atan2(p.velocity_xyz[1]).to_degrees();
        assert_relative_eq!(course, 26.565_051_177, epsilon = 1e-6);
        assert_relative_eq!(p.pressure, isa_pressure(498.0));
    }

    #[test]
    fn packets_read_back_as_the_state_sent() {
        let o = zurich();
        for (r, pi, y) in [(0.3, -0.2, 2.0), (-2.5, 1.2, -0.4), (0.0, 0.0, 0.0)] {
            let s = sensed(r, pi, y);
            let back = sensed_of(&fdm_packet(1.0, &s, &o), &o);
            assert_relative_eq!(back.position_i, s.position_i, epsilon = 1e-6);
            assert_eq!(back.velocity_i, s.velocity_i);
            assert!(back.attitude_ib.angle_to(&s.attitude_ib) < 1e-12);
            assert_relative_eq!(back.rates_b, s.rates_b);
            assert_relative_eq!(back.specific_force_b, s.specific_force_b);
        }
    }
}
