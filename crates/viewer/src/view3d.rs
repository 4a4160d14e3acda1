//! The 3-D view, painted with egui: the same scene as the animation (pole with its marker, floor
//! and shadows, rods and joints in depth order, the tip's trail, the ghost), seen through the
//! animation's camera. Drag to orbit, scroll to zoom; while paused, drag a joint to set the start.

use eframe::egui::{self, Color32, Pos2, Stroke};
use rotpend_app::render::camera::Camera;
use rotpend_app::render::scene::{self, Geometry, ViewFrame, camera_framing, view_angles, view_positions};
use rotpend_core::model::{Model, Point3, Positions, State};

use crate::app::ViewerApp;

/// Seconds of trail drawn behind the tip.
const TRAIL_SECS: f64 = 2.0;
/// Pixels within which a press grabs a joint.
const GRAB_RADIUS: f32 = 16.0;

/// Which link a drag is setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Grab {
    Link1,
    Link2,
}

/// Camera state of the view.
pub struct View3d {
    /// Frame the camera is fixed in.
    pub frame: ViewFrame,
    azimuth: f64,
    elevation: f64,
    zoom: f64,
    grab: Option<Grab>,
    shown_frame: ViewFrame,
}

impl View3d {
    pub fn new(frame: ViewFrame) -> Self {
        let (azimuth, elevation) = Self::default_camera(frame);
        Self { frame, azimuth, elevation, zoom: 1.0, grab: None, shown_frame: frame }
    }

    /// The animation's default camera for a view: the pole view looks along the swing plane's
    /// normal.
    fn default_camera(frame: ViewFrame) -> (f64, f64) {
        match frame {
            ViewFrame::World => (35f64.to_radians(), 16f64.to_radians()),
            ViewFrame::Pole => (0.0, 10f64.to_radians()),
        }
    }
}

/// A colour of the animation's scene.
fn color(c: [u8; 3]) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

fn to_screen(rect: egui::Rect, camera: &Camera, p: Point3) -> (Pos2, f64) {
    let q = camera.project(p);
    (Pos2::new(rect.min.x + q.x as f32, rect.min.y + q.y as f32), q.depth)
}

enum Solid {
    Rod(Point3, Point3, f64, Color32),
    Ball(Point3, f64, Color32),
}

/// The angle of link `which` that puts its end (the middle joint for link 1, the tip for link 2)
/// nearest the pointer on screen, the other angle held: a search over 720 angles.
#[allow(clippy::too_many_arguments)]
fn angle_under_pointer(
    model: &Model,
    frame: ViewFrame,
    t: f64,
    s: &State,
    camera: &Camera,
    rect: egui::Rect,
    which: Grab,
    pointer: Pos2,
) -> f64 {
    let distance = |th: f64| {
        let mut trial = *s;
        match which {
            Grab::Link1 => trial.theta1 = th,
            Grab::Link2 => trial.theta2 = th,
        }
        let x = view_positions(model, frame, t, &trial);
        to_screen(rect, camera, if which == Grab::Link1 { x.hinge2 } else { x.tip }).0.distance(pointer)
    };
    (0..720)
        .map(|k| -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / 720.0)
        .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
        .unwrap_or(0.0)
}

/// Draws the view and handles its mouse input.
pub fn ui(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let size = ui.available_size();
    let (response, painter) = ui.allocate_painter(size, egui::Sense::click_and_drag());
    let rect = response.rect;
    let model = *app.sim.model();
    let v = &mut app.view;
    if v.frame != v.shown_frame {
        (v.azimuth, v.elevation) = View3d::default_camera(v.frame);
        v.shown_frame = v.frame;
    }
    // The pole view faces the swing plane unless the user orbits away. The framing is made for a
    // square picture; a narrow view moves the camera back so the swinging links still fit across.
    let (target, distance) = camera_framing(&model);
    let fit = (rect.height() / rect.width().max(1.0)).max(1.0) as f64;
    let camera = Camera::orbit(
        target,
        fit * distance / v.zoom,
        v.azimuth,
        v.elevation,
        rect.width().max(1.0) as u32,
        rect.height().max(1.0) as u32,
    );
    let t = app.sim.t();
    let state = app.sim.state();
    let pos = view_positions(&model, v.frame, t, &state);

    // Input: grab a joint (paused), else orbit; scroll zooms.
    if response.drag_started() {
        v.grab = None;
        if !app.playing
            && let Some(p) = response.interact_pointer_pos()
        {
            let near = |q: Point3| to_screen(rect, &camera, q).0.distance(p) < GRAB_RADIUS;
            v.grab = if near(pos.tip) {
                Some(Grab::Link2)
            } else if near(pos.hinge2) {
                Some(Grab::Link1)
            } else {
                None
            };
        }
    }
    if response.dragged() {
        match (v.grab, response.interact_pointer_pos()) {
            (Some(which), Some(p)) => {
                let mut s = State { theta1_dot: 0.0, theta2_dot: 0.0, ..state };
                let best = angle_under_pointer(&model, v.frame, t, &s, &camera, rect, which, p);
                match which {
                    Grab::Link1 => s.theta1 = best,
                    Grab::Link2 => s.theta2 = best,
                }
                app.start = s;
                app.sim.reset(s);
                app.status = format!("start set to θ = ({:.4}, {:.4}) rad", s.theta1, s.theta2);
            }
            _ => {
                let d = response.drag_delta();
                v.azimuth -= d.x as f64 * 0.01;
                v.elevation = (v.elevation + d.y as f64 * 0.01).clamp(-1.4, 1.4);
            }
        }
    }
    if response.drag_stopped() {
        v.grab = None;
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y) as f64;
        v.zoom = (v.zoom * (scroll * 0.002).exp()).clamp(0.3, 5.0);
    }

    draw(&painter, rect, &camera, app, &pos);
}

