//! The 3-D scene of one frame, built once as a list of screen-space primitives
//! ([`DisplayList`]) for any painter: sky and floor with its grid, shadows, the tip's fading
//! trail, a translucent ghost, the spinning pole with its marker and the shaded rods and round
//! joints far to near, and the overlay.
//!
//! Geometry comes from the core's kinematics ([`Model::positions_at_pole_angle`]), the one
//! source of truth for where the links are; the camera is [`camera_for`], the same for the
//! animation and the viewer.

use rotpend_core::model::{Model, Point3, Positions, State};

use crate::camera::Camera;
use crate::primitive::{Corner, DisplayList, Fill, Primitive, Pt, Rgba, Stop, TextBlock, opaque, shade, with_alpha};

/// Which frame the camera is fixed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewFrame {
    /// Fixed camera; the pole turns.
    World,
    /// The camera turns with the pole: the swing plane faces the viewer.
    Pole,
}

impl ViewFrame {
    /// The default camera azimuth and elevation, rad: the pole view looks along the swing
    /// plane's normal (the pole's x axis), a little from above.
    pub fn default_camera(self) -> (f64, f64) {
        match self {
            ViewFrame::World => (35f64.to_radians(), 16f64.to_radians()),
            ViewFrame::Pole => (0.0, 10f64.to_radians()),
        }
    }

    /// `"world"` or `"pole"`.
    pub fn name(self) -> &'static str {
        match self {
            ViewFrame::World => "world",
            ViewFrame::Pole => "pole",
        }
    }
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
/// Shadows: black at this opacity.
const SHADOW: Rgba = [0, 0, 0, 60];
/// The ghost's rods.
const GHOST: Rgba = [90, 90, 90, 90];
/// Opacity of the ghost's bob, 0–255.
const GHOST_BOB_ALPHA: u8 = 80;
/// Backing of the overlay's text.
const OVERLAY_BACKING: Rgba = [255, 255, 255, 170];
/// Cells along each side of the floor's grid.
const GRID_CELLS: usize = 12;
/// Alpha bands of the trail (one stroke each).
const TRAIL_BANDS: usize = 8;

/// Landmark positions with the pole at angle `pole_angle` (φ, rad) in the frame a camera is
/// fixed in: the world (the pole turned by φ) or the pole's own frame.
pub fn view_positions(model: &Model, frame: ViewFrame, pole_angle: f64, s: &State) -> Positions {
    match frame {
        ViewFrame::World => model.positions_at_pole_angle(pole_angle, s),
        ViewFrame::Pole => model.positions_at_pole_angle(0.0, s),
    }
}

/// Angle of the pole (its marker) and of the floor in a view frame with the pole at `phi`, rad.
pub fn view_angles(frame: ViewFrame, phi: f64) -> (f64, f64) {
    match frame {
        ViewFrame::World => (phi, 0.0),
        ViewFrame::Pole => (0.0, -phi),
    }
}

/// The camera target and distance that frame a pendulum of reach `L = l1 + l2` in a square
/// picture, m.
pub fn camera_framing(model: &Model) -> (Point3, f64) {
    let p = model.params();
    let reach = p.link1.l + p.link2.l;
    (Point3 { x: 0.0, y: 0.0, z: -0.42 * reach }, 3.6 * reach)
}

