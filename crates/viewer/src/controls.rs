//! The left panel: playback, presets, the view, the pole, parameters, the start, equilibria,
//! saving and recording. It reads the simulation and the session and returns what to change.

use std::path::PathBuf;

use eframe::egui;
use rotpend_core::analysis::equilibria::Equilibrium;
use rotpend_core::model::{Damping, Link, ModelParams, State};
use rotpend_render::scene::ViewFrame;
use rotpend_scenario::{EXAMPLES, PRESETS, Scenario};

use crate::action::{Action, Session};
use crate::pole_panel::PolePanel;
use crate::simulation::{GHOST_OFFSET, LiveSim};
use crate::widgets::number;

/// Perturbation of a start placed on an equilibrium, rad.
const EQUILIBRIUM_KICK: f64 = 1e-3;

/// The panel's own values: the ones nothing else reads until an action carries them.
pub struct Controls {
    /// The preset shown in the chooser, by the name `--preset` takes ("" for none).
    preset: String,
    /// Separation of a ghost switched on, rad.
    ghost_offset: f64,
    /// Index of the equilibrium chosen in the list.
    chosen_equilibrium: usize,
    /// Where "save" writes.
    save_path: String,
    /// Where the recording goes.
    gif_path: String,
    /// The pole's section.
    pole: PolePanel,
}

impl Controls {
    /// The panel for a window opened on `s`.
    pub fn new(s: &Scenario) -> Self {
        let report = PRESETS.iter().find(|p| p.name() == s.name).map(|p| p.number.to_string());
        let example = EXAMPLES.iter().find(|e| e.name == s.name).map(|e| e.name.to_string());
        Self {
            preset: report.or(example).unwrap_or_default(),
            ghost_offset: GHOST_OFFSET,
            chosen_equilibrium: 0,
            save_path: format!("out/{}-viewer.toml", s.name),
            gif_path: format!("out/{}-viewer.gif", s.name),
            pole: PolePanel::default(),
        }
    }

    /// Draws the panel; returns what the user changed.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &LiveSim, session: &Session) -> Vec<Action> {
        let mut actions = Vec::new();
        ui.heading("rotpend");
        playback_ui(ui, sim, session, &mut actions);
        self.preset_ui(ui, &mut actions);
        ui.separator();
        self.view_ui(ui, sim, session, &mut actions);
        ui.separator();
        self.pole.ui(ui, sim, &mut actions);
        ui.separator();
        if let Some(p) = model_ui(ui, sim, &mut actions) {
            actions.push(Action::SetParams(p));
        }
        ui.separator();
        if let Some(s) = start_ui(ui, sim.start()) {
            actions.push(Action::StartFrom(s));
        }
        ui.separator();
        self.equilibria_ui(ui, sim.equilibria(), sim.equilibria_rate(), &mut actions);
        ui.separator();
        self.files_ui(ui, session, &mut actions);
        actions
    }

    fn preset_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let shown = match self.preset.parse::<u8>() {
            Ok(n) => format!("report-{n:02}"),
            Err(_) if self.preset.is_empty() => "custom".to_string(),
            Err(_) => self.preset.clone(),
        };
        let before = self.preset.clone();
        egui::ComboBox::from_label("preset").selected_text(shown).show_ui(ui, |ui| {
            for p in &PRESETS {
                ui.selectable_value(&mut self.preset, p.number.to_string(), p.describe());
            }
            ui.separator();
            for e in &EXAMPLES {
                ui.selectable_value(&mut self.preset, e.name.to_string(), format!("{}: {}", e.name, e.summary));
            }
        });
        if self.preset != before && !self.preset.is_empty() {
            actions.push(Action::LoadPreset(self.preset.clone()));
        }
    }

    fn view_ui(&mut self, ui: &mut egui::Ui, sim: &LiveSim, session: &Session, actions: &mut Vec<Action>) {
        ui.horizontal(|ui| {
            ui.label("view");
            for (frame, label) in [(ViewFrame::World, "world"), (ViewFrame::Pole, "pole")] {
                if ui.radio(session.view == frame, label).clicked() && session.view != frame {
                    actions.push(Action::SetView(frame));
                }
            }
        });
        let mut ghost = sim.has_ghost();
        ui.horizontal(|ui| {
            if ui.checkbox(&mut ghost, "ghost").changed() {
                actions.push(Action::SetGhost(ghost.then_some(self.ghost_offset)));
            }
            ui.add(egui::DragValue::new(&mut self.ghost_offset).speed(1e-10).range(1e-15..=0.1).suffix(" rad"));
        });
    }

    /// The equilibria: of these parameters, or with the pole held at `frozen_rate` (rad/s) when Ω
    /// varies, where no relative equilibrium of the rig itself exists.
    fn equilibria_ui(
        &mut self,
        ui: &mut egui::Ui,
        eqs: &[Equilibrium],
        frozen_rate: Option<f64>,
        actions: &mut Vec<Action>,
    ) {
        match frozen_rate {
            None => ui.label(format!("{} equilibria at these parameters", eqs.len())),
            Some(w) => ui.label(format!("{} equilibria with the pole held at Ω = {w:.2} rad/s", eqs.len())),
        };
        let chosen = self.chosen_equilibrium.min(eqs.len().saturating_sub(1));
        let describe = |e: &Equilibrium, digits: usize| {
            format!("({:.digits$}, {:.digits$}) {}", e.theta1, e.theta2, e.kind.name())
        };
        egui::ComboBox::from_label("equilibrium")
            .selected_text(eqs.get(chosen).map_or("—".to_string(), |e| describe(e, 3)))
            .show_ui(ui, |ui| {
                for (i, e) in eqs.iter().enumerate() {
                    ui.selectable_value(&mut self.chosen_equilibrium, i, describe(e, 4));
                }
            });
        if ui.button(format!("start there (+{EQUILIBRIUM_KICK} rad)")).clicked()
            && let Some(e) = eqs.get(chosen)
        {
            let start =
                State { theta1: e.theta1 + EQUILIBRIUM_KICK, theta2: e.theta2, theta1_dot: 0.0, theta2_dot: 0.0 };
            actions.push(Action::StartFrom(start));
        }
    }

    fn files_ui(&mut self, ui: &mut egui::Ui, session: &Session, actions: &mut Vec<Action>) {
        ui.text_edit_singleline(&mut self.save_path);
        if ui.button("save scenario (TOML)").clicked() {
            actions.push(Action::Save(PathBuf::from(&self.save_path)));
        }
        ui.text_edit_singleline(&mut self.gif_path);
        let label = if session.recording { "stop recording, write GIF" } else { "record GIF" };
        if ui.button(label).clicked() {
            actions.push(if session.recording {
                Action::StopRecording(PathBuf::from(&self.gif_path))
            } else {
                Action::Record
            });
        }
    }
}

