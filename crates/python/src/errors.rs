//! The package's exceptions: `ScenarioError` (a `ValueError`) for bad input, with the CLI's
//! one-line message; `IntegrationError` (a `RuntimeError`) for a run that could not proceed,
//! with t and h.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(rotpend, ScenarioError, PyValueError, "A scenario, key or argument that rotpend refuses.");
create_exception!(rotpend, IntegrationError, PyRuntimeError, "An integration that could not proceed (says t and h).");

/// The error chain on one line, as the CLI prints it (`a: b: c`).
pub fn one_line(e: &anyhow::Error) -> String {
    format!("{e:#}").replace('\n', " ")
}

/// Bad input: a `ScenarioError` with the CLI's message.
pub fn bad_input(e: impl Into<anyhow::Error>) -> PyErr {
    ScenarioError::new_err(one_line(&e.into()))
}

/// A failed integration.
pub fn failed(e: impl Into<anyhow::Error>) -> PyErr {
    IntegrationError::new_err(one_line(&e.into()))
}