/// The camera of `view` for `model`, `zoom` times closer than the default framing (1 for the
/// animation). The framing is made for a square picture; a picture taller than wide moves the
/// camera back so that the swinging links still fit across.
pub fn camera_for(model: &Model, view: &ViewSpec, zoom: f64) -> Camera {
    let (target, distance) = camera_framing(model);
    let fit = (view.height as f64 / view.width.max(1) as f64).max(1.0);
    Camera::orbit(target, fit * distance / zoom, view.azimuth, view.elevation, view.width, view.height)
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

/// Sizes of the scene, m, scaled to the pendulum's reach `L = l1 + l2`.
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

/// What a frame shows besides the links' state: time, the pole's angle and rate, and the
/// Jacobi integral when it is defined (a constant Ω).
#[derive(Debug, Clone, Copy)]
pub struct Overlay {
    /// Simulation time, s.
    pub t: f64,
    /// The pole's angle φ, rad (Ω t for a constant rate).
    pub pole_angle: f64,
    /// The pole's rate Ω, rad/s.
    pub pole_rate: f64,
    /// Jacobi integral, J; `None` when Ω varies.
    pub jacobi: Option<f64>,
}

impl Overlay {
    /// The overlay of `model` at time `t` in state `s` with a constant rate: φ = Ω t, h shown.
    pub fn constant_rate(model: &Model, t: f64, s: &State) -> Self {
        Self {
            t,
            pole_angle: model.pole_rate() * t,
            pole_rate: model.pole_rate(),
            jacobi: Some(model.energies(s).jacobi),
        }
    }
}

/// Everything one frame shows.
#[derive(Debug, Clone, Copy)]
pub struct FrameContent<'a> {
    /// The pendulum's state.
    pub state: State,
    /// Time and Jacobi integral.
    pub overlay: Overlay,
    /// Earlier tip positions in the view frame, oldest first.
    pub trail: &'a [Point3],
    /// A second pendulum drawn translucent behind the first (the viewer's ghost).
    pub ghost: Option<State>,
    /// An extra line under the overlay's numbers.
    pub note: Option<&'a str>,
}

impl<'a> FrameContent<'a> {
    /// State, overlay and trail; no ghost, no note.
    pub fn new(state: State, overlay: Overlay, trail: &'a [Point3]) -> Self {
        Self { state, overlay, trail, ghost: None, note: None }
    }
}

/// A solid of the depth-sorted part of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Solid {
    Rod { a: Point3, b: Point3, radius: f64, color: [u8; 3] },
    Ball { at: Point3, radius: f64, color: [u8; 3] },
}

/// The scene of one run seen from one camera: builds each frame's [`DisplayList`].
#[derive(Debug, Clone)]
pub struct Scene {
    model: Model,
    view: ViewSpec,
    camera: Camera,
    geometry: Geometry,
    title: String,
    /// Size of the overlay's text, px: a 36th of the picture's smaller side.
    font_px: f32,
}

impl Scene {
    /// The scene of `model` seen as `view` at the default framing; `title` goes in the top-right
    /// corner.
    pub fn new(model: Model, view: ViewSpec, title: &str) -> Self {
        Self {
            camera: camera_for(&model, &view, 1.0),
            geometry: Geometry::of(&model),
            model,
            view,
            title: title.to_string(),
            font_px: (view.width.min(view.height) as f32 / 36.0).clamp(9.0, 28.0),
        }
    }

