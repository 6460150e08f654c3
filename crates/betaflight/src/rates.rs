//! What Betaflight commands for a stick: its "actual" rate curve in acro,
//! and the angle its angle mode holds.
//!
//! - Stick deflection (`fc/rc.c` 731, 767, 887): `d = (µs − 1500) / (500 −
//!   deadband)`, with `|µs − 1500|` clamped to 500 and the deadband taken
//!   off first (`fapplyDeadband`).
//! - The `ACTUAL` rate curve, Betaflight 4.6's default `rates_type`
//!   (`applyActualRates`, `rc.c` 226–236): with the centre sensitivity
//!   `c = 10 · rc_rate` deg/s, the maximum `M = 10 · srate` deg/s and
//!   `e = expo / 100`, `rate(d) = c d + max(0, M − c) · |d| (e d⁵ + (1 − e) d)`
//!   deg/s, so `rate(±1) = ±max(M, c)` (`getMaxRcRate`, `rc.c` 956).
//!   Defaults: rc_rate 7, srate 67, expo 0 (`controlrate_profile.c` 48–57):
//!   70 deg/s at the centre, 670 deg/s at full stick.
//! - Angle mode (`pidLevel`, `flight/pid.c` 556–596): the target angle is
//!   `angle_limit · rate(d) / rate(1)`, clamped to ±`angle_limit` (default
//!   60°), and the level loop drives Betaflight's Euler angle (roll or
//!   pitch, `attitude.raw`) to it; with the stick held and no yaw, its
//!   feedforward and earth-reference terms vanish, so the steady bank is
//!   the target.
//!
//! ```
//! use quatcopter_betaflight::rates::ActualRates;
//! let r = ActualRates::DEFAULT;
//! assert_eq!(r.rate(1.0), 670.0);
//! // A quarter stick: 70/4 + 600/16 = 55 deg/s, so 60° · 55/670 in angle mode.
//! assert!((r.rate(0.25) - 55.0).abs() < 1e-12);
//! assert!((r.angle_target(0.25, 60.0) - 60.0 * 55.0 / 670.0).abs() < 1e-12);
//! ```

/// One axis of Betaflight's `ACTUAL` rates, as its CLI sets them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActualRates {
    /// `roll_rc_rate` (and pitch, yaw): centre sensitivity / 10 deg/s.
    pub rc_rate: u8,
    /// `roll_srate`: maximum rate / 10 deg/s.
    pub srate: u8,
    /// `roll_expo`: 0–100.
    pub expo: u8,
}

impl ActualRates {
    /// Betaflight 4.6's defaults: rc_rate 7, srate 67, expo 0.
    pub const DEFAULT: ActualRates = ActualRates {
        rc_rate: 7,
        srate: 67,
        expo: 0,
    };

    /// The rate setpoint of deflection `d` (−1 … 1, clamped), deg/s.
    #[must_use]
    pub fn rate(&self, d: f64) -> f64 {
        let d = d.clamp(-1.0, 1.0);
        let e = f64::from(self.expo) / 100.0;
        let curve = d.abs() * (d.powi(5) * e + d * (1.0 - e));
        let centre = f64::from(self.rc_rate) * 10.0;
        let stick = (f64::from(self.srate) * 10.0 - centre).max(0.0);
        d * centre + stick * curve
    }

    /// The angle angle mode holds for deflection `d`, deg, with the
    /// profile's `angle_limit` (deg).
    #[must_use]
    pub fn angle_target(&self, d: f64, angle_limit: f64) -> f64 {
        let max = self.rate(1.0);
        if max == 0.0 {
            return 0.0;
        }
        (angle_limit * self.rate(d) / max).clamp(-angle_limit, angle_limit)
    }
}

/// The stick deflection Betaflight reads from `us` (a roll, pitch or yaw
/// channel, µs) with `deadband` (µs, the CLI's `deadband`), in [−1, 1].
#[must_use]
pub fn deflection(us: u16, deadband: u16) -> f64 {
    let rc = (f64::from(us) - 1500.0).clamp(-500.0, 500.0);
    let db = f64::from(deadband);
    let rc = if rc.abs() <= db {
        0.0
    } else {
        rc - db.copysign(rc)
    };
    rc / (500.0 - db)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_is_odd_and_ends_at_the_maximum() {
        let r = ActualRates {
            rc_rate: 20,
            srate: 80,
            expo: 54,
        };
        for d in [0.0, 0.1, 0.5, 0.9] {
            assert_eq!(r.rate(-d), -r.rate(d));
        }
        assert!((r.rate(1.0) - 800.0).abs() < 1e-12);
        assert_eq!(r.rate(3.0), r.rate(1.0));
        // The centre's slope is the centre sensitivity.
        assert!((r.rate(1e-6) / 1e-6 - 200.0).abs() < 1e-3);
        // A centre above the maximum: the curve stays linear.
        let flat = ActualRates {
            rc_rate: 50,
            srate: 20,
            expo: 0,
        };
        assert!((flat.rate(0.5) - 250.0).abs() < 1e-12);
    }

    #[test]
    fn angle_targets_scale_to_the_limit() {
        let r = ActualRates::DEFAULT;
        assert_eq!(r.angle_target(1.0, 60.0), 60.0);
        assert_eq!(r.angle_target(-1.0, 45.0), -45.0);
        assert_eq!(r.angle_target(0.0, 60.0), 0.0);
        // Half stick with the defaults: (35 + 150) / 670 of the limit.
        assert!((r.angle_target(0.5, 60.0) - 60.0 * 185.0 / 670.0).abs() < 1e-12);
    }

    #[test]
    fn deflections_follow_the_firmware() {
        assert_eq!(deflection(1500, 0), 0.0);
        assert_eq!(deflection(2000, 0), 1.0);
        assert_eq!(deflection(2200, 0), 1.0);
        assert_eq!(deflection(1250, 0), -0.5);
        // A 10 µs deadband: nothing inside it, full stick still 1.
        assert_eq!(deflection(1508, 10), 0.0);
        assert_eq!(deflection(2000, 10), 1.0);
        assert!((deflection(1755, 10) - 245.0 / 490.0).abs() < 1e-12);
    }
}
