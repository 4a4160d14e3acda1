//! Why a parameter set was rejected.

use thiserror::Error;

/// A parameter that is out of its domain, named by its path (`link1.m`, `damping.matrix`, …).
/// Displayed as one line, `field: reason (got value)`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}{}", crate::ode::got(.value))]
pub struct ParamError {
    /// Dotted path of the parameter, relative to the model.
    pub field: String,
    /// The offending value, when one number is at fault.
    pub value: Option<f64>,
    /// Why it was rejected (the domain it must lie in).
    pub reason: String,
}

impl ParamError {
    /// An error with no single offending number.
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self { field: field.into(), value: None, reason: reason.into() }
    }

    /// An error about one number.
    pub(crate) fn value(field: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        Self { field: field.into(), value: Some(value), reason: reason.into() }
    }
}

/// Rejects a non-finite value, naming the field.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() { Ok(value) } else { Err(ParamError::value(field, value, "must be a finite number")) }
}
