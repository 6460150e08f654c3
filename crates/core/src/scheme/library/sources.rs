//! Signal sources: functions of the control step's time `t` (s).

use core::f64::consts::TAU;

/// Simulink's Step: `before` for `t < time`, `after` from `t = time` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Switching time, s.
    pub time: f64,
    /// Output before it.
    pub before: f64,
    /// Output from it on.
    pub after: f64,
}

impl Step {
    /// The output at `t`.
    #[must_use]
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        if t < self.time {
            self.before
        } else {
            self.after
        }
    }
}

/// Simulink's Ramp: `initial` until `start`, then
/// `initial + slope (t − start)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// Start time, s.
    pub start: f64,
    /// Units per second.
    pub slope: f64,
    /// Output until `start`.
    pub initial: f64,
}

impl Ramp {
    /// The output at `t`.
    #[must_use]
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        if t < self.start {
            self.initial
        } else {
            self.initial + self.slope * (t - self.start)
        }
    }
}

/// A sine wave `bias + amplitude · sin(2π frequency t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    /// Amplitude.
    pub amplitude: f64,
    /// Hz.
    pub frequency: f64,
    /// rad.
    pub phase: f64,
    /// Offset.
    pub bias: f64,
}

impl Sine {
    /// The output at `t`.
    #[must_use]
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        self.bias + self.amplitude * (TAU * self.frequency * t + self.phase).sin()
    }
}

/// How a [`Schedule`] reads between its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// The value of the last point at or before `t` (zero-order hold).
    #[default]
    Hold,
    /// Straight lines between points.
    Linear,
}

/// A table of `(time, value)` points, times strictly increasing: the first
/// value before the first time, the last after the last time, and between
/// them held or interpolated. Values have up to four components.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// s, strictly increasing, at least one.
    pub times: Box<[f64]>,
    /// One value per time.
    pub values: Box<[[f64; 4]]>,
    /// Between points.
    pub interpolation: Interpolation,
}

impl Schedule {
    /// Writes the value at `t` into `y` (its length is the width).
    pub fn at(&self, t: f64, y: &mut [f64]) {
        let n = self.times.len();
        // Index of the first point after t.
        let next = self.times.partition_point(|&ti| ti <= t);
        let w = y.len();
        if next == 0 {
            y.copy_from_slice(&self.values[0][..w]);
        } else if next == n || self.interpolation == Interpolation::Hold {
            y.copy_from_slice(&self.values[next - 1][..w]);
        } else {
            let (t0, t1) = (self.times[next - 1], self.times[next]);
            let f = (t - t0) / (t1 - t0);
            let (a, b) = (&self.values[next - 1], &self.values[next]);
            for i in 0..w {
                y[i] = a[i] + f * (b[i] - a[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_switches_at_the_exact_time() {
        let s = Step {
            time: 1.0,
            before: 0.0,
            after: 3.0,
        };
        assert_eq!(s.at(1.0 - 1e-12), 0.0);
        assert_eq!(s.at(1.0), 3.0);
    }

    #[test]
    fn ramp_starts_at_its_start() {
        let r = Ramp {
            start: 2.0,
            slope: 0.5,
            initial: 1.0,
        };
        assert_eq!(r.at(0.0), 1.0);
        assert_eq!(r.at(2.0), 1.0);
        assert!((r.at(4.0) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn sine_has_its_period_and_bias() {
        let s = Sine {
            amplitude: 2.0,
            frequency: 0.5,
            phase: 0.0,
            bias: 1.0,
        };
        assert!((s.at(0.5) - 3.0).abs() < 1e-12, "a quarter period");
        assert!((s.at(1.5) + 1.0).abs() < 1e-12);
        assert!((s.at(2.0) - 1.0).abs() < 1e-12);
    }

    fn table(interpolation: Interpolation) -> Schedule {
        Schedule {
            times: vec![1.0, 2.0, 4.0].into(),
            values: vec![[0.0; 4], [10.0, 1.0, 0.0, 0.0], [20.0, 3.0, 0.0, 0.0]].into(),
            interpolation,
        }
    }

    #[test]
    fn schedule_holds_its_ends_and_each_point() {
        let s = table(Interpolation::Hold);
        let mut y = [0.0; 2];
        s.at(0.0, &mut y);
        assert_eq!(y, [0.0, 0.0]);
        s.at(2.0, &mut y);
        assert_eq!(y, [10.0, 1.0], "a point's value from its exact time");
        s.at(3.99, &mut y);
        assert_eq!(y, [10.0, 1.0]);
        s.at(9.0, &mut y);
        assert_eq!(y, [20.0, 3.0]);
    }

    #[test]
    fn schedule_interpolates_linearly() {
        let s = table(Interpolation::Linear);
        let mut y = [0.0; 1];
        s.at(1.5, &mut y);
        assert_eq!(y, [5.0]);
        s.at(3.0, &mut y);
        assert_eq!(y, [15.0]);
        s.at(5.0, &mut y);
        assert_eq!(y, [20.0]);
    }
}
