//! Static arithmetic blocks, componentwise over a signal's slots.

/// Simulink's Saturation: each component clamped to `[lower, upper]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// Lower limit (≤ `upper`).
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

impl Saturation {
    /// `y = min(max(u, lower), upper)`.
    #[must_use]
    #[inline]
    pub fn apply(&self, u: f64) -> f64 {
        u.max(self.lower).min(self.upper)
    }
}

/// Simulink's Dead Zone: zero inside `[lower, upper]`, and the distance to
/// the zone outside it (`u − upper` above, `u − lower` below).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadZone {
    /// Start of the zone (≤ `upper`).
    pub lower: f64,
    /// End of the zone.
    pub upper: f64,
}

impl DeadZone {
    /// The output for one component.
    #[must_use]
    #[inline]
    pub fn apply(&self, u: f64) -> f64 {
        if u > self.upper {
            u - self.upper
        } else if u < self.lower {
            u - self.lower
        } else {
            0.0
        }
    }
}

/// Simulink's Sum: `y = Σ sᵢ uᵢ` with the signs `sᵢ = ±1` (`"+-"` is
/// `u1 − u2`), componentwise.
#[must_use]
#[inline]
pub fn sum(signs: &[f64], inputs: impl Iterator<Item = f64>) -> f64 {
    signs.iter().zip(inputs).map(|(s, u)| s * u).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_holds_the_limits_and_passes_inside() {
        let s = Saturation {
            lower: -1.0,
            upper: 2.0,
        };
        assert_eq!(s.apply(-5.0), -1.0);
        assert_eq!(s.apply(-1.0), -1.0);
        assert_eq!(s.apply(0.3), 0.3);
        assert_eq!(s.apply(2.0), 2.0);
        assert_eq!(s.apply(2.0 + 1e-12), 2.0);
        assert_eq!(s.apply(f64::INFINITY), 2.0);
    }

    #[test]
    fn dead_zone_is_zero_inside_and_continuous_at_the_edges() {
        let d = DeadZone {
            lower: -0.5,
            upper: 1.0,
        };
        assert_eq!(d.apply(0.0), 0.0);
        assert_eq!(d.apply(1.0), 0.0);
        assert_eq!(d.apply(-0.5), 0.0);
        assert_eq!(d.apply(3.0), 2.0);
        assert_eq!(d.apply(-2.0), -1.5);
    }

    #[test]
    fn sum_applies_the_signs() {
        assert_eq!(sum(&[1.0, -1.0, 1.0], [5.0, 2.0, 0.5].into_iter()), 3.5);
    }
}
