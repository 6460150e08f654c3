//! What every section's validation shares: where errors point, and the
//! range checks that name the exact key.

use quatcopter_core::vehicle::ParamError;

use crate::document::span_of;
use crate::error::ScenarioError;
use crate::limits::Limits;
use crate::number::short;
use crate::trace::Node;

/// The scenario being validated: its text (to place errors; `None` for a
/// scenario built in code), its file name, its limits and the format it is
/// read against.
pub(crate) struct Ctx<'a> {
    pub(crate) text: Option<&'a str>,
    pub(crate) file: &'a str,
    pub(crate) limits: &'a Limits,
    /// Keys changed by [`crate::Scenario::set`]: errors about them do not
    /// point at the text's line, which holds the old value.
    pub(crate) overridden: &'a [String],
    /// The format's keys ([`crate::schema::schema`]), for messages that say
    /// what a key takes.
    pub(crate) schema: &'a Node,
}

impl Ctx<'_> {
    /// An error about `key`, at its place in the text.
    pub(crate) fn error(
        &self,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> ScenarioError {
        let key = key.into();
        let set = self.overridden.iter().any(|k| {
            key == *k || key.starts_with(&format!("{k}.")) || key.starts_with(&format!("{k}["))
        });
        let span = if set {
            None
        } else {
            self.text.and_then(|t| span_of(t, &key))
        };
        ScenarioError::at(
            self.text.filter(|_| !set),
            self.file,
            Some(key),
            span,
            message,
        )
    }

    /// A core [`ParamError`] whose field is `prefix.field` (or the field
    /// itself when it is already a full key).
    pub(crate) fn param(&self, prefix: &str, e: ParamError) -> ScenarioError {
        let key = if prefix.is_empty() || e.field.starts_with(&format!("{prefix}.")) {
            e.field.to_owned()
        } else {
            format!("{prefix}.{}", e.field)
        };
        self.error(key, e.reason)
    }

    /// `x`, if finite.
    pub(crate) fn finite(&self, key: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(key, format!("must be a finite number, got {}", short(x))))
        }
    }

    /// `x`, if finite and > 0.
    pub(crate) fn positive(&self, key: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.error(
                key,
                format!("must be a finite number > 0, got {}", short(x)),
            ))
        }
    }

    /// `x`, if finite and >= 0.
    pub(crate) fn non_negative(&self, key: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self.error(
                key,
                format!("must be a finite number >= 0, got {}", short(x)),
            ))
        }
    }

    /// Every component of `xs` passes `check`; a failing one is named
    /// `key[i]` (or `key` when all components are equal, as when the file
    /// gives one number for three axes).
    pub(crate) fn each<const N: usize>(
        &self,
        key: &str,
        xs: [f64; N],
        check: fn(&Self, &str, f64) -> Result<f64, ScenarioError>,
    ) -> Result<[f64; N], ScenarioError> {
        let uniform = xs.iter().all(|x| x.to_bits() == xs[0].to_bits());
        for (i, x) in xs.iter().enumerate() {
            let k = if uniform {
                key.to_owned()
            } else {
                format!("{key}[{i}]")
            };
            check(self, &k, *x)?;
        }
        Ok(xs)
    }
}
