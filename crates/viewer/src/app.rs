//! The window: controls on the left, plots on the right, the 3-D pendulum in the middle. The
//! panels return actions; the window applies them. It owns the simulation, the playback state,
//! the status line and the recording; each panel owns only what it alone uses.

use eframe::egui;
use rotpend_core::simulate::{Sample, Start};
use rotpend_render::scene::ViewFrame;
use rotpend_scenario::{Scenario, Source};

use crate::action::{Action, STEP_SECS, Session};
use crate::controls::Controls;
use crate::drive;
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
    recording: Option<Vec<Sample>>,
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
            frames.push(self.sim.pose());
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
            Action::LoadPreset(name) => self.load_preset(&name),
            Action::SetView(frame) => self.view.set_frame(frame),
            Action::SetGhost(Some(offset)) => self.sim.enable_ghost(offset),
            Action::SetGhost(None) => self.sim.disable_ghost(),
            Action::SetParams(p) => self.set_params(p),
            Action::SetPole(change) => {
                match drive::apply(&self.base, self.sim.params(), &Start::of(&self.sim.pose()), &change) {
                    Ok(p) => self.set_params(p),
                    Err(e) => self.status = format!("not applied: {e}"),
                }
            }
            Action::SetNumber(key, value) => match drive::set_number(&self.base, self.sim.params(), key, value) {
                Ok(p) => self.set_params(p),
                Err(e) => self.status = format!("not applied: {e}"),
            },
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

    fn set_params(&mut self, p: rotpend_core::model::ModelParams) {
        self.status = match (self.sim.set_params(p), self.sim.equilibria_rate()) {
            (Err(e), _) => format!("not applied: {e}"),
            (Ok(()), None) => format!("parameters changed at t = {:.2} s", self.sim.t()),
            // The phase portrait's markers follow Ω; say so once, where the drive is changed.
            (Ok(()), Some(_)) => format!(
                "parameters changed at t = {:.2} s; Ω varies, so the equilibria shown are those of the pole held at the current Ω",
                self.sim.t()
            ),
        };
    }

    /// The simulation.
    pub fn sim(&self) -> &LiveSim {
        &self.sim
    }

    /// The status line.
    pub fn status(&self) -> &str {
        &self.status
    }

    fn load_preset(&mut self, name: &str) {
        let loaded = Source::preset(name).and_then(|source| {
            let s = rotpend_scenario::load(&source, &[]).map_err(|e| format!("{e:#}"))?;
            let sim = LiveSim::new(&s).map_err(|e| e.to_string())?;
            Ok((s, sim))
        });
        match loaded {
            Ok((s, sim)) => {
                self.sim = sim;
                self.controls = Controls::new(&s);
                self.view.set_title(&s.name);
                self.base = s;
                self.status = format!("loaded preset {name}");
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::drive::{DEFAULT_RAMP_SECS, PoleChange};
    use rotpend_core::model::PoleDrive;
    use rotpend_scenario::file::{PoleKind, TorqueKind};
    use rotpend_scenario::{Preset, load};

    fn app(n: u8) -> ViewerApp {
        ViewerApp::new(load(&Source::Preset(Preset::get(n).unwrap()), &[]).unwrap(), None).unwrap()
    }

    fn steps(app: &mut ViewerApp, n: usize) {
        for _ in 0..n {
            app.apply(Action::Step);
        }
    }

    #[test]
    fn a_drive_change_keeps_the_links_and_the_pole_continuous_and_changes_how_omega_moves() {
        let mut app = app(3);
        steps(&mut app, 60);
        let (before, omega, phi) = (app.sim().state(), app.sim().pole_rate(), app.sim().pole_angle());
        assert!(app.sim().model().has_constant_rate());
        app.apply(Action::SetPole(PoleChange::Kind(PoleKind::Ramp)));
        assert!(app.status().starts_with("parameters changed"), "{}", app.status());
        assert_eq!((app.sim().state(), app.sim().pole_angle()), (before, phi));
        assert_eq!(app.sim().pole_rate(), omega);
        assert!(matches!(app.sim().params().drive, PoleDrive::Profile(_)));
        // Halfway up the smooth ramp from Ω to 2Ω (2π when at rest).
        let t0 = app.sim().t();
        let target = if omega.abs() > 1e-6 { 2.0 * omega } else { std::f64::consts::TAU };
        while app.sim().t() < t0 + 0.5 * DEFAULT_RAMP_SECS - 1e-9 {
            app.apply(Action::Step);
        }
        let halfway = 0.5 * (omega + target);
        assert!((app.sim().pole_rate() - halfway).abs() < 1e-3, "Ω = {} vs {halfway}", app.sim().pole_rate());
        assert!(app.sim().pole_angle() > phi, "the pole keeps turning");

        // A free pole keeps the current Ω, and a constant torque then spins it up.
        steps(&mut app, 30);
        let omega = app.sim().pole_rate();
        app.apply(Action::SetPole(PoleChange::Kind(PoleKind::Free)));
        assert_eq!(app.sim().pole_rate(), omega);
        app.apply(Action::SetPole(PoleChange::Torque(TorqueKind::Constant)));
        let before = app.sim().state();
        app.apply(Action::SetPole(PoleChange::Number("model.pole.torque.torque", 50.0)));
        assert_eq!(app.sim().state(), before);
        steps(&mut app, 60);
        assert!(app.sim().pole_rate() > omega + 1.0, "τ = 50 N·m spins the pole up: Ω = {}", app.sim().pole_rate());
    }

    #[test]
    fn a_bad_drive_number_is_refused_in_the_status_line() {
        let mut app = app(3);
        app.apply(Action::SetPole(PoleChange::Kind(PoleKind::Free)));
        let params = app.sim().params().clone();
        steps(&mut app, 10);
        app.apply(Action::SetPole(PoleChange::Number("model.pole.inertia", -1.0)));
        assert!(app.status().starts_with("not applied: model.pole.inertia"), "{}", app.status());
        assert_eq!(app.sim().params(), &params);
        // The same for the offset's key on a ramp that ends before it starts.
        app.apply(Action::SetPole(PoleChange::Kind(PoleKind::Ramp)));
        app.apply(Action::SetPole(PoleChange::Number("model.pole.end", -5.0)));
        assert!(app.status().contains("model.pole.end"), "{}", app.status());
    }

    #[test]
    fn a_dry_friction_change_through_its_key_keeps_the_state() {
        let mut app = app(3);
        steps(&mut app, 40);
        let before = (app.sim().t(), app.sim().state(), app.sim().pole_angle());
        assert_eq!(app.sim().contact(), None, "no dry friction in preset 3");
        app.apply(Action::SetNumber("model.dry_friction.hinge1", 1.5));
        assert!(app.status().starts_with("parameters changed"), "{}", app.status());
        app.apply(Action::SetNumber("model.dry_friction.hinge2", 0.8));
        assert_eq!((app.sim().t(), app.sim().state(), app.sim().pole_angle()), before);
        assert_eq!((app.sim().params().dry_friction.hinge1, app.sim().params().dry_friction.hinge2), (1.5, 0.8));
        assert!(app.sim().model().has_dry_friction());
        // The moving links slip in both hinges; friction then brings them to rest.
        assert_eq!(app.sim().contact_text().unwrap(), "hinge 1 slipping, hinge 2 slipping");
        steps(&mut app, 60 * 60);
        assert!(app.sim().at_rest_since().is_some(), "{:?}", app.sim().contact_text());
        let held = app.sim().state();
        // A change while at rest keeps it at rest, exactly, and keeps the time it stopped.
        let since = app.sim().at_rest_since();
        app.apply(Action::SetNumber("model.dry_friction.hinge2", 0.9));
        steps(&mut app, 30);
        assert_eq!((app.sim().state(), app.sim().at_rest_since()), (held, since));
        // A negative torque is refused with its key, and the run goes on unchanged.
        let params = app.sim().params().clone();
        app.apply(Action::SetNumber("model.dry_friction.hinge1", -1.0));
        assert!(app.status().starts_with("not applied: model.dry_friction.hinge1"), "{}", app.status());
        assert_eq!(app.sim().params(), &params);
    }

    #[test]
    fn the_examples_open_by_name() {
        let mut app = app(3);
        app.apply(Action::LoadPreset("motor".into()));
        assert_eq!(app.status(), "loaded preset motor");
        assert!(app.sim().model().has_free_pole());
        app.apply(Action::LoadPreset("no-such".into()));
        assert!(app.status().contains("no preset"), "{}", app.status());
        assert!(app.sim().model().has_free_pole(), "a failed load keeps the run");
    }
}