    /// The same scene with the camera `zoom` times closer.
    pub fn with_zoom(mut self, zoom: f64) -> Self {
        self.camera = camera_for(&self.model, &self.view, zoom);
        self
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// How the scene is seen.
    pub fn view(&self) -> &ViewSpec {
        &self.view
    }

    /// Landmark positions with the pole at `pole_angle` (rad) in the frame the camera is fixed in.
    pub fn view_positions(&self, pole_angle: f64, s: &State) -> Positions {
        view_positions(&self.model, self.view.frame, pole_angle, s)
    }

    fn project(&self, p: Point3) -> Pt {
        let q = self.camera.project(p);
        Pt::new(q.x as f32, q.y as f32)
    }

    /// The frame's primitives in paint order.
    pub fn build(&self, content: &FrameContent) -> DisplayList {
        let phi = content.overlay.pole_angle;
        let (pole_angle, floor_angle) = view_angles(self.view.frame, phi);
        let mut out = Vec::with_capacity(32);
        self.backdrop(&mut out, floor_angle);
        let backdrop_len = out.len();
        let pos = self.view_positions(phi, &content.state);
        self.shadows(&mut out, &pos);
        self.trail(&mut out, content.trail);
        if let Some(ghost) = content.ghost {
            self.ghost(&mut out, &self.view_positions(phi, &ghost));
        }
        for solid in self.sorted_solids(&pos, pole_angle) {
            out.extend(self.solid(solid));
        }
        self.overlay(&mut out, content);
        DisplayList { primitives: out, backdrop_len }
    }

    /// The sky, and the floor turned by `floor_angle` with its grid.
    fn backdrop(&self, out: &mut Vec<Primitive>, floor_angle: f64) {
        let (w, h) = (self.view.width as f32, self.view.height as f32);
        out.push(Primitive::Polygon {
            points: vec![Pt::new(0.0, 0.0), Pt::new(w, 0.0), Pt::new(w, h), Pt::new(0.0, h)],
            fill: Fill::Linear {
                from: Pt::new(0.0, 0.0),
                to: Pt::new(0.0, h),
                stops: vec![
                    Stop { offset: 0.0, color: opaque(SKY_TOP) },
                    Stop { offset: 1.0, color: opaque(SKY_BOTTOM) },
                ],
            },
        });
        let g = self.geometry;
        let half = g.floor_half;
        let (sa, ca) = floor_angle.sin_cos();
        let at = |u: f64, v: f64| self.project(Point3 { x: ca * u - sa * v, y: sa * u + ca * v, z: g.floor_z });
        out.push(Primitive::Polygon {
            points: vec![at(-half, -half), at(half, -half), at(half, half), at(-half, half)],
            fill: Fill::Solid(opaque(FLOOR)),
        });
        let mut segments = Vec::with_capacity(2 * (GRID_CELLS + 1));
        for i in 0..=GRID_CELLS {
            let u = -half + 2.0 * half * i as f64 / GRID_CELLS as f64;
            segments.push([at(u, -half), at(u, half)]);
            segments.push([at(-half, u), at(half, u)]);
        }
        out.push(Primitive::Segments { segments, width: 1.0, color: opaque(GRID) });
    }

    fn on_floor(&self, p: Point3) -> Point3 {
        Point3 { z: self.geometry.floor_z, ..p }
    }

    /// Shadows under a light straight above: the links and the pole projected onto the floor.
    fn shadows(&self, out: &mut Vec<Primitive>, pos: &Positions) {
        let pts = [pos.hinge1, pos.hinge2, pos.tip].map(|p| self.camera.project(self.on_floor(p)));
        let width = self.camera.scale(2.0 * self.geometry.rod_radius, pts[1].depth) as f32;
        out.push(Primitive::Polyline {
            points: pts.iter().map(|p| Pt::new(p.x as f32, p.y as f32)).collect(),
            width,
            color: SHADOW,
        });
        let pole = self.camera.project(self.on_floor(Point3::default()));
        let radius = self.camera.scale(self.geometry.pole_radius * 1.4, pole.depth) as f32;
        out.push(Primitive::Disc { centre: Pt::new(pole.x as f32, pole.y as f32), radius, fill: Fill::Solid(SHADOW) });
    }

    /// The tip's recent path, fading with age: a few alpha bands, one stroke each.
    fn trail(&self, out: &mut Vec<Primitive>, trail: &[Point3]) {
        if trail.len() < 2 {
            return;
        }
        let pts: Vec<Pt> = trail.iter().map(|p| self.project(*p)).collect();
        let n = pts.len();
        for band in 0..TRAIL_BANDS {
            let (lo, hi) = (band * (n - 1) / TRAIL_BANDS, ((band + 1) * (n - 1) / TRAIL_BANDS).min(n - 1));
            if hi <= lo {
                continue;
            }
            let alpha = 0.08 + 0.8 * (band + 1) as f32 / TRAIL_BANDS as f32;
            let width = (self.view.height as f32 / 240.0).max(1.0) * (0.6 + 0.6 * band as f32 / TRAIL_BANDS as f32);
            out.push(Primitive::Polyline { points: pts[lo..=hi].to_vec(), width, color: with_alpha(TRAIL, alpha) });
        }
    }

    /// A second pendulum, flat and translucent.
    fn ghost(&self, out: &mut Vec<Primitive>, pos: &Positions) {
        let g = self.geometry;
        let middle = self.camera.project(pos.hinge2);
        let width = self.camera.scale(2.0 * g.rod_radius, middle.depth) as f32;
        let points = [pos.hinge1, pos.hinge2, pos.tip].map(|p| self.project(p)).to_vec();
        out.push(Primitive::Polyline { points, width, color: GHOST });
        let tip = self.camera.project(pos.tip);
        let [r, gr, b] = BOB;
        out.push(Primitive::Disc {
            centre: Pt::new(tip.x as f32, tip.y as f32),
            radius: self.camera.scale(g.bob_radius, tip.depth) as f32,
            fill: Fill::Solid([r, gr, b, GHOST_BOB_ALPHA]),
        });
    }

    /// The pole, its marker, the rods and the balls with their depths, farthest first (the
    /// painter's algorithm). The pole is long, so its depth is taken at its middle; balls sit a
    /// hair in front of the rods they end.
    pub(crate) fn sorted_solids(&self, pos: &Positions, pole_angle: f64) -> Vec<(f64, Solid)> {
        let g = self.geometry;
        let (s, c) = pole_angle.sin_cos();
        let marker_end = Point3 { x: -s * g.marker_length, y: c * g.marker_length, z: g.pole_top * 0.7 };
        let marker_start = Point3 { x: 0.0, y: 0.0, z: g.pole_top * 0.7 };
        let solids = [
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
        let depth = |solid: &Solid| match solid {
            Solid::Rod { a, b, .. } => 0.5 * (self.camera.project(*a).depth + self.camera.project(*b).depth),
            Solid::Ball { at, .. } => self.camera.project(*at).depth - 1e-9,
        };
        // The hub arm from the axis to hinge 1, when the hinge sits off the axis.
        let arm = (self.model.params().hub_offset != 0.0).then_some(Solid::Rod {
            a: Point3 { x: 0.0, y: 0.0, z: pos.hinge1.z },
            b: pos.hinge1,
            radius: 0.6 * g.pole_radius,
            color: POLE,
        });
        let mut sorted: Vec<(f64, Solid)> = solids.iter().chain(arm.iter()).map(|s| (depth(s), *s)).collect();
        sorted.sort_by(|x, y| y.0.total_cmp(&x.0));
        sorted
    }

    fn solid(&self, solid: (f64, Solid)) -> Option<Primitive> {
        match solid.1 {
            Solid::Rod { a, b, radius, color } => self.rod(a, b, radius, color),
            Solid::Ball { at, radius, color } => Some(self.ball(at, radius, color)),
        }
    }

    /// A cylinder seen from the side: a quad with a gradient across it, lit from the upper left.
    fn rod(&self, a: Point3, b: Point3, radius: f64, color: [u8; 3]) -> Option<Primitive> {
        let (pa, pb) = (self.camera.project(a), self.camera.project(b));
        let (wa, wb) = (self.camera.scale(radius, pa.depth), self.camera.scale(radius, pb.depth));
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-6 {
            return None;
        }
        let (nx, ny) = (-dy / len, dx / len);
        let pt = |x: f64, y: f64| Pt::new(x as f32, y as f32);
        let points = vec![
            pt(pa.x + nx * wa, pa.y + ny * wa),
            pt(pb.x + nx * wb, pb.y + ny * wb),
            pt(pb.x - nx * wb, pb.y - ny * wb),
            pt(pa.x - nx * wa, pa.y - ny * wa),
        ];
        let w = 0.5 * (wa + wb);
        let (mx, my) = (0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y));
        // The lit side is the one whose normal points up-left.
        let lit = if nx + ny < 0.0 { 1.0 } else { -1.0 };
        let stop = |offset: f32, c: [u8; 3]| Stop { offset, color: opaque(c) };
        let fill = Fill::Linear {
            from: pt(mx + lit * nx * w, my + lit * ny * w),
            to: pt(mx - lit * nx * w, my - lit * ny * w),
            stops: vec![
                stop(0.0, shade(color, 0.8)),
                stop(0.3, shade(color, 1.35)),
                stop(0.6, color),
                stop(1.0, shade(color, 0.45)),
            ],
        };
        Some(Primitive::Polygon { points, fill })
    }

    /// A sphere: a disc with a radial gradient from an off-centre highlight.
    fn ball(&self, at: Point3, radius: f64, color: [u8; 3]) -> Primitive {
        let p = self.camera.project(at);
        let r = self.camera.scale(radius, p.depth) as f32;
        let centre = Pt::new(p.x as f32, p.y as f32);
        let stop = |offset: f32, c: [u8; 3]| Stop { offset, color: opaque(c) };
        Primitive::Disc {
            centre,
            radius: r,
            fill: Fill::Radial {
                focus: Pt::new(centre.x - 0.35 * r, centre.y - 0.35 * r),
                centre,
                radius: r,
                stops: vec![stop(0.0, shade(color, 1.6)), stop(0.45, color), stop(1.0, shade(color, 0.45))],
            },
        }
    }

    /// The numbers in the top-left corner, the title and the view in the top-right.
    fn overlay(&self, out: &mut Vec<Primitive>, content: &FrameContent) {
        let (o, s) = (content.overlay, content.state);
        let mut lines = vec![
            format!("t = {:.2} s", o.t),
            format!("Ω = {:.4} rad/s", o.pole_rate),
            format!("θ₁ = {:+.1}°", s.theta1.to_degrees()),
            format!("θ₂ = {:+.1}°", s.theta2.to_degrees()),
        ];
        lines.extend(o.jacobi.map(|h| format!("h = {h:.6} J")));
        lines.extend(content.note.map(str::to_string));
        out.push(Primitive::Text(TextBlock {
            corner: Corner::TopLeft,
            lines,
            size_px: self.font_px,
            color: opaque(INK),
            backing: Some(OVERLAY_BACKING),
        }));
        out.push(Primitive::Text(TextBlock {
            corner: Corner::TopRight,
            lines: vec![format!("{}  ·  {} view", self.title, self.view.frame.name())],
            size_px: self.font_px,
            color: opaque(INK),
            backing: None,
        }));
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::ModelParams;

    fn model(pole_rate: f64) -> Model {
        ModelParams { pole_rate, ..ModelParams::default() }.validate().unwrap()
    }

    fn spec(frame: ViewFrame) -> ViewSpec {
        let (azimuth, elevation) = frame.default_camera();
        ViewSpec { frame, azimuth, elevation, width: 320, height: 240 }
    }

    #[test]
    fn solids_are_listed_far_to_near() {
        let m = model(2.0);
        for frame in [ViewFrame::World, ViewFrame::Pole] {
            let scene = Scene::new(m.clone(), spec(frame), "test");
            for k in 0..40 {
                let t = 0.11 * k as f64;
                let s = State { theta1: 0.3 * k as f64, theta2: -0.7 * k as f64, ..State::default() };
                let (pole_angle, _) = view_angles(frame, 2.0 * t);
                let solids = scene.sorted_solids(&scene.view_positions(2.0 * t, &s), pole_angle);
                assert_eq!(solids.len(), 8);
                assert!(solids.windows(2).all(|w| w[0].0 >= w[1].0), "{frame:?} at t = {t}: not far to near");
            }
        }
    }

    #[test]
    fn the_list_is_backdrop_then_solids_then_overlay() {
        let m = model(2.0);
        let scene = Scene::new(m.clone(), spec(ViewFrame::World), "test");
        let s = State { theta1: 0.8, theta2: 0.3, ..State::default() };
        let trail: Vec<Point3> = (0..50).map(|k| scene.view_positions(2.0 * 0.01 * k as f64, &s).tip).collect();
        let content = FrameContent {
            ghost: Some(s),
            note: Some("paused"),
            ..FrameContent::new(s, Overlay::constant_rate(&m, 0.5, &s), &trail)
        };
        let list = scene.build(&content);
        // Sky, floor, grid.
        assert_eq!(list.backdrop_len, 3);
        assert!(matches!(list.backdrop()[2], Primitive::Segments { .. }));
        // The same state gives the same backdrop in the world view (so a painter may keep it).
        let later =
            scene.build(&FrameContent::new(State { theta1: -1.0, ..s }, Overlay::constant_rate(&m, 0.9, &s), &[]));
        assert_eq!(list.backdrop(), later.backdrop());
        // The nearest solid is the last shape before the two text blocks.
        let n = list.primitives.len();
        assert!(matches!(&list.primitives[n - 2], Primitive::Text(b) if b.lines.last().unwrap() == "paused"));
        assert!(matches!(list.primitives[n - 1], Primitive::Text(_)));
        let (_, nearest) =
            *scene.sorted_solids(&scene.view_positions(1.0, &s), view_angles(ViewFrame::World, 1.0).0).last().unwrap();
        assert_eq!(Some(list.primitives[n - 3].clone()), scene.solid((0.0, nearest)));
    }
}
