//! The 3-D scene of one frame: floor with grid, shadows, the spinning pole with its marker, the
//! shaded rods and round joints in depth order, the tip's fading trail, and the overlay.
//!
//! Geometry comes from the core's kinematics ([`Model::positions_at_pole_angle`]), the one
//! source of truth for where the links are.

use rotpend_core::model::{Model, Point3, Positions, State};
use tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Paint, PathBuilder, Pixmap, Point, RadialGradient, Shader,
    SpreadMode, Stroke, Transform,
};

use super::camera::{Camera, Projected};
use super::text::TextRenderer;

/// Which frame the camera is fixed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewFrame {
    /// Fixed camera; the pole turns.
    World,
    /// The camera turns with the pole: the swing plane faces the viewer.
    Pole,
}

/// How to look at the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewSpec {
    /// Frame the camera is fixed in.
    pub frame: ViewFrame,
    /// Camera azimuth, rad (from +x towards +y of that frame).
    pub azimuth: f64,
    /// Camera elevation above the horizontal, rad.
    pub elevation: f64,
    /// Image size, px.
    pub width: u32,
    /// Image size, px.
    pub height: u32,
}

pub const ROD1: [u8; 3] = [52, 101, 164];
pub const ROD2: [u8; 3] = [222, 120, 30];
pub const BOB: [u8; 3] = [196, 36, 36];
pub const JOINT: [u8; 3] = [70, 70, 78];
pub const POLE: [u8; 3] = [150, 152, 162];
pub const MARKER: [u8; 3] = [142, 68, 173];
pub const FLOOR: [u8; 3] = [226, 222, 212];
pub const GRID: [u8; 3] = [186, 181, 170];
const SKY_TOP: [u8; 3] = [196, 210, 228];
const SKY_BOTTOM: [u8; 3] = [238, 240, 244];
pub const TRAIL: [u8; 3] = [196, 36, 36];
pub const INK: [u8; 3] = [30, 30, 36];

fn rgb(c: [u8; 3], alpha: f32) -> Color {
    Color::from_rgba8(c[0], c[1], c[2], (alpha.clamp(0.0, 1.0) * 255.0) as u8)
}

fn shade(c: [u8; 3], f: f32) -> [u8; 3] {
    let m = |v: u8| {
        let v = v as f32;
        (if f >= 1.0 { v + (255.0 - v) * (f - 1.0) } else { v * f }).clamp(0.0, 255.0) as u8
    };
    [m(c[0]), m(c[1]), m(c[2])]
}

/// Landmark positions at time `t` in the frame a camera is fixed in: the world (the pole turned
/// by Ω t) or the pole's own frame.
pub fn view_positions(model: &Model, frame: ViewFrame, t: f64, s: &State) -> Positions {
    match frame {
        ViewFrame::World => model.positions(t, s),
        ViewFrame::Pole => model.positions_at_pole_angle(0.0, s),
    }
}

/// Angle of the pole (its marker) and of the floor in a view frame at time `t`, rad.
pub fn view_angles(model: &Model, frame: ViewFrame, t: f64) -> (f64, f64) {
    let phi = model.pole_rate() * t;
    match frame {
        ViewFrame::World => (phi, 0.0),
        ViewFrame::Pole => (0.0, -phi),
    }
}

/// The camera target and distance that frame a pendulum of reach `L = l1 + l2`, m.
pub fn camera_framing(model: &Model) -> (Point3, f64) {
    let p = model.params();
    let reach = p.link1.l + p.link2.l;
    (Point3 { x: 0.0, y: 0.0, z: -0.42 * reach }, 3.6 * reach)
}

/// Colours of the small objects, with their shading, for the animation's palette.
pub fn key_colors() -> Vec<[u8; 3]> {
    let mut out = Vec::new();
    for c in [ROD1, ROD2, BOB, JOINT, MARKER, POLE] {
        for f in [0.45, 0.8, 1.0, 1.35, 1.6] {
            out.push(shade(c, f));
        }
    }
    out.push(INK);
    out
}

