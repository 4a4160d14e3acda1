//! # rotpend-viewer
//!
//! The desktop viewer: the pendulum live in 3-D beside linked plots, with every parameter
//! adjustable while it runs. It is its own crate on top of the physics core and the application
//! library; neither depends on it. The simulation ([`simulation::LiveSim`]) owns no GUI types.

pub mod app;
mod controls;
mod plots;
mod shots;
pub mod simulation;
mod view3d;

use anyhow::{Result, anyhow};
use rotpend_app::cli::ViewArgs;
use rotpend_app::commands::common::load_source;

/// `rotpend view`: loads the scenario and opens the window.
pub fn run(args: &ViewArgs) -> Result<()> {
    let scenario = load_source(&args.scenario, Some(3), &[])?;
    let shots = match &args.screenshot {
        Some(dir) => Some(shots::ShotPlan::new(dir, &args.screenshot_at)?),
        None => None,
    };
    let (w, h) = args.size;
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([w as f32, h as f32])
            .with_title(format!("rotpend — {}", scenario.name)),
        ..Default::default()
    };
    let app = app::ViewerApp::new(scenario, shots).map_err(|e| anyhow!("view: {e}"))?;
    eframe::run_native("rotpend", options, Box::new(move |_cc| Ok(Box::new(app))))
        .map_err(|e| anyhow!("view: cannot open the window: {e}"))
}
