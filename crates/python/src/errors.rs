//! The package's exceptions: `ScenarioError` (a `ValueError`) for bad input, with the CLI's
//! one-line message (naming the scenario where the CLI names its `--set` flag);
//! `IntegrationError` (a `RuntimeError`) for a run that could not proceed, with t (and h where a
//! step failed); `OSError` for an output path that cannot be written.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(rotpend, ScenarioError, PyValueError, "A scenario, key or argument that rotpend refuses.");
create_exception!(
    rotpend,
    IntegrationError,
    PyRuntimeError,
    "An integration that could not proceed (says where: t, and h where a step failed)."
);

/// The error chain on one line, as the CLI prints it (`a: b: c`).
pub fn one_line(e: &anyhow::Error) -> String {
    format!("{e:#}").replace('\n', " ")
}

/// Bad input: a `ScenarioError` with the CLI's message (an override's error relabelled first,
/// see `Scenario::load`).
pub fn bad_input(e: impl Into<anyhow::Error>) -> PyErr {
    ScenarioError::new_err(one_line(&e.into()))
}

/// A failed integration.
pub fn failed(e: impl Into<anyhow::Error>) -> PyErr {
    IntegrationError::new_err(one_line(&e.into()))
}

/// A failed run or write: an `OSError` naming the path where the output could not be written
/// (`shown_as`, when given, instead of the staging path it was written through) or for any
/// other I/O error on the way, else [`failed`].
pub fn write_failed(e: anyhow::Error, shown_as: Option<&std::path::Path>) -> PyErr {
    match e.downcast_ref::<rotpend_app::output::staging::OutputError>() {
        Some(o) => {
            let path = shown_as.unwrap_or(&o.path);
            pyo3::exceptions::PyOSError::new_err(format!("{}: {}", path.display(), o.reason))
        }
        // A file inside the folder that could not be written (a full disk, say).
        None if e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some()) => {
            pyo3::exceptions::PyOSError::new_err(one_line(&e))
        }
        None => failed(e),
    }
}