fn draw(painter: &egui::Painter, rect: egui::Rect, camera: &Camera, app: &ViewerApp, pos: &Positions) {
    let model = app.sim.model();
    let frame = app.view.frame;
    let t = app.sim.t();
    let g = Geometry::of(model);
    let (floor_z, half) = (g.floor_z, g.floor_half);
    let scr = |q: Point3| to_screen(rect, camera, q);
    painter.rect_filled(rect, 0.0, Color32::from_rgb(226, 234, 242));

    // Floor, turned by the floor angle of this view.
    let (pole_angle, floor_angle) = view_angles(model, frame, t);
    let (sa, ca) = floor_angle.sin_cos();
    let at = |u: f64, w: f64| Point3 { x: ca * u - sa * w, y: sa * u + ca * w, z: floor_z };
    let corners: Vec<Pos2> =
        [(-half, -half), (half, -half), (half, half), (-half, half)].iter().map(|&(u, w)| scr(at(u, w)).0).collect();
    painter.add(egui::Shape::convex_polygon(corners, color(scene::FLOOR), Stroke::NONE));
    let grid = Stroke::new(1.0, color(scene::GRID));
    for i in 0..=12 {
        let u = -half + 2.0 * half * i as f64 / 12.0;
        painter.line_segment([scr(at(u, -half)).0, scr(at(u, half)).0], grid);
        painter.line_segment([scr(at(-half, u)).0, scr(at(half, u)).0], grid);
    }
    // Shadows.
    let floor = |q: Point3| Point3 { z: floor_z, ..q };
    let shadow =
        Stroke::new(camera.scale(2.0 * g.rod_radius, scr(floor(pos.hinge2)).1) as f32, Color32::from_black_alpha(60));
    painter.line_segment([scr(floor(pos.hinge1)).0, scr(floor(pos.hinge2)).0], shadow);
    painter.line_segment([scr(floor(pos.hinge2)).0, scr(floor(pos.tip)).0], shadow);

    // Trail of the tip.
    let history = app.sim.history();
    let since = t - TRAIL_SECS;
    // Every other history sample (60 per simulated second) is plenty for a smooth trail.
    let trail: Vec<(f64, Pos2)> = history
        .iter()
        .filter(|h| h.t >= since)
        .step_by(2)
        .map(|h| (h.t, scr(view_positions(model, frame, h.t, &h.state).tip).0))
        .collect();
    for w in trail.windows(2) {
        let age = ((t - w[1].0) / TRAIL_SECS).clamp(0.0, 1.0);
        let alpha = (230.0 * (1.0 - age)) as u8;
        painter.line_segment(
            [w[0].1, w[1].1],
            Stroke::new(2.0, Color32::from_rgba_unmultiplied(scene::TRAIL[0], scene::TRAIL[1], scene::TRAIL[2], alpha)),
        );
    }

    // Ghost, translucent, behind the solids.
    if let Some(gs) = app.sim.ghost_state() {
        let gp = view_positions(model, frame, t, &gs);
        let ghost = Stroke::new(
            camera.scale(2.0 * g.rod_radius, scr(gp.hinge2).1) as f32,
            Color32::from_rgba_unmultiplied(90, 90, 90, 90),
        );
        painter.line_segment([scr(gp.hinge1).0, scr(gp.hinge2).0], ghost);
        painter.line_segment([scr(gp.hinge2).0, scr(gp.tip).0], ghost);
        let [r, gr, b] = scene::BOB;
        painter.circle_filled(
            scr(gp.tip).0,
            camera.scale(g.bob_radius, scr(gp.tip).1) as f32,
            Color32::from_rgba_unmultiplied(r, gr, b, 80),
        );
    }

    // Solids, far to near.
    let (s, c) = pole_angle.sin_cos();
    let marker_a = Point3 { x: 0.0, y: 0.0, z: 0.7 * g.pole_top };
    let marker_b = Point3 { x: -s * g.marker_length, y: c * g.marker_length, z: 0.7 * g.pole_top };
    let mut solids = [
        Solid::Rod(
            Point3 { z: g.pole_top, ..Point3::default() },
            Point3 { z: floor_z, ..Point3::default() },
            g.pole_radius,
            color(scene::POLE),
        ),
        Solid::Rod(marker_a, marker_b, 0.45 * g.pole_radius, color(scene::MARKER)),
        Solid::Ball(marker_b, 0.8 * g.pole_radius, color(scene::MARKER)),
        Solid::Rod(pos.hinge1, pos.hinge2, g.rod_radius, color(scene::ROD1)),
        Solid::Rod(pos.hinge2, pos.tip, g.rod_radius, color(scene::ROD2)),
        Solid::Ball(pos.hinge1, g.joint_radius, color(scene::JOINT)),
        Solid::Ball(pos.hinge2, g.joint_radius, color(scene::JOINT)),
        Solid::Ball(pos.tip, g.bob_radius, color(scene::BOB)),
    ];
    let depth = |x: &Solid| match x {
        Solid::Rod(a, b, ..) => 0.5 * (scr(*a).1 + scr(*b).1),
        Solid::Ball(a, ..) => scr(*a).1 - 1e-9,
    };
    solids.sort_by(|a, b| depth(b).total_cmp(&depth(a)));
    for solid in &solids {
        match *solid {
            Solid::Rod(a, b, r, tint) => {
                let (pa, da) = scr(a);
                let (pb, db) = scr(b);
                let w = camera.scale(2.0 * r, 0.5 * (da + db)) as f32;
                painter.line_segment([pa, pb], Stroke::new(w, tint.gamma_multiply(0.75)));
                painter.line_segment([pa, pb], Stroke::new(w * 0.45, tint));
            }
            Solid::Ball(a, r, tint) => {
                let (pa, da) = scr(a);
                let rr = camera.scale(r, da) as f32;
                painter.circle_filled(pa, rr, tint.gamma_multiply(0.7));
                painter.circle_filled(pa - egui::vec2(0.2 * rr, 0.2 * rr), rr * 0.72, tint);
                painter.circle_filled(pa - egui::vec2(0.38 * rr, 0.38 * rr), rr * 0.22, Color32::from_white_alpha(150));
            }
        }
    }

    // Overlay.
    let st = app.sim.state();
    let text = format!(
        "t = {:.2} s\nΩ = {:.4} rad/s\nθ₁ = {:+.1}°  θ₂ = {:+.1}°\nh = {:.6} J\n{} view{}",
        t,
        model.pole_rate(),
        st.theta1.to_degrees(),
        st.theta2.to_degrees(),
        app.sim.energies().jacobi,
        if frame == ViewFrame::World { "world" } else { "pole" },
        if app.playing { "" } else { "  (paused: drag a joint to set the start)" }
    );
    painter.text(
        rect.min + egui::vec2(10.0, 10.0),
        egui::Align2::LEFT_TOP,
        text,
        egui::FontId::proportional(15.0),
        Color32::from_rgb(30, 30, 36),
    );
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::ModelParams;

    #[test]
    fn dragging_a_joint_picks_the_angle_under_the_pointer() {
        let model = ModelParams { pole_rate: 2.0, ..ModelParams::default() }.validate().unwrap();
        let rect = egui::Rect::from_min_size(Pos2::new(300.0, 0.0), egui::vec2(500.0, 800.0));
        for frame in [ViewFrame::World, ViewFrame::Pole] {
            let (az, el) = View3d::default_camera(frame);
            let (target, d) = camera_framing(&model);
            let camera = Camera::orbit(target, d, az, el, 500, 800);
            let t = 0.8;
            let wanted = State { theta1: 0.9, theta2: -1.3, ..State::default() };
            let x = view_positions(&model, frame, t, &wanted);
            let start = State { theta1: 0.2, theta2: 0.4, ..State::default() };
            let th1 = angle_under_pointer(
                &model,
                frame,
                t,
                &start,
                &camera,
                rect,
                Grab::Link1,
                to_screen(rect, &camera, x.hinge2).0,
            );
            assert!((th1 - 0.9).abs() < 0.01, "{frame:?}: θ1 = {th1}");
            let held = State { theta1: 0.9, ..start };
            let th2 = angle_under_pointer(
                &model,
                frame,
                t,
                &held,
                &camera,
                rect,
                Grab::Link2,
                to_screen(rect, &camera, x.tip).0,
            );
            assert!((th2 + 1.3).abs() < 0.01, "{frame:?}: θ2 = {th2}");
        }
    }
}
