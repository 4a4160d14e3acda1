//! What the panels ask the window to do, and what they read of the window's own state. Panels
//! return [`Action`]s; the window ([`crate::app::ViewerApp`]) applies them, so every piece of
//! state has one owner and no panel knows the window.

use std::path::PathBuf;

use rotpend_core::model::{ModelParams, State};
use rotpend_render::scene::ViewFrame;

use crate::drive::PoleChange;

/// Simulated time of one [`Action::Step`], s.
pub const STEP_SECS: f64 = 1.0 / 60.0;

/// A change asked for by a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Run (`true`) or pause.
    Play(bool),
    /// Advance [`STEP_SECS`] of simulated time, running or not.
    Step,
    /// Back to this run's start at t = 0.
    Restart,
    /// Start a new run from this state at t = 0 (it becomes the start).
    StartFrom(State),
    /// Simulated seconds per wall second.
    SetSpeed(f64),
    /// Open a preset by the name `--preset` takes: a report scenario (`3`, `report-03`) or an
    /// example (`motor`).
    LoadPreset(String),
    /// Look from this frame, with its default camera.
    SetView(ViewFrame),
    /// Run a ghost this many rad away in θ₁, or none.
    SetGhost(Option<f64>),
    /// New model parameters, at once.
    SetParams(ModelParams),
    /// A change to the pole's drive or the hub offset, at once, through the scenario's keys.
    SetPole(PoleChange),
    /// A numeric scenario key (`model.dry_friction.hinge1`, …) set to a value in its unit, at
    /// once; a refused value leaves the run alone and says why in the status line.
    SetNumber(&'static str, f64),
    /// Write the current setup as a scenario file.
    Save(PathBuf),
    /// Start recording frames for a GIF.
    Record,
    /// Stop recording and write the GIF.
    StopRecording(PathBuf),
}

/// The window's own state, as the panels see it (read-only; the window owns it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Session {
    /// Running?
    pub playing: bool,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// Frame the 3-D view's camera is fixed in.
    pub view: ViewFrame,
    /// Recording a GIF?
    pub recording: bool,
}