/// Sizes of the scene, m, scaled to the pendulum's reach `L = l1 + l2`: shared by the
/// animation and the viewer.
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    /// Radius of the links' rods.
    pub rod_radius: f64,
    /// Radius of the hinges' balls.
    pub joint_radius: f64,
    /// Radius of the tip's bob.
    pub bob_radius: f64,
    /// Radius of the pole.
    pub pole_radius: f64,
    /// Height of the pole's top above the top hinge.
    pub pole_top: f64,
    /// Height of the floor.
    pub floor_z: f64,
    /// Half the floor's side.
    pub floor_half: f64,
    /// Length of the marker arm that shows the pole turning.
    pub marker_length: f64,
}

impl Geometry {
    /// The sizes for a model.
    pub fn of(model: &Model) -> Self {
        let p = model.params();
        Self::for_reach(p.link1.l + p.link2.l)
    }

    fn for_reach(reach: f64) -> Self {
        Self {
            rod_radius: 0.028 * reach,
            joint_radius: 0.042 * reach,
            bob_radius: 0.06 * reach,
            pole_radius: 0.03 * reach,
            pole_top: 0.3 * reach,
            floor_z: -1.12 * reach,
            floor_half: 1.3 * reach,
            marker_length: 0.22 * reach,
        }
    }
}

/// What a frame shows besides the geometry.
#[derive(Debug, Clone, Copy)]
pub struct Overlay {
    /// Simulation time, s.
    pub t: f64,
    /// Jacobi integral, J.
    pub jacobi: f64,
}

/// Draws frames of one run.
pub struct SceneRenderer {
    model: Model,
    view: ViewSpec,
    camera: Camera,
    geometry: Geometry,
    title: String,
    text: TextRenderer,
    /// Sky and floor, when they do not move (world view).
    static_layer: Option<Pixmap>,
}

impl SceneRenderer {
    /// A renderer for `model` seen as `view`; `title` goes in the top-right corner.
    pub fn new(model: Model, view: ViewSpec, title: &str) -> Self {
        let geometry = Geometry::of(&model);
        let (target, distance) = camera_framing(&model);
        let camera = Camera::orbit(target, distance, view.azimuth, view.elevation, view.width, view.height);
        let font_px = (view.height as f32 / 36.0).clamp(9.0, 28.0);
        let mut renderer = Self {
            model,
            view,
            camera,
            geometry,
            title: title.to_string(),
            text: TextRenderer::new(font_px),
            static_layer: None,
        };
        if view.frame == ViewFrame::World {
            let mut layer = renderer.blank();
            renderer.draw_backdrop(&mut layer, 0.0);
            renderer.static_layer = Some(layer);
        }
        renderer
    }

    /// The camera (for tests and for projecting known points).
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    fn blank(&self) -> Pixmap {
        match Pixmap::new(self.view.width, self.view.height) {
            Some(p) => p,
            None => unreachable!("the size was validated to be non-zero"),
        }
    }

    /// A pixmap of the frame's size.
    pub fn new_pixmap(&self) -> Pixmap {
        self.blank()
    }

    /// Landmark positions at time `t` in the frame the camera is fixed in.
    pub fn view_positions(&self, t: f64, s: &State) -> Positions {
        view_positions(&self.model, self.view.frame, t, s)
    }

    /// Angle of the pole (its marker) and of the floor in the view frame at time `t`, rad.
    fn angles(&self, t: f64) -> (f64, f64) {
        view_angles(&self.model, self.view.frame, t)
    }

    /// Draws the frame at time `t` in state `s`; `trail` holds earlier tip positions in the view
    /// frame, oldest first.
    pub fn render(&mut self, pixmap: &mut Pixmap, s: &State, overlay: Overlay, trail: &[Point3]) {
        let (pole_angle, floor_angle) = self.angles(overlay.t);
        match &self.static_layer {
            Some(layer) => pixmap.data_mut().copy_from_slice(layer.data()),
            None => self.draw_backdrop(pixmap, floor_angle),
        }
        let pos = self.view_positions(overlay.t, s);
        self.draw_shadows(pixmap, &pos);
        self.draw_trail(pixmap, trail);
        self.draw_solids(pixmap, &pos, pole_angle);
        self.draw_overlay(pixmap, s, overlay);
    }

