//! The window: controls on the left, plots on the right, the 3-D pendulum in the middle.

use eframe::egui;
use rotpend_app::render::scene::ViewFrame;
use rotpend_app::scenario::Scenario;
use rotpend_core::model::State;

use crate::controls::Controls;
use crate::plots::Plots;
use crate::shots::ShotPlan;
use crate::simulation::LiveSim;
use crate::view3d::View3d;

/// Longest simulated step of one frame, s: a stalled frame (a dragged window, say) does not
/// make the pendulum jump.
const MAX_FRAME_DT: f64 = 0.1;

/// Everything the window shows and edits.
pub struct ViewerApp {
    /// The scenario the window was opened with (for saving and resetting).
    pub base: Scenario,
    /// The simulation.
    pub sim: LiveSim,
    /// Running?
    pub playing: bool,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// The start used by Reset.
    pub start: State,
    /// A message for the status line.
    pub status: String,
    /// Frames recorded for a GIF, while recording.
    pub recording: Option<Vec<(f64, State)>>,
    pub(crate) controls: Controls,
    pub(crate) view: View3d,
    pub(crate) plots: Plots,
    shots: Option<ShotPlan>,
}

impl ViewerApp {
    /// The viewer for `scenario`; `shots` takes test screenshots.
    pub fn new(scenario: Scenario, shots: Option<ShotPlan>) -> Result<Self, String> {
        let sim = LiveSim::new(&scenario).map_err(|e| e.to_string())?;
        let controls = Controls::new(&scenario);
        Ok(Self {
            start: scenario.initial,
            base: scenario,
            sim,
            playing: true,
            speed: 1.0,
            status: String::new(),
            recording: None,
            controls,
            view: View3d::new(ViewFrame::World),
            plots: Plots::default(),
            shots,
        })
    }

    /// Advances the simulation by one frame of wall time `dt` (s).
    pub fn tick(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        let step = (dt * self.speed).min(MAX_FRAME_DT * self.speed.max(1.0));
        if let Err(e) = self.sim.advance_by(step) {
            self.playing = false;
            self.status = format!("stopped: {e}");
        }
        if let Some(frames) = self.recording.as_mut() {
            frames.push((self.sim.t(), self.sim.state()));
        }
    }
}

impl eframe::App for ViewerApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let dt = ui.input(|i| i.stable_dt) as f64;
        self.tick(dt);
        // The window is cleared to the panel colour, so the side panels need not paint a
        // background of their own: on software OpenGL every full-size layer costs frame rate.
        let bare = egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
        egui::Panel::left("controls").resizable(false).exact_size(300.0).frame(bare).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| crate::controls::ui(self, ui));
        });
        egui::Panel::right("plots").resizable(true).default_size(480.0).frame(bare).show(ui, |ui| {
            crate::plots::ui(self, ui);
        });
        egui::CentralPanel::no_frame().show(ui, |ui| {
            crate::view3d::ui(self, ui);
        });
        if let Some(plan) = self.shots.as_mut() {
            plan.frame(ui.ctx());
        }
        ui.ctx().request_repaint();
    }
}