/// Time, energy, play/pause, step, restart and speed.
fn playback_ui(ui: &mut egui::Ui, sim: &LiveSim, session: &Session, actions: &mut Vec<Action>) {
    // h is conserved only at a constant Ω; when Ω varies, E is shown instead.
    match sim.jacobi() {
        Some(h) => ui.label(format!("t = {:.2} s   h = {h:.6} J", sim.t())),
        None => ui.label(format!("t = {:.2} s   E = {:.6} J", sim.t(), sim.energies().energy)),
    };
    ui.horizontal(|ui| {
        if ui.button(if session.playing { "pause" } else { "play" }).clicked() {
            actions.push(Action::Play(!session.playing));
        }
        if ui.button("step").on_hover_text("advance 1/60 s").clicked() {
            actions.push(Action::Step);
        }
        if ui.button("reset").clicked() {
            actions.push(Action::Restart);
        }
    });
    let mut speed = session.speed;
    if ui.add(egui::Slider::new(&mut speed, 0.05..=8.0).logarithmic(true).text("speed ×")).changed() {
        actions.push(Action::SetSpeed(speed));
    }
}

/// Largest dry friction torque a field offers, N·m.
const MAX_DRY_FRICTION: f64 = 1000.0;

/// The model's parameters, edited in a copy: the new parameters when any changed (dry friction
/// goes through its scenario keys, as actions).
fn model_ui(ui: &mut egui::Ui, sim: &LiveSim, actions: &mut Vec<Action>) -> Option<ModelParams> {
    ui.label("model (changes apply at once)");
    let params = sim.params();
    let mut p = params.clone();
    number(ui, "g", &mut p.g, 0.01, 0.0..=100.0, " m/s²");
    p.damping = damping_ui(ui, p.damping);
    actions.extend(dry_friction_ui(ui, params));
    // What the hinges do now, under their friction fields.
    if let Some(text) = sim.contact_text() {
        ui.label(text);
    }
    link_ui(ui, "link 1", &mut p.link1);
    link_ui(ui, "link 2", &mut p.link2);
    (p != *params).then_some(p)
}

/// The forms of damping the panel offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DampingForm {
    Absolute,
    Joint,
    Matrix,
}

impl DampingForm {
    const ALL: [DampingForm; 3] = [DampingForm::Absolute, DampingForm::Joint, DampingForm::Matrix];

    fn of(d: &Damping) -> Self {
        match d {
            Damping::Absolute { .. } => DampingForm::Absolute,
            Damping::Joint { .. } => DampingForm::Joint,
            Damping::Matrix(_) => DampingForm::Matrix,
        }
    }

