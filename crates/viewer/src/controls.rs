//! The left panel: playback, presets, parameters, the start, equilibria, saving and recording.

use eframe::egui;
use rotpend_app::render::scene::ViewFrame;
use rotpend_app::render::video::{self, VideoFormat, VideoOptions};
use rotpend_app::scenario::{self, PRESETS, Preset, Scenario, Source};
use rotpend_core::model::{Damping, Link, ModelParams, State};

use crate::app::ViewerApp;
use crate::simulation::{GHOST_OFFSET, LiveSim};

/// Perturbation of a start placed on an equilibrium, rad.
const EQUILIBRIUM_KICK: f64 = 1e-3;
/// rad/s per rpm.
const RPM: f64 = std::f64::consts::PI / 30.0;

/// The values the panel edits.
pub struct Controls {
    params: ModelParams,
    start: State,
    preset: u8,
    ghost_offset: f64,
    chosen_equilibrium: usize,
    save_path: String,
    gif_path: String,
}

impl Controls {
    pub fn new(s: &Scenario) -> Self {
        let preset = PRESETS.iter().find(|p| p.name() == s.name).map_or(0, |p| p.number);
        Self {
            params: s.params,
            start: s.initial,
            preset,
            ghost_offset: GHOST_OFFSET,
            chosen_equilibrium: 0,
            save_path: format!("out/{}-viewer.toml", s.name),
            gif_path: format!("out/{}-viewer.gif", s.name),
        }
    }
}

fn number(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut f64,
    speed: f64,
    range: std::ops::RangeInclusive<f64>,
    unit: &str,
) {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(value).speed(speed).range(range).suffix(unit).max_decimals(6));
    });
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

fn load_preset(app: &mut ViewerApp, n: u8) {
    match Preset::get(n).map_err(anyhow::Error::msg).and_then(|p| scenario::load(&Source::Preset(p), &[])) {
        Ok(s) => match LiveSim::new(&s) {
            Ok(sim) => {
                app.sim = sim;
                app.start = s.initial;
                app.controls = Controls::new(&s);
                app.base = s;
                app.status = format!("loaded preset {n}");
            }
            Err(e) => app.status = e.to_string(),
        },
        Err(e) => app.status = e.to_string(),
    }
}

