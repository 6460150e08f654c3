//! Parameter checks: the bottom layer every validated type builds on.
//!
//! A [`ParamError`] names the offending field as scenario files name it;
//! `positive` and `non_negative` are the range checks most parameters
//! share.

/// A parameter that is out of its physical range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct ParamError {
    /// The field, as named in scenario files (`mass`, `motor.idle_speed`, ...).
    pub field: &'static str,
    /// What is wrong, with the value.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(field: &'static str, reason: impl Into<String>) -> Self {
        Self {
            field,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(
            field,
            format!("must be a finite number > 0, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(
            field,
            format!("must be a finite number >= 0, got {value}"),
        ))
    }
}
