//! `--vary` specs: `KEY=LO..HI` sets the value at `KEY`, `KEY*=LO..HI`
//! scales it.

use serde::Serialize;

use crate::error::SweepError;

/// How a spec changes its key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// `KEY=LO..HI`: the value itself.
    Set,
    /// `KEY*=LO..HI`: a factor on the scenario's value (every number of
    /// an array).
    Scale,
}

/// One `--vary` spec: a key, how it changes and the range a run's value
/// (or factor) is drawn from, uniformly.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    /// A key of the scenario format (`vehicle.mass`).
    pub key: String,
    /// Set or scale.
    pub mode: Mode,
    /// Lower end of the range.
    pub low: f64,
    /// Upper end of the range.
    pub high: f64,
}

impl Vary {
    /// Parses `KEY=LO..HI` or `KEY*=LO..HI`.
    ///
    /// ```
    /// use quatcopter_sweep::{Mode, Vary};
    /// let v = Vary::parse("vehicle.inertia*=0.8..1.25").unwrap();
    /// assert_eq!((v.key.as_str(), v.mode, v.low, v.high), ("vehicle.inertia", Mode::Scale, 0.8, 1.25));
    /// assert!(Vary::parse("vehicle.mass=2..1").is_err());
    /// ```
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming the spec: no `=` or `..`, an empty key,
    /// bounds that are not finite numbers, `LO > HI`, or a range too wide
    /// to draw from.
    pub fn parse(spec: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::Spec {
            spec: spec.to_owned(),
            why: format!("{why} (expected KEY=LO..HI or KEY*=LO..HI, e.g. vehicle.mass=0.9..1.1)"),
        };
        let (lhs, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let (key, mode) = match lhs.strip_suffix('*') {
            Some(k) => (k, Mode::Scale),
            None => (lhs, Mode::Set),
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(bad("the key is empty"));
        }
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| bad("no `..` in the range"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("`{}` is not a finite number", s.trim())))
        };
        let (low, high) = (num(lo)?, num(hi)?);
        if low > high {
            return Err(bad("LO is larger than HI"));
        }
        if !(high - low).is_finite() {
            return Err(bad("the range is too wide to draw from"));
        }
        Ok(Self {
            key: key.to_owned(),
            mode,
            low,
            high,
        })
    }

    /// The spec as written (`KEY=LO..HI`, `KEY*=LO..HI`).
    #[must_use]
    pub fn spec(&self) -> String {
        format!("{}={}..{}", self.column(), self.low, self.high)
    }

    /// The `sweep.csv` column: the key, with `*` for a factor.
    #[must_use]
    pub fn column(&self) -> String {
        match self.mode {
            Mode::Set => self.key.clone(),
            Mode::Scale => format!("{}*", self.key),
        }
    }

    /// Whether a run draws a number for it (`LO < HI`).
    #[must_use]
    pub fn draws(&self) -> bool {
        self.low != self.high
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_are_named() {
        let v = Vary::parse("vehicle.mass=0.9..1.1").unwrap();
        assert_eq!(
            (v.key.as_str(), v.mode, v.low, v.high),
            ("vehicle.mass", Mode::Set, 0.9, 1.1)
        );
        assert_eq!(v.spec(), "vehicle.mass=0.9..1.1");
        let v = Vary::parse("vehicle.inertia*=0.8..1.25").unwrap();
        assert_eq!(
            (v.mode, v.column()),
            (Mode::Scale, "vehicle.inertia*".to_owned())
        );
        for bad in [
            "vehicle.mass",
            "vehicle.mass=1",
            "=1..2",
            "a..b=1..2",
            "m=2..1",
            "m=x..2",
            "m=1..inf",
            "m=-1e308..1e308",
        ] {
            let e = Vary::parse(bad).unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
    }
}
