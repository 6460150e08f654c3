//! Steering Betaflight's clock with the state timestamps.
//!
//! The SITL's clock runs at `simRate` × wall time, and every state packet
//! resets `simRate` to Δtimestamp / Δwall of the last two packets
//! (`updateState`, `sitl.c` 212–217, `micros64` 419–429). Sending the
//! simulated time as the timestamp makes the firmware's clock advance, over
//! each gap between packets, by `dt · (this gap / the previous gap)`: the
//! rate measured on one gap is applied to the next. With gaps that vary
//! (a loaded machine, a firmware that answers at its own loop's pace), the
//! mean of that ratio exceeds 1 and the firmware's clock runs fast —
//! measured here: +400 % to +500 % with the plain timestamps on a loaded
//! 2-core machine, enough to fire its 1.5 s failsafe in flight.
//!
//! The timestamps are used for nothing else (the sensor values are taken
//! as they come; a packet older than the last is dropped: `sitl.c` 144–146),
//! so they can steer the clock instead: [`ClockSteer`] keeps its own
//! estimate of the firmware's clock (the same integral, over the bridge's
//! send times) and picks each Δtimestamp so that the rate the firmware
//! takes from it, applied over the expected next gap, cancels a fraction of
//! the estimated error, within half to twice the nominal rate (a clock
//! slowed to a stop would run no task at all, and answer nothing). The
//! timestamps then no longer equal the simulated
//! time; they stay increasing, and each Δ is kept under 20 ms (above it the
//! firmware keeps its old rate).
//!
//! ```
//! use quatcopter_betaflight::clock::ClockSteer;
//! let mut c = ClockSteer::new();
//! // Regular 1 ms gaps, 1 ms of simulated time each: plain timestamps.
//! let mut ts = c.timestamp(0.0, 0.0);
//! for k in 1..100 {
//!     let t = c.timestamp(k as f64 * 1e-3, k as f64 * 1e-3);
//!     assert!((t - ts - 1e-3).abs() < 1e-9);
//!     ts = t;
//! }
//! assert!(c.error().abs() < 1e-9);
//! ```

/// Δtimestamps at or above this leave the firmware's rate as it was
/// (`deltaSim < 0.02`, `sitl.c` 212).
const MAX_DELTA: f64 = 0.0199;
/// Fraction of the estimated error removed per packet.
const GAIN: f64 = 0.05;
/// The firmware's `simRate` before its first update (`sitl.c` 85).
const INITIAL_RATE: f64 = 1.0;

/// The bridge's model of the firmware's clock, and the timestamps that
/// steer it (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ClockSteer {
    last: Option<(f64, f64)>,
    last_ts: f64,
    rate: f64,
    error: f64,
    mean_gap: Option<f64>,
}

impl Default for ClockSteer {
    fn default() -> Self {
        Self::new()
    }
}

impl ClockSteer {
    /// Before the first packet.
    #[must_use]
    pub fn new() -> Self {
        Self {
            last: None,
            last_ts: 0.0,
            rate: INITIAL_RATE,
            error: 0.0,
            mean_gap: None,
        }
    }

    /// Estimated firmware time minus simulated time since the first
    /// packet, s.
    #[must_use]
    pub fn error(&self) -> f64 {
        self.error
    }

    /// The rate the firmware's clock runs at now (simulated s per wall s),
    /// as set by the last packet.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The timestamp for a packet sent at `wall` (s, any origin) carrying
    /// the state at simulated time `sim` (s).
    pub fn timestamp(&mut self, wall: f64, sim: f64) -> f64 {
        let Some((last_wall, last_sim)) = self.last else {
            self.last = Some((wall, sim));
            self.last_ts = sim;
            return sim;
        };
        let gap = (wall - last_wall).max(0.0);
        let step = (sim - last_sim).max(0.0);
        self.error += self.rate * gap - step;
        if gap < 0.1 {
            let m = self.mean_gap.get_or_insert(gap.max(1e-6));
            *m += 0.02 * (gap.max(1e-6) - *m);
        }
        let expected_gap = self.mean_gap.unwrap_or(gap).max(1e-6);
        // The nominal rate, corrected; never below half or above twice it:
        // a firmware whose clock stops runs no task and answers nothing.
        let nominal = step / expected_gap;
        let wanted_rate =
            ((step - GAIN * self.error) / expected_gap).clamp(0.5 * nominal, 2.0 * nominal);
        let delta = (wanted_rate * gap).clamp(1e-9, MAX_DELTA);
        if gap > 0.0 {
            self.rate = delta / gap;
        }
        self.last = Some((wall, sim));
        self.last_ts += delta;
        self.last_ts
    }

