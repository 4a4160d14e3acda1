//! The "pole" section of the left panel: how the pole turns (its kind and that kind's numbers, a
//! free pole's torque law), the hub offset, and the pole's rate, torque and angular momentum now.
//! Every change is a [`PoleChange`], applied through the scenario's keys.

use std::ops::RangeInclusive;

use eframe::egui;
use rotpend_core::model::{PoleDrive, RampShape, RateProfile, TorqueLaw};
use rotpend_scenario::file::{PoleKind, TorqueKind};

use crate::action::Action;
use crate::drive::PoleChange;
use crate::simulation::LiveSim;
use crate::widgets::number;

/// rad/s per rpm.
const RPM: f64 = std::f64::consts::PI / 30.0;
/// Widest rate a field offers, rad/s.
const MAX_RATE: f64 = 1000.0;
/// Largest time a ramp's ends may be set to, s.
const MAX_TIME: f64 = 1e6;

/// Every kind of drive, in the order the chooser lists them.
const KINDS: [PoleKind; 5] =
    [PoleKind::Constant, PoleKind::Ramp, PoleKind::Harmonic, PoleKind::Expression, PoleKind::Free];
/// Every torque law of a free pole.
const TORQUES: [TorqueKind; 4] =
    [TorqueKind::None, TorqueKind::Constant, TorqueKind::SpeedControl, TorqueKind::DcMotor];

/// The kind of `drive`, as the scenario names it.
pub fn kind_of(drive: &PoleDrive) -> PoleKind {
    match drive {
        PoleDrive::Constant => PoleKind::Constant,
        PoleDrive::Profile(RateProfile::Ramp { .. }) => PoleKind::Ramp,
        PoleDrive::Profile(RateProfile::Harmonic { .. }) => PoleKind::Harmonic,
        PoleDrive::Profile(RateProfile::Function(_)) => PoleKind::Expression,
        PoleDrive::Free { .. } => PoleKind::Free,
    }
}

/// The kind of a torque law, as the scenario names it.
pub fn torque_kind_of(law: &TorqueLaw) -> TorqueKind {
    match law {
        TorqueLaw::None => TorqueKind::None,
        TorqueLaw::Constant { .. } => TorqueKind::Constant,
        TorqueLaw::SpeedControl { .. } => TorqueKind::SpeedControl,
        TorqueLaw::DcMotor { .. } => TorqueKind::DcMotor,
    }
}

/// The section's own values: an expression being typed, until it is applied.
#[derive(Default)]
pub struct PolePanel {
    expression: Option<String>,
}

/// The numeric fields of one section, each turned into a [`PoleChange::Number`] when changed.
struct Fields<'a> {
    actions: &'a mut Vec<Action>,
}

impl Fields<'_> {
    fn add(
        &mut self,
        ui: &mut egui::Ui,
        label: &str,
        key: &'static str,
        value: f64,
        range: RangeInclusive<f64>,
        unit: &str,
    ) {
        let mut v = value;
        let speed = (range.end() - range.start()).min(100.0) * 1e-3;
        if number(ui, label, &mut v, speed, range, unit) {
            self.actions.push(Action::SetPole(PoleChange::Number(key, v)));
        }
    }
}

