//! What can go wrong in the viewer, with the data of each case.

use std::path::PathBuf;

use rotpend_core::model::ParamError;
use rotpend_core::ode::SolveError;
use thiserror::Error;

/// An error of the viewer.
#[derive(Debug, Error)]
pub enum ViewerError {
    /// The scenario's model parameters are invalid.
    #[error("model.{0}")]
    Model(#[from] ParamError),
    /// The integrator could not start or stopped.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A `--screenshot-at` entry is not a time.
    #[error("--screenshot-at: \"{text}\" is not a time in seconds")]
    ScreenshotTime {
        /// The entry as given.
        text: String,
    },
    /// `--screenshot-at` lists no time.
    #[error("--screenshot-at: give at least one time")]
    NoScreenshotTimes,
    /// The screenshot folder cannot be made.
    #[error("--screenshot {}: {source}", dir.display())]
    ScreenshotDir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The window could not be opened.
    #[error("cannot open the window: {reason}")]
    Window {
        /// The windowing system's message.
        reason: String,
    },
}
