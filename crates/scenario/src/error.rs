//! Why a scenario was rejected: where it came from, which key, the offending value and why.

use std::fmt;

use thiserror::Error;

use crate::expr::escape_controls;

/// A scenario that cannot be read or resolved. Displayed as one line,
/// `origin: key: reason (got value)`; an I/O error behind it is its [`std::error::Error::source`].
#[derive(Debug)]
pub struct ScenarioError {
    /// Where the scenario came from: a file path, `preset 3`, or `--set KEY=VALUE`.
    pub origin: String,
    /// What is wrong.
    pub problem: Problem,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.origin, self.problem)
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.problem)
    }
}

/// What is wrong with a scenario.
#[derive(Debug, Error)]
pub enum Problem {
    /// The file cannot be read.
    #[error("cannot read the scenario file")]
    Unreadable(#[source] std::io::Error),
    /// The text is not TOML.
    #[error("malformed TOML at line {line}, column {column}: {message}")]
    MalformedToml {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column (in characters) of the error.
        column: usize,
        /// The TOML reader's message, on one line.
        message: String,
    },
    /// A key holds a value it may not hold, or is not a key at all.
    #[error(transparent)]
    Key(#[from] KeyError),
}

/// A key at fault, by its dotted path (`model.link1.m`).
#[derive(Debug, Clone, PartialEq, Error)]
pub struct KeyError {
    /// Dotted path of the key.
    pub key: String,
    /// The offending number, when one is at fault.
    pub value: Option<f64>,
    /// Why.
    pub reason: String,
}

impl KeyError {
    /// An error about `key` with no single offending number. Control characters in either
    /// are escaped, so the message stays on one line whatever the input held.
    pub fn new(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Self { key: escape_controls(&key.into()), value: None, reason: escape_controls(&reason.into()) }
    }

    /// The same error under a longer path: `prefix.key`.
    pub fn under(self, prefix: &str) -> Self {
        Self { key: format!("{prefix}.{}", self.key), ..self }
    }
}

impl fmt::Display for KeyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.reason)?;
        match self.value {
            Some(v) => write!(f, " (got {v})"),
            None => Ok(()),
        }
    }
}

impl From<rotpend_core::model::ParamError> for KeyError {
    fn from(e: rotpend_core::model::ParamError) -> Self {
        Self { key: e.field, value: e.value, reason: e.reason }
    }
}

impl From<rotpend_core::simulate::SpecError> for KeyError {
    fn from(e: rotpend_core::simulate::SpecError) -> Self {
        Self { key: e.field.to_string(), value: e.value, reason: e.reason }
    }
}

impl ScenarioError {
    /// A key error of the scenario from `origin`.
    pub fn key(origin: impl Into<String>, e: KeyError) -> Self {
        Self { origin: origin.into(), problem: Problem::Key(e) }
    }

    /// The key at fault, if one is.
    pub fn key_error(&self) -> Option<&KeyError> {
        match &self.problem {
            Problem::Key(k) => Some(k),
            _ => None,
        }
    }
}
