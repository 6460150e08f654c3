//! Routing: switches by a condition signal or by time.

/// When a [`Switch`] passes its `on` input (Simulink's criteria).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// `control ≥ threshold`.
    AtLeast(f64),
    /// `control > threshold`.
    Above(f64),
    /// `control ≠ 0`.
    NonZero,
}

/// Simulink's Switch: `on` when the control signal meets the criterion,
/// else `off`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// The test on the control input.
    pub criterion: Criterion,
}

impl Switch {
    /// Whether `control` selects the `on` input.
    #[must_use]
    #[inline]
    pub fn is_on(&self, control: f64) -> bool {
        match self.criterion {
            Criterion::AtLeast(t) => control >= t,
            Criterion::Above(t) => control > t,
            Criterion::NonZero => control != 0.0,
        }
    }
}

/// Which input a [`TimeSwitch`] gives at exactly `t = at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tie {
    /// `after` from `t = at` on (`t ≥ at`). The default.
    #[default]
    After,
    /// `before` up to and including `t = at` (`after` for `t > at`).
    Before,
}

/// A switch on time: its `before` input until `at`, then its `after` input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSwitch {
    /// s.
    pub at: f64,
    /// The input at exactly `t = at`.
    pub tie: Tie,
}

impl TimeSwitch {
    /// Whether the `after` input is passed at `t`.
    #[must_use]
    #[inline]
    pub fn is_after(&self, t: f64) -> bool {
        match self.tie {
            Tie::After => t >= self.at,
            Tie::Before => t > self.at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switch_criteria_at_their_thresholds() {
        let at_least = Switch {
            criterion: Criterion::AtLeast(0.5),
        };
        assert!(at_least.is_on(0.5));
        assert!(!at_least.is_on(0.499));
        let above = Switch {
            criterion: Criterion::Above(0.5),
        };
        assert!(!above.is_on(0.5));
        assert!(above.is_on(0.5001));
        let nonzero = Switch {
            criterion: Criterion::NonZero,
        };
        assert!(nonzero.is_on(-1e-300));
        assert!(!nonzero.is_on(0.0));
    }

    #[test]
    fn time_switch_at_the_exact_tick() {
        // The tick at 2 000 × 1 ms is exactly 2.0.
        let t = 2000.0 * 0.001;
        assert_eq!(t, 2.0);
        let after = TimeSwitch {
            at: 2.0,
            tie: Tie::After,
        };
        assert!(!after.is_after(1999.0 * 0.001));
        assert!(after.is_after(t));
        let before = TimeSwitch {
            at: 2.0,
            tie: Tie::Before,
        };
        assert!(!before.is_after(t));
        assert!(before.is_after(2001.0 * 0.001));
    }
}
