//! The 3-D view: the animation's scene ([`rotpend_render::scene::Scene`], built once per frame)
//! painted with egui, the ghost and a "paused" note added, and with dry friction a ring around
//! each hinge that sticks. Drag to orbit, scroll to zoom; while paused, drag a joint to set the
//! start.

use eframe::egui::{self, Color32, Pos2, Stroke};
use rotpend_core::model::{Contact, Point3, State};
use rotpend_render::camera::Camera;
use rotpend_render::scene::{FrameContent, Geometry, Overlay, Scene, ViewFrame, ViewSpec};

use crate::action::{Action, Session};
use crate::simulation::LiveSim;

/// Seconds of trail drawn behind the tip.
const TRAIL_SECS: f64 = 2.0;
/// Pixels within which a press grabs a joint.
const GRAB_RADIUS: f32 = 16.0;
/// Radians of orbit per pixel dragged.
const ORBIT_PER_PX: f64 = 0.01;
/// Highest and lowest camera elevation, rad.
const MAX_ELEVATION: f64 = 1.4;
/// The note shown while paused.
const PAUSED_NOTE: &str = "paused: drag a joint to set the start";
/// Colour of the ring around a stuck hinge (hinge 1's stuck shading in the rates plot, opaque).
pub const STUCK_COLOR: Color32 = Color32::from_rgb(220, 50, 32);
/// The ring's radius over the joint ball's, and its width, px.
const STUCK_RING_SCALE: f64 = 1.7;
const STUCK_RING_WIDTH: f32 = 2.5;

/// Which link a drag is setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Grab {
    Link1,
    Link2,
}

/// The view's camera: the panel's own state.
pub struct View3d {
    frame: ViewFrame,
    azimuth: f64,
    elevation: f64,
    zoom: f64,
    grab: Option<Grab>,
    /// Shown in the top-right corner: the scenario's name.
    title: String,
}

fn to_screen(origin: Pos2, camera: &Camera, p: Point3) -> Pos2 {
    let q = camera.project(p);
    Pos2::new(origin.x + q.x as f32, origin.y + q.y as f32)
}

/// The angle of link `which` that puts its end (the middle joint for link 1, the tip for link 2)
/// nearest the pointer on screen with the pole at `pole_angle`, the other angle held: a search
/// over 720 angles.
fn angle_under_pointer(scene: &Scene, origin: Pos2, pole_angle: f64, s: &State, which: Grab, pointer: Pos2) -> f64 {
    let distance = |th: f64| {
        let mut trial = *s;
        match which {
            Grab::Link1 => trial.theta1 = th,
            Grab::Link2 => trial.theta2 = th,
        }
        let x = scene.view_positions(pole_angle, &trial);
        to_screen(origin, scene.camera(), if which == Grab::Link1 { x.hinge2 } else { x.tip }).distance(pointer)
    };
    (0..720)
        .map(|k| -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / 720.0)
        .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
        .unwrap_or(0.0)
}

/// Screen centre and radius, px, of a ring around each stuck hinge of `contact`: hinge 1 (pole–
/// link 1) at the top joint, hinge 2 (link 1–link 2) at the middle one; a little wider than the
/// joint's ball at its depth.
fn stuck_rings(
    scene: &Scene,
    model: &rotpend_core::model::Model,
    origin: Pos2,
    pole_angle: f64,
    s: &State,
    contact: Contact,
) -> Vec<(Pos2, f32)> {
    let pos = scene.view_positions(pole_angle, s);
    let joint = Geometry::of(model).joint_radius;
    [pos.hinge1, pos.hinge2]
        .into_iter()
        .enumerate()
        .filter(|(k, _)| contact.is_stuck(*k))
        .map(|(_, p)| {
            let depth = scene.camera().project(p).depth;
            let radius = STUCK_RING_SCALE * scene.camera().scale(joint, depth);
            (to_screen(origin, scene.camera(), p), radius as f32)
        })
        .collect()
}

impl View3d {
    /// A view from `frame`'s default camera, titled `title`.
    pub fn new(frame: ViewFrame, title: &str) -> Self {
        let (azimuth, elevation) = frame.default_camera();
        Self { frame, azimuth, elevation, zoom: 1.0, grab: None, title: title.to_string() }
    }

    /// The frame the camera is fixed in.
    pub fn frame(&self) -> ViewFrame {
        self.frame
    }

    /// Looks from `frame` with its default camera.
    pub fn set_frame(&mut self, frame: ViewFrame) {
        (self.azimuth, self.elevation) = frame.default_camera();
        self.frame = frame;
    }

    /// Shows `title` in the corner.
    pub fn set_title(&mut self, title: &str) {
        self.title = title.to_string();
    }

    /// The scene seen by this camera in a `rect` of the screen.
    fn scene(&self, sim: &LiveSim, rect: egui::Rect) -> Scene {
        let view = ViewSpec {
            frame: self.frame,
            azimuth: self.azimuth,
            elevation: self.elevation,
            width: rect.width().max(1.0) as u32,
            height: rect.height().max(1.0) as u32,
        };
        Scene::new(sim.model().clone(), view, &self.title).with_zoom(self.zoom)
    }

