//! The window: controls on the left, plots on the right, the 3-D pendulum in the middle. The
//! panels return actions; the window applies them. It owns the simulation, the playback state,
//! the status line and the recording; each panel owns only what it alone uses.

use eframe::egui;
use rotpend_core::model::State;
use rotpend_render::scene::ViewFrame;
use rotpend_scenario::{Preset, Scenario, Source};

use crate::action::{Action, STEP_SECS, Session};
use crate::controls::Controls;
use crate::error::ViewerError;
use crate::files;
use crate::plots::Plots;
use crate::shots::ShotPlan;
use crate::simulation::LiveSim;
use crate::view3d::View3d;

/// Longest simulated step of one frame, s: a stalled frame (a dragged window, say) does not
/// make the pendulum jump.
const MAX_FRAME_DT: f64 = 0.1;

/// Everything the window shows and edits.
pub struct ViewerApp {
    /// The scenario the window was opened with (for saving).
    base: Scenario,
    /// The simulation: parameters, start, state, ghost.
    sim: LiveSim,
    /// Running?
    playing: bool,
    /// Simulated seconds per wall second.
    speed: f64,
    /// A message for the status line.
    status: String,
    /// Frames recorded for a GIF, while recording.
    recording: Option<Vec<(f64, State)>>,
    controls: Controls,
    view: View3d,
    plots: Plots,
    shots: Option<ShotPlan>,
}

impl ViewerApp {
    /// The viewer for `scenario`; `shots` takes test screenshots.
    pub fn new(scenario: Scenario, shots: Option<ShotPlan>) -> Result<Self, ViewerError> {
        Ok(Self {
            sim: LiveSim::new(&scenario)?,
            playing: true,
            speed: 1.0,
            status: String::new(),
            recording: None,
            controls: Controls::new(&scenario),
            view: View3d::new(ViewFrame::World, &scenario.name),
            plots: Plots::default(),
            base: scenario,
            shots,
        })
    }

    /// What the panels see of the window's state.
    fn session(&self) -> Session {
        Session {
            playing: self.playing,
            speed: self.speed,
            view: self.view.frame(),
            recording: self.recording.is_some(),
        }
    }

    /// Advances the simulation by one frame of wall time `dt` (s), when running.
    pub fn tick(&mut self, dt: f64) {
        if self.playing {
            self.advance((dt * self.speed).min(MAX_FRAME_DT * self.speed.max(1.0)));
        }
    }

    /// Advances the simulation by `dt` s of simulated time, recording the frame.
    fn advance(&mut self, dt: f64) {
        if let Err(e) = self.sim.advance_by(dt) {
            self.playing = false;
            self.status = format!("stopped: {e}");
        }
        if let Some(frames) = self.recording.as_mut() {
            frames.push((self.sim.t(), self.sim.state()));
        }
    }

    /// Applies what a panel asked for.
    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Play(p) => self.playing = p,
            Action::Step => self.advance(STEP_SECS),
            Action::Restart => self.sim.restart(),
            Action::StartFrom(s) => {
                self.sim.reset(s);
                self.status = format!("start set to θ = ({:.4}, {:.4}) rad", s.theta1, s.theta2);
            }
            Action::SetSpeed(v) => self.speed = v,
            Action::LoadPreset(n) => self.load_preset(n),
            Action::SetView(frame) => self.view.set_frame(frame),
            Action::SetGhost(Some(offset)) => self.sim.enable_ghost(offset),
            Action::SetGhost(None) => self.sim.disable_ghost(),
            Action::SetParams(p) => {
                self.status = match self.sim.set_params(p) {
                    Ok(()) => format!("parameters changed at t = {:.2} s", self.sim.t()),
                    Err(e) => format!("not applied: model.{e}"),
                }
            }
            Action::Save(path) => self.status = files::save(&self.sim, &self.base, &path),
            Action::Record => {
                self.recording = Some(Vec::new());
                self.status = "recording…".into();
            }
            Action::StopRecording(path) => {
                let frames = self.recording.take().unwrap_or_default();
                let playback = files::Playback { speed: self.speed, view: self.view.frame() };
                self.status = files::write_recording(self.sim.model(), &self.base.name, &frames, playback, &path);
            }
        }
    }

    fn load_preset(&mut self, n: u8) {
        let loaded = Preset::get(n).and_then(|p| {
            let s = rotpend_scenario::load(&Source::Preset(p), &[]).map_err(|e| format!("{e:#}"))?;
            let sim = LiveSim::new(&s).map_err(|e| e.to_string())?;
            Ok((s, sim))
        });
        match loaded {
            Ok((s, sim)) => {
                self.sim = sim;
                self.controls = Controls::new(&s);
                self.view.set_title(&s.name);
                self.base = s;
                self.status = format!("loaded preset {n}");
            }
            Err(e) => self.status = e,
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
        let session = self.session();
        let mut actions = Vec::new();
        egui::Panel::left("controls").resizable(false).exact_size(300.0).frame(bare).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                actions = self.controls.ui(ui, &self.sim, &session);
                ui.separator();
                ui.label(self.sim.motion_text());
                ui.label(&self.status);
            });
        });
        actions.into_iter().for_each(|a| self.apply(a));
        let actions = egui::Panel::right("plots")
            .resizable(true)
            .default_size(480.0)
            .frame(bare)
            .show(ui, |ui| self.plots.ui(ui, &self.sim))
            .inner;
        actions.into_iter().for_each(|a| self.apply(a));
        let session = self.session();
        let actions = egui::CentralPanel::no_frame().show(ui, |ui| self.view.ui(ui, &self.sim, &session)).inner;
        actions.into_iter().for_each(|a| self.apply(a));
        if let Some(plan) = self.shots.as_mut() {
            plan.frame(ui.ctx());
        }
        ui.ctx().request_repaint();
    }
}
