//! A spec of a varied key: `KEY=LO..HI` sets the value at `KEY`,
//! `KEY*=LO..HI` scales it; a run's value is drawn uniformly in the range.

use rand::Rng;
use serde::Serialize;

use crate::error::SweepError;

/// How a spec changes its key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VaryKind {
    /// `KEY=LO..HI`: the value itself.
    Set,
    /// `KEY*=LO..HI`: a factor on the scenario's value (every number of
    /// an array).
    Scale,
}

/// One spec: a key, how it changes and the range a run's value (or
/// factor) is drawn from, uniformly.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    /// A key of the scenario format (`vehicle.mass`).
    pub key: String,
    /// Set or scale (`sweep.json`'s `mode`).
    #[serde(rename = "mode")]
    pub kind: VaryKind,
    /// Lower end of the range.
    pub low: f64,
    /// Upper end of the range.
    pub high: f64,
}

impl Vary {
    /// Parses `KEY=LO..HI` or `KEY*=LO..HI`.
    ///
    /// ```
    /// use quatcopter_sweep::{Vary, VaryKind};
    /// let v = Vary::parse("vehicle.inertia*=0.8..1.25").unwrap();
    /// assert_eq!((v.key.as_str(), v.kind, v.low, v.high), ("vehicle.inertia", VaryKind::Scale, 0.8, 1.25));
    /// assert!(Vary::parse("vehicle.mass=2..1").is_err());
    /// ```
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming the spec: no `=` or `..`, an empty key,
    /// bounds that are not finite numbers, `LO > HI`, or a range too wide
    /// to draw from (as [`Vary::new`]).
    pub fn parse(spec: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::Spec {
            spec: spec.to_owned(),
            why: format!("{why} (expected KEY=LO..HI or KEY*=LO..HI, e.g. vehicle.mass=0.9..1.1)"),
        };
        let (lhs, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let (key, kind) = match lhs.strip_suffix('*') {
            Some(k) => (k, VaryKind::Scale),
            None => (lhs, VaryKind::Set),
        };
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| bad("no `..` in the range"))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{}` is not a number", s.trim())))
        };
        let (low, high) = (num(lo)?, num(hi)?);
        Self::new(key, kind, low, high).map_err(|e| match e {
            SweepError::Spec { why, .. } => bad(&why),
            other => other,
        })
    }

    /// The spec of `key` (surrounding blanks dropped), `kind`, drawn in
    /// `low..=high`.
    ///
    /// ```
    /// use quatcopter_sweep::{Vary, VaryKind};
    /// let v = Vary::new("vehicle.mass", VaryKind::Set, 0.9, 1.1).unwrap();
    /// assert_eq!(v.spec(), "vehicle.mass=0.9..1.1");
    /// let e = Vary::new("vehicle.mass", VaryKind::Set, 2.0, 1.0).unwrap_err();
    /// assert!(e.to_string().contains("the low end 2 is above the high end 1"));
    /// ```
    ///
    /// # Errors
    /// [`SweepError::Spec`]: an empty key (or an empty part of a dotted
    /// one), an end that is not a finite number, `low > high`, or a range
    /// too wide to draw from.
    pub fn new(key: &str, kind: VaryKind, low: f64, high: f64) -> Result<Self, SweepError> {
        let key = key.trim();
        let v = Self {
            key: key.to_owned(),
            kind,
            low,
            high,
        };
        let why = if key.is_empty() || key.split('.').any(str::is_empty) {
            "the key is empty".to_owned()
        } else if let Some(x) = [low, high].into_iter().find(|x| !x.is_finite()) {
            format!("`{x}` is not a finite number")
        } else if low > high {
            format!("the low end {low} is above the high end {high}")
        } else if !(high - low).is_finite() {
            "the range is too wide to draw from".to_owned()
        } else {
            return Ok(v);
        };
        Err(SweepError::Spec {
            spec: v.spec(),
            why,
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
        match self.kind {
            VaryKind::Set => self.key.clone(),
            VaryKind::Scale => format!("{}*", self.key),
        }
    }

    /// Whether a run draws a number for it (`LO < HI`).
    #[must_use]
    pub fn draws(&self) -> bool {
        self.low != self.high
    }

    /// A run's value: uniform in `low..=high` from `rng` (one `u64`), or
    /// `low` without drawing when the range is one value.
    pub fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.draws() {
            rng.random_range(self.low..=self.high)
        } else {
            self.low
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_are_named() {
        let v = Vary::parse("vehicle.mass=0.9..1.1").unwrap();
        assert_eq!(
            (v.key.as_str(), v.kind, v.low, v.high),
            ("vehicle.mass", VaryKind::Set, 0.9, 1.1)
        );
        assert_eq!(v.spec(), "vehicle.mass=0.9..1.1");
        let v = Vary::parse("vehicle.inertia*=0.8..1.25").unwrap();
        assert_eq!(
            (v.kind, v.column()),
            (VaryKind::Scale, "vehicle.inertia*".to_owned())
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