    /// The last packet was sent again at `wall` (Δtimestamp 0: the
    /// firmware keeps its rate and restarts its gap there).
    pub fn resent(&mut self, wall: f64) {
        if let Some((last_wall, last_sim)) = self.last {
            self.error += self.rate * (wall - last_wall).max(0.0);
            self.last = Some((wall, last_sim));
        }
    }

    /// The timestamp last sent.
    #[must_use]
    pub fn last_timestamp(&self) -> f64 {
        self.last_ts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The firmware's clock, as `updateState` and `micros64` compute it,
    /// for packets received at `walls` with timestamps `stamps`.
    fn firmware_clock(walls: &[f64], stamps: &[f64]) -> f64 {
        let (mut rate, mut clock) = (INITIAL_RATE, 0.0);
        for k in 1..walls.len() {
            clock += rate * (walls[k] - walls[k - 1]);
            let d = stamps[k] - stamps[k - 1];
            if d > 0.0 && d < 0.02 {
                rate = d / (walls[k] - walls[k - 1]);
            }
        }
        clock
    }

    /// Gaps alternating short and long (0.2 ms, 1.8 ms): 1 ms of
    /// simulated time per packet.
    fn jittery(n: usize) -> (Vec<f64>, Vec<f64>) {
        let mut walls = vec![0.0];
        for k in 1..n {
            let g = if k % 2 == 0 { 0.2e-3 } else { 1.8e-3 };
            walls.push(walls[k - 1] + g);
        }
        let sims = (0..n).map(|k| k as f64 * 1e-3).collect();
        (walls, sims)
    }

    #[test]
    fn plain_timestamps_run_the_firmware_fast_on_jittery_gaps() {
        let (walls, sims) = jittery(2001);
        let fw = firmware_clock(&walls, &sims);
        // Each long gap runs at 1/0.2 ms, each short at 1/1.8 ms:
        // (1.8/0.2 + 0.2/1.8)/2 ≈ 4.56 times simulated time.
        assert!((fw / 2.0 - 4.556).abs() < 0.01, "{fw}");
    }

    #[test]
    fn steered_timestamps_keep_the_firmware_on_time() {
        let (walls, sims) = jittery(2001);
        let mut c = ClockSteer::new();
        let stamps: Vec<f64> = walls
            .iter()
            .zip(&sims)
            .map(|(w, s)| c.timestamp(*w, *s))
            .collect();
        let fw = firmware_clock(&walls, &stamps);
        assert!((fw - 2.0).abs() < 0.01 * 2.0, "firmware {fw} s for 2 s");
        // The model's error is the firmware's (it integrates the same way).
        assert!(
            (c.error() - (fw - 2.0)).abs() < 1e-3 + 1e-3,
            "{}",
            c.error()
        );
        assert!(stamps.windows(2).all(|w| w[1] >= w[0]));
        assert!(stamps.windows(2).all(|w| w[1] - w[0] < 0.02));
    }

    #[test]
    fn resends_are_counted_as_time_running_at_the_old_rate() {
        let mut c = ClockSteer::new();
        c.timestamp(0.0, 0.0);
        c.timestamp(1e-3, 1e-3);
        let r = c.rate();
        c.resent(4e-3);
        assert!((c.error() - r * 3e-3).abs() < 1e-12);
    }
}