impl PolePanel {
    /// Draws the section.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &LiveSim, actions: &mut Vec<Action>) {
        let params = sim.params();
        ui.label("pole (changes apply at once)");
        let kind = kind_of(&params.drive);
        let mut chosen = kind;
        egui::ComboBox::from_label("drive").selected_text(kind.name()).show_ui(ui, |ui| {
            for k in KINDS {
                ui.selectable_value(&mut chosen, k, k.name());
            }
        });
        if chosen != kind {
            self.expression = None;
            actions.push(Action::SetPole(PoleChange::Kind(chosen)));
        }
        let w = sim.pole_rate();
        ui.label(format!("Ω = {w:.3} rad/s ({:.1} rpm)   φ = {:.1}°", w / RPM, sim.pole_angle().to_degrees()));
        ui.label(format!("τ = {:.3} N·m   L_z = {:.3} kg·m²/s", sim.torque(), sim.angular_momentum()));
        let mut fields = Fields { actions };
        let rate = -MAX_RATE..=MAX_RATE;
        match &params.drive {
            PoleDrive::Constant => {
                let mut omega = params.pole_rate;
                if ui.add(egui::Slider::new(&mut omega, -15.0..=15.0).text("Ω rad/s")).changed() {
                    fields.actions.push(Action::SetPole(PoleChange::Number("model.pole_rate", omega)));
                }
            }
            PoleDrive::Profile(RateProfile::Ramp { from, to, start, end, shape }) => {
                fields.add(ui, "from", "model.pole.from", *from, rate.clone(), " rad/s");
                fields.add(ui, "to", "model.pole.to", *to, rate, " rad/s");
                fields.add(ui, "start", "model.pole.start", *start, -MAX_TIME..=MAX_TIME, " s");
                fields.add(ui, "end", "model.pole.end", *end, -MAX_TIME..=MAX_TIME, " s");
                let mut s = *shape;
                ui.horizontal(|ui| {
                    ui.label("shape");
                    ui.radio_value(&mut s, RampShape::Linear, "linear");
                    ui.radio_value(&mut s, RampShape::Smooth, "smooth");
                });
                if s != *shape {
                    fields.actions.push(Action::SetPole(PoleChange::Shape(s)));
                }
            }
            PoleDrive::Profile(RateProfile::Harmonic { mean, amplitude, frequency, phase }) => {
                fields.add(ui, "mean", "model.pole.mean", *mean, rate.clone(), " rad/s");
                fields.add(ui, "amplitude", "model.pole.amplitude", *amplitude, rate, " rad/s");
                fields.add(ui, "frequency", "model.pole.frequency", *frequency, 0.0..=100.0, " Hz");
                fields.add(ui, "phase", "model.pole.phase", *phase, -100.0..=100.0, " rad");
            }
            PoleDrive::Profile(RateProfile::Function(f)) => {
                let text = self.expression.get_or_insert_with(|| f.0.describe().to_string());
                ui.label("Ω(t), rad/s (Enter applies)");
                let response = ui.text_edit_singleline(text);
                if response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    fields.actions.push(Action::SetPole(PoleChange::Expression(text.clone())));
                }
                if !response.has_focus() {
                    // Not being typed: show the drive's own text from the next frame on.
                    self.expression = None;
                }
            }
            PoleDrive::Free { inertia, torque } => {
                fields.add(ui, "Ω at t = 0 (on reset)", "model.pole.rate", params.pole_rate, rate.clone(), " rad/s");
                fields.add(ui, "inertia", "model.pole.inertia", *inertia, 1e-6..=1e6, " kg·m²");
                torque_ui(ui, torque, &mut fields);
            }
        }
        fields.add(ui, "hub offset", "model.hub_offset", params.hub_offset, -10.0..=10.0, " m");
    }
}

/// A free pole's torque law and its numbers.
fn torque_ui(ui: &mut egui::Ui, law: &TorqueLaw, fields: &mut Fields) {
    let kind = torque_kind_of(law);
    let mut chosen = kind;
    egui::ComboBox::from_label("torque").selected_text(kind.name()).show_ui(ui, |ui| {
        for k in TORQUES {
            ui.selectable_value(&mut chosen, k, k.name());
        }
    });
    if chosen != kind {
        fields.actions.push(Action::SetPole(PoleChange::Torque(chosen)));
    }
    let rate = -MAX_RATE..=MAX_RATE;
    match *law {
        TorqueLaw::None => {}
        TorqueLaw::Constant { torque } => {
            fields.add(ui, "τ", "model.pole.torque.torque", torque, -1e4..=1e4, " N·m");
        }
        TorqueLaw::SpeedControl { gain, target } => {
            fields.add(ui, "gain", "model.pole.torque.gain", gain, -1e4..=1e4, " N·m·s");
            fields.add(ui, "target Ω", "model.pole.torque.target", target, rate, " rad/s");
        }
        TorqueLaw::DcMotor { stall_torque, free_speed } => {
            fields.add(ui, "stall torque", "model.pole.torque.stall_torque", stall_torque, -1e4..=1e4, " N·m");
            fields.add(ui, "free speed", "model.pole.torque.free_speed", free_speed, rate, " rad/s");
        }
    }
}