    /// Draws the view and handles its mouse input; returns a new start when a joint is dragged.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &LiveSim, session: &Session) -> Vec<Action> {
        let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::click_and_drag());
        let rect = response.rect;
        let before = self.scene(sim, rect);
        let actions = self.input(ui, &response, &before, sim, session);
        // The camera may have moved.
        let scene = self.scene(sim, rect);
        let t = sim.t();
        // Every other history sample (60 per simulated second) is plenty for a smooth trail.
        let trail: Vec<Point3> = sim
            .history()
            .iter()
            .filter(|h| h.t >= t - TRAIL_SECS)
            .step_by(2)
            .map(|h| scene.view_positions(h.pole_angle, &h.state).tip)
            .collect();
        let overlay = Overlay { t, pole_angle: sim.pole_angle(), pole_rate: sim.pole_rate(), jacobi: sim.jacobi() };
        let content = FrameContent {
            ghost: sim.ghost_state(),
            note: (!session.playing).then_some(PAUSED_NOTE),
            ..FrameContent::new(sim.state(), overlay, &trail)
        };
        crate::paint_egui::paint(&painter, rect.min, rect.width(), &scene.build(&content));
        if let Some(contact) = sim.contact() {
            for (centre, radius) in stuck_rings(&scene, sim.model(), rect.min, sim.pole_angle(), &sim.state(), contact)
            {
                painter.circle_stroke(centre, radius, Stroke::new(STUCK_RING_WIDTH, STUCK_COLOR));
                painter.text(
                    centre + egui::vec2(radius + 3.0, 0.0),
                    egui::Align2::LEFT_CENTER,
                    "stuck",
                    egui::FontId::proportional(12.0),
                    STUCK_COLOR,
                );
            }
        }
        actions
    }

    /// Grab a joint (paused), else orbit; scroll zooms.
    fn input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        scene: &Scene,
        sim: &LiveSim,
        session: &Session,
    ) -> Vec<Action> {
        let origin = response.rect.min;
        let (phi, state) = (sim.pole_angle(), sim.state());
        let mut actions = Vec::new();
        if response.drag_started() {
            self.grab = None;
            if !session.playing
                && let Some(p) = response.interact_pointer_pos()
            {
                let pos = scene.view_positions(phi, &state);
                let near = |q: Point3| to_screen(origin, scene.camera(), q).distance(p) < GRAB_RADIUS;
                self.grab = if near(pos.tip) {
                    Some(Grab::Link2)
                } else if near(pos.hinge2) {
                    Some(Grab::Link1)
                } else {
                    None
                };
            }
        }
        if response.dragged() {
            match (self.grab, response.interact_pointer_pos()) {
                (Some(which), Some(p)) => {
                    let mut s = State { theta1_dot: 0.0, theta2_dot: 0.0, ..state };
                    let best = angle_under_pointer(scene, origin, phi, &s, which, p);
                    match which {
                        Grab::Link1 => s.theta1 = best,
                        Grab::Link2 => s.theta2 = best,
                    }
                    actions.push(Action::StartFrom(s));
                }
                _ => {
                    let d = response.drag_delta();
                    self.azimuth -= d.x as f64 * ORBIT_PER_PX;
                    self.elevation = (self.elevation + d.y as f64 * ORBIT_PER_PX).clamp(-MAX_ELEVATION, MAX_ELEVATION);
                }
            }
        }
        if response.drag_stopped() {
            self.grab = None;
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y) as f64;
            self.zoom = (self.zoom * (scroll * 0.002).exp()).clamp(0.3, 5.0);
        }
        actions
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::ModelParams;

    #[test]
    fn dragging_a_joint_picks_the_angle_under_the_pointer() {
        let model = ModelParams { pole_rate: 2.0, ..ModelParams::default() }.validate().unwrap();
        let origin = Pos2::new(300.0, 0.0);
        for frame in [ViewFrame::World, ViewFrame::Pole] {
            let (azimuth, elevation) = frame.default_camera();
            let view = ViewSpec { frame, azimuth, elevation, width: 500, height: 800 };
            let scene = Scene::new(model.clone(), view, "test");
            let t = 0.8;
            let wanted = State { theta1: 0.9, theta2: -1.3, ..State::default() };
            let x = scene.view_positions(2.0 * t, &wanted);
            let start = State { theta1: 0.2, theta2: 0.4, ..State::default() };
            let at = |p: Point3| to_screen(origin, scene.camera(), p);
            let th1 = angle_under_pointer(&scene, origin, 2.0 * t, &start, Grab::Link1, at(x.hinge2));
            assert!((th1 - 0.9).abs() < 0.01, "{frame:?}: θ1 = {th1}");
            let held = State { theta1: 0.9, ..start };
            let th2 = angle_under_pointer(&scene, origin, 2.0 * t, &held, Grab::Link2, at(x.tip));
            assert!((th2 + 1.3).abs() < 0.01, "{frame:?}: θ2 = {th2}");
        }
    }
}
