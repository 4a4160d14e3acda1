//! Why a parameter set was rejected.

use thiserror::Error;

/// A parameter that is out of its domain, named by its path (`link1.m`, `damping.matrix`, …).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct ParamError {
    /// Dotted path of the parameter, relative to the model.
    pub field: String,
    /// Why it was rejected, with the offending value.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self { field: field.into(), reason: reason.into() }
    }
}

/// Rejects a non-finite value, naming the field.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::new(field, format!("must be a finite number (got {value})")))
    }
}