    fn label(self) -> &'static str {
        match self {
            DampingForm::Absolute => "absolute",
            DampingForm::Joint => "joint",
            DampingForm::Matrix => "matrix",
        }
    }

    /// `d` in this form, keeping the diagonal of its matrix.
    fn convert(self, d: &Damping) -> Damping {
        let m = d.matrix();
        match self {
            DampingForm::Absolute => Damping::Absolute { c1: m[0][0], c2: m[1][1], c12: 0.0 },
            DampingForm::Joint => Damping::Joint { c1: m[0][0], c2: m[1][1] },
            DampingForm::Matrix => Damping::Matrix(m),
        }
    }
}

fn damping_ui(ui: &mut egui::Ui, mut damping: Damping) -> Damping {
    let form = DampingForm::of(&damping);
    let mut chosen = form;
    egui::ComboBox::from_label("damping").selected_text(form.label()).show_ui(ui, |ui| {
        for f in DampingForm::ALL {
            ui.selectable_value(&mut chosen, f, f.label());
        }
    });
    if chosen != form {
        damping = chosen.convert(&damping);
    }
    match &mut damping {
        Damping::Absolute { c1, c2, c12 } => {
            number(ui, "c1", c1, 0.01, 0.0..=100.0, " N·m·s");
            number(ui, "c2", c2, 0.01, 0.0..=100.0, " N·m·s");
            number(ui, "c12", c12, 0.01, -100.0..=100.0, " N·m·s");
        }
        Damping::Joint { c1, c2 } => {
            number(ui, "c1 (pole hinge)", c1, 0.01, 0.0..=100.0, " N·m·s");
            number(ui, "c2 (middle hinge)", c2, 0.01, 0.0..=100.0, " N·m·s");
        }
        Damping::Matrix(m) => {
            number(ui, "D11", &mut m[0][0], 0.01, 0.0..=100.0, "");
            number(ui, "D12 = D21", &mut m[0][1], 0.01, -100.0..=100.0, "");
            m[1][0] = m[0][1];
            number(ui, "D22", &mut m[1][1], 0.01, 0.0..=100.0, "");
        }
    }
    damping
}

/// The Coulomb friction torques of the hinges (docs/physics.md §11), each a change of its scenario key.
fn dry_friction_ui(ui: &mut egui::Ui, params: &ModelParams) -> Vec<Action> {
    let mut actions = Vec::new();
    let fields = [
        ("dry friction hinge 1", "model.dry_friction.hinge1", params.dry_friction.hinge1),
        ("dry friction hinge 2", "model.dry_friction.hinge2", params.dry_friction.hinge2),
    ];
    for (label, key, mut value) in fields {
        if number(ui, label, &mut value, 0.01, 0.0..=MAX_DRY_FRICTION, " N·m") {
            actions.push(Action::SetNumber(key, value));
        }
    }
    actions
}

fn link_ui(ui: &mut egui::Ui, name: &str, link: &mut Link) {
    ui.collapsing(name, |ui| {
        number(ui, "m", &mut link.m, 0.01, 1e-6..=1e6, " kg");
        number(ui, "l", &mut link.l, 0.01, 1e-6..=1e6, " m");
        let l = link.l;
        number(ui, "a", &mut link.a, 0.01, 0.0..=l, " m");
        number(ui, "J", &mut link.j, 0.001, 0.0..=1e6, " kg·m²");
        number(ui, "A (axial)", &mut link.axial, 0.001, 0.0..=1e6, " kg·m²");
        if ui.small_button("uniform rod").clicked() {
            *link = Link::uniform_rod(link.m, link.l);
        }
    });
}

/// The start of the run, edited in a copy: the new start when any value changed.
fn start_ui(ui: &mut egui::Ui, start: State) -> Option<State> {
    ui.label("start (applies at once; or drag a link while paused)");
    let mut s = start;
    let mut deg1 = s.theta1.to_degrees();
    let mut deg2 = s.theta2.to_degrees();
    let mut changed = ui.add(egui::Slider::new(&mut deg1, -180.0..=180.0).text("θ₁ °")).changed();
    if changed {
        s.theta1 = deg1.to_radians();
    }
    if ui.add(egui::Slider::new(&mut deg2, -180.0..=180.0).text("θ₂ °")).changed() {
        s.theta2 = deg2.to_radians();
        changed = true;
    }
    changed |= number(ui, "dθ₁/dt", &mut s.theta1_dot, 0.01, -100.0..=100.0, " rad/s");
    changed |= number(ui, "dθ₂/dt", &mut s.theta2_dot, 0.01, -100.0..=100.0, " rad/s");
    changed.then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changing_the_damping_form_gives_that_form() {
        let d = Damping::Joint { c1: 0.3, c2: 0.2 };
        for form in DampingForm::ALL {
            let c = form.convert(&d);
            assert_eq!(DampingForm::of(&c), form);
            if form != DampingForm::Joint {
                // The absolute and matrix forms keep D's diagonal.
                let (m, cm) = (d.matrix(), c.matrix());
                assert_eq!((cm[0][0], cm[1][1]), (m[0][0], m[1][1]));
            }
        }
    }
}