    fn draw_backdrop(&self, pixmap: &mut Pixmap, floor_angle: f64) {
        let (w, h) = (self.view.width as f32, self.view.height as f32);
        let sky = LinearGradient::new(
            Point::from_xy(0.0, 0.0),
            Point::from_xy(0.0, h),
            vec![GradientStop::new(0.0, rgb(SKY_TOP, 1.0)), GradientStop::new(1.0, rgb(SKY_BOTTOM, 1.0))],
            SpreadMode::Pad,
            Transform::identity(),
        );
        let mut paint = Paint::default();
        if let Some(shader) = sky {
            paint.shader = shader;
        }
        if let Some(rect) = tiny_skia::Rect::from_xywh(0.0, 0.0, w, h) {
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
        // The floor: a square turned by `floor_angle`, with a grid.
        let g = self.geometry;
        let (sa, ca) = floor_angle.sin_cos();
        let at = |u: f64, v: f64| Point3 { x: ca * u - sa * v, y: sa * u + ca * v, z: g.floor_z };
        let corners = [
            at(-g.floor_half, -g.floor_half),
            at(g.floor_half, -g.floor_half),
            at(g.floor_half, g.floor_half),
            at(-g.floor_half, g.floor_half),
        ];
        let mut pb = PathBuilder::new();
        for (i, c) in corners.iter().enumerate() {
            let p = self.camera.project(*c);
            if i == 0 { pb.move_to(p.x as f32, p.y as f32) } else { pb.line_to(p.x as f32, p.y as f32) }
        }
        pb.close();
        if let Some(path) = pb.finish() {
            let mut paint = Paint::default();
            paint.set_color(rgb(FLOOR, 1.0));
            pixmap.fill_path(&path, &paint, FillRule::Winding, Transform::identity(), None);
        }
        let cells = 12;
        let mut pb = PathBuilder::new();
        for i in 0..=cells {
            let u = -g.floor_half + 2.0 * g.floor_half * i as f64 / cells as f64;
            for (a, b) in [(at(u, -g.floor_half), at(u, g.floor_half)), (at(-g.floor_half, u), at(g.floor_half, u))] {
                let (pa, pb2) = (self.camera.project(a), self.camera.project(b));
                pb.move_to(pa.x as f32, pa.y as f32);
                pb.line_to(pb2.x as f32, pb2.y as f32);
            }
        }
        if let Some(path) = pb.finish() {
            let mut paint = Paint::default();
            paint.set_color(rgb(GRID, 1.0));
            let stroke = Stroke { width: 1.0, ..Stroke::default() };
            pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
    }

    fn on_floor(&self, p: Point3) -> Point3 {
        Point3 { z: self.geometry.floor_z, ..p }
    }

    /// Shadows under a light straight above: the links projected onto the floor.
    fn draw_shadows(&self, pixmap: &mut Pixmap, pos: &Positions) {
        let mut paint = Paint::default();
        paint.set_color(Color::from_rgba8(0, 0, 0, 60));
        let pts = [pos.hinge1, pos.hinge2, pos.tip].map(|p| self.camera.project(self.on_floor(p)));
        let mut pb = PathBuilder::new();
        pb.move_to(pts[0].x as f32, pts[0].y as f32);
        pb.line_to(pts[1].x as f32, pts[1].y as f32);
        pb.line_to(pts[2].x as f32, pts[2].y as f32);
        let width = self.camera.scale(2.0 * self.geometry.rod_radius, pts[1].depth) as f32;
        if let Some(path) = pb.finish() {
            let stroke = round_stroke(width);
            pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
        let pole = self.camera.project(self.on_floor(Point3::default()));
        let r = self.camera.scale(self.geometry.pole_radius * 1.4, pole.depth) as f32;
        if let Some(circle) = PathBuilder::from_circle(pole.x as f32, pole.y as f32, r) {
            pixmap.fill_path(&circle, &paint, FillRule::Winding, Transform::identity(), None);
        }
    }

    /// The tip's recent path, fading with age (drawn in a few alpha bands, one stroke each).
    fn draw_trail(&self, pixmap: &mut Pixmap, trail: &[Point3]) {
        if trail.len() < 2 {
            return;
        }
        let bands = 8;
        let pts: Vec<Projected> = trail.iter().map(|p| self.camera.project(*p)).collect();
        let n = pts.len();
        for band in 0..bands {
            let (lo, hi) = (band * (n - 1) / bands, ((band + 1) * (n - 1) / bands).min(n - 1));
            if hi <= lo {
                continue;
            }
            let mut pb = PathBuilder::new();
            pb.move_to(pts[lo].x as f32, pts[lo].y as f32);
            for p in &pts[lo + 1..=hi] {
                pb.line_to(p.x as f32, p.y as f32);
            }
            if let Some(path) = pb.finish() {
                let alpha = 0.08 + 0.8 * (band + 1) as f32 / bands as f32;
                let mut paint = Paint::default();
                paint.set_color(rgb(TRAIL, alpha));
                let width = (self.view.height as f32 / 240.0).max(1.0) * (0.6 + 0.6 * band as f32 / bands as f32);
                let stroke = round_stroke(width);
                pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
            }
        }
    }

    fn draw_solids(&self, pixmap: &mut Pixmap, pos: &Positions, pole_angle: f64) {
        let g = self.geometry;
        let (s, c) = pole_angle.sin_cos();
        let marker_end = Point3 { x: -s * g.marker_length, y: c * g.marker_length, z: g.pole_top * 0.7 };
        let marker_start = Point3 { x: 0.0, y: 0.0, z: g.pole_top * 0.7 };
        let mut solids = [
            Solid::Rod {
                a: Point3 { z: g.pole_top, ..Point3::default() },
                b: Point3 { z: g.floor_z, ..Point3::default() },
                radius: g.pole_radius,
                color: POLE,
            },
            Solid::Rod { a: marker_start, b: marker_end, radius: 0.45 * g.pole_radius, color: MARKER },
            Solid::Rod { a: pos.hinge1, b: pos.hinge2, radius: g.rod_radius, color: ROD1 },
            Solid::Rod { a: pos.hinge2, b: pos.tip, radius: g.rod_radius, color: ROD2 },
            Solid::Ball { at: pos.hinge1, radius: g.joint_radius, color: JOINT },
            Solid::Ball { at: pos.hinge2, radius: g.joint_radius, color: JOINT },
            Solid::Ball { at: pos.tip, radius: g.bob_radius, color: BOB },
            Solid::Ball { at: marker_end, radius: 0.8 * g.pole_radius, color: MARKER },
        ];
        // Painter's algorithm: farthest first. The pole is long, so its depth is taken at the
        // height of the nearest point of the pendulum (the pole never hides what is in front).
        let depth = |solid: &Solid| match solid {
            Solid::Rod { a, b, .. } => 0.5 * (self.camera.project(*a).depth + self.camera.project(*b).depth),
            Solid::Ball { at, .. } => self.camera.project(*at).depth - 1e-9,
        };
        solids.sort_by(|x, y| depth(y).total_cmp(&depth(x)));
        for solid in &solids {
            match *solid {
                Solid::Rod { a, b, radius, color } => self.draw_rod(pixmap, a, b, radius, color),
                Solid::Ball { at, radius, color } => self.draw_ball(pixmap, at, radius, color),
            }
        }
    }

    /// A cylinder seen from the side: a quad with a gradient across it.
    fn draw_rod(&self, pixmap: &mut Pixmap, a: Point3, b: Point3, radius: f64, color: [u8; 3]) {
        let (pa, pb) = (self.camera.project(a), self.camera.project(b));
        let (wa, wb) = (self.camera.scale(radius, pa.depth), self.camera.scale(radius, pb.depth));
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-6 {
            return;
        }
        let (nx, ny) = (-dy / len, dx / len);
        let mut path = PathBuilder::new();
        path.move_to((pa.x + nx * wa) as f32, (pa.y + ny * wa) as f32);
        path.line_to((pb.x + nx * wb) as f32, (pb.y + ny * wb) as f32);
        path.line_to((pb.x - nx * wb) as f32, (pb.y - ny * wb) as f32);
        path.line_to((pa.x - nx * wa) as f32, (pa.y - ny * wa) as f32);
        path.close();
        let w = 0.5 * (wa + wb);
        let (mx, my) = (0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y));
        // Light from the upper left: the lit side is the one whose normal points up-left.
        let lit = if nx + ny < 0.0 { 1.0 } else { -1.0 };
        let shader = LinearGradient::new(
            Point::from_xy((mx + lit * nx * w) as f32, (my + lit * ny * w) as f32),
            Point::from_xy((mx - lit * nx * w) as f32, (my - lit * ny * w) as f32),
            vec![
                GradientStop::new(0.0, rgb(shade(color, 0.8), 1.0)),
                GradientStop::new(0.3, rgb(shade(color, 1.35), 1.0)),
                GradientStop::new(0.6, rgb(color, 1.0)),
                GradientStop::new(1.0, rgb(shade(color, 0.45), 1.0)),
            ],
            SpreadMode::Pad,
            Transform::identity(),
        );
        fill(pixmap, path.finish(), shader, color);
    }

    /// A sphere: a disc with a radial gradient from an off-centre highlight.
    fn draw_ball(&self, pixmap: &mut Pixmap, at: Point3, radius: f64, color: [u8; 3]) {
        let p = self.camera.project(at);
        let r = self.camera.scale(radius, p.depth) as f32;
        let (x, y) = (p.x as f32, p.y as f32);
        let shader = RadialGradient::new(
            Point::from_xy(x - 0.35 * r, y - 0.35 * r),
            0.0,
            Point::from_xy(x, y),
            r,
            vec![
                GradientStop::new(0.0, rgb(shade(color, 1.6), 1.0)),
                GradientStop::new(0.45, rgb(color, 1.0)),
                GradientStop::new(1.0, rgb(shade(color, 0.45), 1.0)),
            ],
            SpreadMode::Pad,
            Transform::identity(),
        );
        fill(pixmap, PathBuilder::from_circle(x, y, r), shader, color);
    }

    fn draw_overlay(&mut self, pixmap: &mut Pixmap, s: &State, o: Overlay) {
        let lh = self.text.line_height();
        let pad = lh * 0.5;
        let lines = [
            format!("t = {:.2} s", o.t),
            format!("Ω = {:.4} rad/s", self.model.pole_rate()),
            format!("θ₁ = {:+.1}°", s.theta1.to_degrees()),
            format!("θ₂ = {:+.1}°", s.theta2.to_degrees()),
            format!("h = {:.6} J", o.jacobi),
        ];
        let width = lines.iter().map(|l| self.text.width(l)).fold(0.0f32, f32::max);
        if let Some(rect) =
            tiny_skia::Rect::from_xywh(pad * 0.5, pad * 0.5, width + pad * 1.2, lh * lines.len() as f32 + pad * 0.6)
        {
            let mut paint = Paint::default();
            paint.set_color(Color::from_rgba8(255, 255, 255, 170));
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
        for (i, line) in lines.iter().enumerate() {
            self.text.draw(pixmap, line, pad, pad * 0.75 + lh * i as f32, INK);
        }
        let view = match self.view.frame {
            ViewFrame::World => "world view",
            ViewFrame::Pole => "pole view",
        };
        let label = format!("{}  ·  {view}", self.title);
        let w = self.text.width(&label);
        let x = self.view.width as f32 - w - pad;
        self.text.draw(pixmap, &label, x, pad * 0.75, INK);
    }
}

#[derive(Debug, Clone, Copy)]
enum Solid {
    Rod { a: Point3, b: Point3, radius: f64, color: [u8; 3] },
    Ball { at: Point3, radius: f64, color: [u8; 3] },
}

/// A stroke with round caps and joins.
fn round_stroke(width: f32) -> Stroke {
    Stroke { width, line_cap: tiny_skia::LineCap::Round, line_join: tiny_skia::LineJoin::Round, ..Stroke::default() }
}

fn fill(pixmap: &mut Pixmap, path: Option<tiny_skia::Path>, shader: Option<Shader<'static>>, fallback: [u8; 3]) {
    let Some(path) = path else { return };
    let mut paint = Paint::default();
    match shader {
        Some(s) => paint.shader = s,
        None => paint.set_color(rgb(fallback, 1.0)),
    }
    pixmap.fill_path(&path, &paint, FillRule::Winding, Transform::identity(), None);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotpend_core::model::ModelParams;

    fn model(pole_rate: f64) -> Model {
        ModelParams { pole_rate, ..ModelParams::default() }.validate().unwrap()
    }

    fn spec(frame: ViewFrame, elevation_deg: f64) -> ViewSpec {
        ViewSpec { frame, azimuth: 0.6, elevation: elevation_deg.to_radians(), width: 320, height: 320 }
    }

    fn pixel(p: &Pixmap, x: f64, y: f64) -> [u8; 3] {
        let i = 4 * (y.round() as usize * p.width() as usize + x.round() as usize);
        let d = p.data();
        [d[i], d[i + 1], d[i + 2]]
    }

    #[test]
    fn the_tip_is_drawn_where_the_kinematics_puts_it() {
        let m = model(std::f64::consts::PI);
        let s = State { theta1: 0.9, theta2: -0.4, theta1_dot: 0.0, theta2_dot: 0.0 };
        let t = 0.37;
        let mut scene = SceneRenderer::new(m, spec(ViewFrame::World, 15.0), "test");
        let mut p = scene.new_pixmap();
        scene.render(&mut p, &s, Overlay { t, jacobi: 0.0 }, &[]);
        // The tip from the core's kinematics, projected by the renderer's camera.
        let tip = scene.camera().project(m.positions(t, &s).tip);
        let [r, g, b] = pixel(&p, tip.x, tip.y);
        assert!(r > 120 && g < 90 && b < 90, "tip pixel is the bob's red: {:?}", [r, g, b]);
        // Another state moves the bob away from that pixel.
        let other = State { theta1: -0.9, ..s };
        scene.render(&mut p, &other, Overlay { t, jacobi: 0.0 }, &[]);
        let [r2, g2, b2] = pixel(&p, tip.x, tip.y);
        assert!(!(r2 > 120 && g2 < 90 && b2 < 90), "the bob has moved: {:?}", [r2, g2, b2]);
    }

    #[test]
    fn pole_view_keeps_the_swing_plane_facing_the_camera() {
        let m = model(2.0);
        let s = State { theta1: 1.1, theta2: -0.7, theta1_dot: 0.0, theta2_dot: 0.0 };
        // The pole view's default azimuth 0 puts the camera on the pole's x axis, the swing
        // plane's normal; at elevation 0 the plane is exactly perpendicular to the view axis.
        let pole = SceneRenderer::new(m, ViewSpec { azimuth: 0.0, ..spec(ViewFrame::Pole, 0.0) }, "test");
        let world = SceneRenderer::new(m, spec(ViewFrame::World, 0.0), "test");
        let mut world_depths_differ = false;
        for k in 0..20 {
            let t = 0.173 * k as f64;
            // Pole view: every point of the swing plane at the same depth (plane ⟂ view axis),
            // and the picture of a state does not change with time.
            let x = pole.view_positions(t, &s);
            let d = [x.hinge1, x.hinge2, x.tip].map(|p| pole.camera().project(p));
            assert!((d[0].depth - d[1].depth).abs() < 1e-9 && (d[0].depth - d[2].depth).abs() < 1e-9);
            let x0 = pole.view_positions(0.0, &s);
            let d0 = pole.camera().project(x0.tip);
            assert!((d0.x - d[2].x).abs() < 1e-9 && (d0.y - d[2].y).abs() < 1e-9);
            let w = world.view_positions(t, &s);
            let dw = [w.hinge1, w.tip].map(|p| world.camera().project(p));
            world_depths_differ |= (dw[0].depth - dw[1].depth).abs() > 0.1;
        }
        assert!(world_depths_differ, "in the world view the plane turns");
    }
}