/// Draws the panel and applies what changed.
pub fn ui(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.heading("rotpend");
    ui.label(format!("t = {:.2} s   h = {:.6} J", app.sim.t(), app.sim.energies().jacobi));
    ui.horizontal(|ui| {
        if ui.button(if app.playing { "pause" } else { "play" }).clicked() {
            app.playing = !app.playing;
        }
        if ui.button("step").on_hover_text("advance 1/60 s").clicked() {
            let was = app.playing;
            app.playing = true;
            app.tick(1.0 / 60.0 / app.speed);
            app.playing = was && app.playing;
        }
        if ui.button("reset").clicked() {
            app.sim.reset(app.start);
        }
    });
    ui.add(egui::Slider::new(&mut app.speed, 0.05..=8.0).logarithmic(true).text("speed ×"));

    let mut preset = app.controls.preset;
    egui::ComboBox::from_label("preset")
        .selected_text(if preset == 0 { "custom".to_string() } else { format!("report-{preset:02}") })
        .show_ui(ui, |ui| {
            for p in &PRESETS {
                ui.selectable_value(&mut preset, p.number, p.describe());
            }
        });
    if preset != app.controls.preset && preset != 0 {
        load_preset(app, preset);
        return;
    }

    ui.separator();
    ui.horizontal(|ui| {
        ui.label("view");
        ui.radio_value(&mut app.view.frame, ViewFrame::World, "world");
        ui.radio_value(&mut app.view.frame, ViewFrame::Pole, "pole");
    });
    let mut ghost = app.sim.has_ghost();
    ui.horizontal(|ui| {
        ui.checkbox(&mut ghost, "ghost");
        ui.add(egui::DragValue::new(&mut app.controls.ghost_offset).speed(1e-10).range(1e-15..=0.1).suffix(" rad"));
    });
    if ghost != app.sim.has_ghost() {
        if ghost { app.sim.enable_ghost(app.controls.ghost_offset) } else { app.sim.disable_ghost() }
    }

    ui.separator();
    ui.label("model (changes apply at once)");
    let c = &mut app.controls;
    let mut rate = c.params.pole_rate;
    ui.add(egui::Slider::new(&mut rate, -15.0..=15.0).text("Ω rad/s"));
    ui.label(format!("  = {:.2} rpm", rate / RPM));
    c.params.pole_rate = rate;
    number(ui, "g", &mut c.params.g, 0.01, 0.0..=100.0, " m/s²");
    let mut kind = c.params.damping.kind();
    egui::ComboBox::from_label("damping").selected_text(kind).show_ui(ui, |ui| {
        for k in ["absolute", "joint", "matrix"] {
            ui.selectable_value(&mut kind, k, k);
        }
    });
    let d = c.params.damping.matrix();
    if kind != c.params.damping.kind() {
        c.params.damping = match kind {
            "joint" => Damping::Joint { c1: d[0][0], c2: d[1][1] },
            "matrix" => Damping::Matrix(d),
            _ => Damping::Absolute { c1: d[0][0], c2: d[1][1], c12: 0.0 },
        };
    }
    match &mut c.params.damping {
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
    link_ui(ui, "link 1", &mut c.params.link1);
    link_ui(ui, "link 2", &mut c.params.link2);
    if c.params != *app.sim.params() {
        match app.sim.set_params(c.params) {
            Ok(()) => app.status = format!("parameters changed at t = {:.2} s", app.sim.t()),
            Err(e) => app.status = format!("not applied: model.{e}"),
        }
    }

    ui.separator();
    ui.label("start (reset to apply; or drag a link while paused)");
    let c = &mut app.controls;
    let mut deg1 = c.start.theta1.to_degrees();
    let mut deg2 = c.start.theta2.to_degrees();
    ui.add(egui::Slider::new(&mut deg1, -180.0..=180.0).text("θ₁ °"));
    ui.add(egui::Slider::new(&mut deg2, -180.0..=180.0).text("θ₂ °"));
    if (deg1 - c.start.theta1.to_degrees()).abs() > 1e-12 {
        c.start.theta1 = deg1.to_radians();
    }
    if (deg2 - c.start.theta2.to_degrees()).abs() > 1e-12 {
        c.start.theta2 = deg2.to_radians();
    }
    number(ui, "dθ₁/dt", &mut c.start.theta1_dot, 0.01, -100.0..=100.0, " rad/s");
    number(ui, "dθ₂/dt", &mut c.start.theta2_dot, 0.01, -100.0..=100.0, " rad/s");
    if ui.button("start from here").clicked() {
        app.start = c.start;
        app.sim.reset(app.start);
    }

    ui.separator();
    let eqs = app.sim.equilibria().to_vec();
    ui.label(format!("{} equilibria at these parameters", eqs.len()));
    let chosen = app.controls.chosen_equilibrium.min(eqs.len().saturating_sub(1));
    egui::ComboBox::from_label("equilibrium")
        .selected_text(
            eqs.get(chosen)
                .map_or("—".to_string(), |e| format!("({:.3}, {:.3}) {}", e.theta1, e.theta2, e.kind.name())),
        )
        .show_ui(ui, |ui| {
            for (i, e) in eqs.iter().enumerate() {
                ui.selectable_value(
                    &mut app.controls.chosen_equilibrium,
                    i,
                    format!("({:.4}, {:.4}) {}", e.theta1, e.theta2, e.kind.name()),
                );
            }
        });
    if ui.button(format!("start there (+{EQUILIBRIUM_KICK} rad)")).clicked()
        && let Some(e) = eqs.get(chosen)
    {
        app.start = State { theta1: e.theta1 + EQUILIBRIUM_KICK, theta2: e.theta2, theta1_dot: 0.0, theta2_dot: 0.0 };
        app.controls.start = app.start;
        app.sim.reset(app.start);
    }

    ui.separator();
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut app.controls.save_path);
    });
    if ui.button("save scenario (TOML)").clicked() {
        app.status = save(app);
    }
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut app.controls.gif_path);
    });
    let recording = app.recording.is_some();
    if ui.button(if recording { "stop recording, write GIF" } else { "record GIF" }).clicked() {
        if let Some(frames) = app.recording.take() {
            app.status = write_recording(app, &frames);
        } else {
            app.recording = Some(Vec::new());
            app.status = "recording…".into();
        }
    }
    ui.separator();
    ui.label(&app.status);
}

/// Writes the current setup; `rotpend run FILE` reproduces the segment since the last reset or
/// parameter change.
fn save(app: &ViewerApp) -> String {
    let name = std::path::Path::new(&app.controls.save_path)
        .file_stem()
        .map_or("viewer".into(), |s| s.to_string_lossy().into_owned());
    let s = app.sim.to_scenario(&name, &app.base);
    let text = match s.to_toml() {
        Ok(t) => t,
        Err(e) => return format!("not saved: {e}"),
    };
    let path = std::path::Path::new(&app.controls.save_path);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
        && let Err(e) = std::fs::create_dir_all(dir)
    {
        return format!("not saved: {}: {e}", dir.display());
    }
    match std::fs::write(path, text) {
        Ok(()) => format!("saved {} (rotpend run {} reproduces it)", path.display(), path.display()),
        Err(e) => format!("not saved: {}: {e}", path.display()),
    }
}

fn write_recording(app: &ViewerApp, frames: &[(f64, State)]) -> String {
    if frames.len() < 2 {
        return "nothing recorded".into();
    }
    // Playback at 30 fps: keep frames nearest to each 1/30 s of wall time.
    let span = frames[frames.len() - 1].0 - frames[0].0;
    let fps = 30.0;
    let wanted = ((span / app.speed * fps).floor() as usize).max(1) + 1;
    let picked: Vec<(f64, State)> =
        (0..wanted).map(|k| frames[(k * (frames.len() - 1)) / (wanted - 1).max(1)]).collect();
    let opts = VideoOptions {
        format: VideoFormat::Gif,
        view: app.view.frame,
        fps,
        speed: app.speed,
        ..VideoOptions::default()
    };
    let path = std::path::Path::new(&app.controls.gif_path);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        let _ = std::fs::create_dir_all(dir);
    }
    match video::write_gif(app.sim.model(), &app.base.name, &picked, &opts, path) {
        Ok(info) => format!("wrote {} ({} frames)", path.display(), info.frames),
        Err(e) => format!("not written: {e}"),
    }
}
