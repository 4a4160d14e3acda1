//! # rotpend-viewer
//!
//! The desktop viewer: the pendulum live in 3-D beside linked plots, with every parameter
//! adjustable while it runs. It is its own crate on the physics core, the scenario crate and
//! the render crate (whose scene it paints with egui, [`paint_egui`]); nothing depends on it.
//!
//! - [`simulation::LiveSim`]: the live simulation (event-driven stick–slip when the hinges have
//!   dry friction, with the hinges' contact mode recorded); it owns no GUI types and is tested
//!   without a window.
//! - [`drive`]: changes to the pole's drive, the hub offset and other numeric keys (the hinges'
//!   dry friction), made through the scenario's keys.
//! - [`app::ViewerApp`]: the window. Its panels (controls, plots, the 3-D view) are structs with
//!   a `ui` function that returns [`action::Action`]s; the window applies them.
//!
//! The binary resolves the scenario and hands it over:
//!
//! ```no_run
//! use rotpend_scenario::{Preset, Source, load};
//!
//! let scenario = load(&Source::Preset(Preset::get(3).unwrap()), &[]).unwrap();
//! rotpend_viewer::run(scenario, rotpend_viewer::Options::default()).unwrap();
//! ```

pub mod action;
pub mod app;
mod controls;
pub mod drive;
pub mod error;
mod files;
pub mod paint_egui;
mod plots;
mod pole_panel;
mod shots;
pub mod simulation;
mod view3d;
mod widgets;

use rotpend_scenario::Scenario;

pub use error::ViewerError;
pub use shots::ShotPlan;

/// How to open the window.
pub struct Options {
    /// Inner size of the window, px.
    pub size: (u32, u32),
    /// Screenshots to take before closing (for tests), if any.
    pub screenshots: Option<ShotPlan>,
}

impl Default for Options {
    fn default() -> Self {
        Self { size: (1280, 800), screenshots: None }
    }
}

/// Opens the window on `scenario` and runs until it is closed.
pub fn run(scenario: Scenario, options: Options) -> Result<(), ViewerError> {
    let (w, h) = options.size;
    let native = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([w as f32, h as f32])
            .with_title(format!("rotpend — {}", scenario.name)),
        ..Default::default()
    };
    let app = app::ViewerApp::new(scenario, options.screenshots)?;
    eframe::run_native("rotpend", native, Box::new(move |_cc| Ok(Box::new(app))))
        .map_err(|e| ViewerError::Window { reason: e.to_string() })
}
