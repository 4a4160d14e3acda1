//! The tiny-skia painter: a [`DisplayList`] into an RGBA pixmap, for the GIF and MP4 frames.
//! [`SceneRenderer`] puts the scene and this painter together for one run.

use rotpend_core::model::{Model, Point3, Positions, State};
use tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Paint, Path, PathBuilder, Pixmap, Point, RadialGradient, Rect,
    Shader, SpreadMode, Stroke, Transform,
};

use crate::camera::Camera;
use crate::primitive::{DisplayList, Fill, Primitive, Pt, Rgba, Stop, TextBlock, pixel_rect};
use crate::scene::{FrameContent, Overlay, Scene, ViewSpec};
use crate::text::TextRenderer;

fn color(c: Rgba) -> Color {
    Color::from_rgba8(c[0], c[1], c[2], c[3])
}

fn stops(stops: &[Stop]) -> Vec<GradientStop> {
    stops.iter().map(|s| GradientStop::new(s.offset, color(s.color))).collect()
}

fn point(p: Pt) -> Point {
    Point::from_xy(p.x, p.y)
}

fn polyline(points: &[Pt], close: bool) -> Option<Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    if close {
        pb.close();
    }
    pb.finish()
}

/// The paint of a fill; a degenerate gradient (zero length) falls back to its middle colour.
fn paint_of(fill: &Fill) -> Paint<'static> {
    let shader = match fill {
        Fill::Solid(c) => Some(Shader::SolidColor(color(*c))),
        Fill::Linear { from, to, stops: s } => {
            LinearGradient::new(point(*from), point(*to), stops(s), SpreadMode::Pad, Transform::identity())
        }
        Fill::Radial { focus, centre, radius, stops: s } => RadialGradient::new(
            point(*focus),
            0.0,
            point(*centre),
            *radius,
            stops(s),
            SpreadMode::Pad,
            Transform::identity(),
        ),
    };
    let mut paint = Paint::default();
    match (shader, fill) {
        (Some(shader), _) => paint.shader = shader,
        (None, Fill::Linear { stops: s, .. } | Fill::Radial { stops: s, .. }) if !s.is_empty() => {
            paint.set_color(color(s[s.len() / 2].color));
        }
        (None, _) => {}
    }
    paint
}

/// A stroke with round caps and joins.
fn round_stroke(width: f32) -> Stroke {
    Stroke { width, line_cap: tiny_skia::LineCap::Round, line_join: tiny_skia::LineJoin::Round, ..Stroke::default() }
}

/// Paints display lists; keeps the last backdrop painted, for frames whose backdrop is the same
/// (the world view's sky and floor do not move).
#[derive(Default)]
pub struct SkiaPainter {
    /// Glyphs of the last text size used.
    text: Option<(f32, TextRenderer)>,
    /// The last backdrop painted, and its pixels once it was painted twice in a row.
    backdrop: Option<(Vec<Primitive>, Option<Pixmap>)>,
}

impl SkiaPainter {
    /// A painter with nothing kept yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn text(&mut self, size_px: f32) -> &mut TextRenderer {
        if self.text.as_ref().is_none_or(|(size, _)| *size != size_px) {
            self.text = Some((size_px, TextRenderer::new(size_px)));
        }
        match &mut self.text {
            Some((_, text)) => text,
            None => unreachable!("set just above"),
        }
    }

    /// Paints `list` over the whole of `pixmap`.
    pub fn paint(&mut self, pixmap: &mut Pixmap, list: &DisplayList) {
        let same = self.backdrop.as_ref().is_some_and(|(b, _)| b.as_slice() == list.backdrop());
        match self.backdrop.as_mut() {
            Some((_, Some(layer))) if same && layer.data().len() == pixmap.data().len() => {
                pixmap.data_mut().copy_from_slice(layer.data());
            }
            _ => {
                for p in list.backdrop() {
                    self.primitive(pixmap, p);
                }
                // Keep the pixels once the backdrop repeats: a moving one (the pole view) is
                // never copied.
                let layer = same.then(|| pixmap.clone());
                self.backdrop = Some((list.backdrop().to_vec(), layer));
            }
        }
        for p in list.foreground() {
            self.primitive(pixmap, p);
        }
    }

    fn primitive(&mut self, pixmap: &mut Pixmap, p: &Primitive) {
        let id = Transform::identity();
        match p {
            Primitive::Polygon { points, fill } => {
                if let Some(rect) = pixel_rect(points).and_then(|(a, b)| Rect::from_ltrb(a.x, a.y, b.x, b.y)) {
                    // tiny-skia fills rectangles much faster than paths (the pole view's sky).
                    pixmap.fill_rect(rect, &paint_of(fill), id, None);
                } else if let Some(path) = polyline(points, true) {
                    pixmap.fill_path(&path, &paint_of(fill), FillRule::Winding, id, None);
                }
            }
            Primitive::Disc { centre, radius, fill } => {
                if let Some(path) = PathBuilder::from_circle(centre.x, centre.y, *radius) {
                    pixmap.fill_path(&path, &paint_of(fill), FillRule::Winding, id, None);
                }
            }
            Primitive::Polyline { points, width, color: c } => {
                if let Some(path) = polyline(points, false) {
                    pixmap.stroke_path(&path, &paint_of(&Fill::Solid(*c)), &round_stroke(*width), id, None);
                }
            }
            Primitive::Segments { segments, width, color: c } => {
                let mut pb = PathBuilder::new();
                for [a, b] in segments {
                    pb.move_to(a.x, a.y);
                    pb.line_to(b.x, b.y);
                }
                if let Some(path) = pb.finish() {
                    let stroke = Stroke { width: *width, ..Stroke::default() };
                    pixmap.stroke_path(&path, &paint_of(&Fill::Solid(*c)), &stroke, id, None);
                }
            }
            Primitive::Text(block) => self.text_block(pixmap, block),
        }
    }

    /// Text in the bundled font.
    fn text_block(&mut self, pixmap: &mut Pixmap, block: &TextBlock) {
        let text = self.text(block.size_px);
        let lh = text.line_height();
        let width = block.lines.iter().map(|l| text.width(l)).fold(0.0f32, f32::max);
        let layout = block.layout(pixmap.width() as f32, lh, width);
        if let Some(backing) = block.backing
            && let Some(rect) = Rect::from_xywh(
                layout.backing_min.x,
                layout.backing_min.y,
                layout.backing_size.x,
                layout.backing_size.y,
            )
        {
            pixmap.fill_rect(rect, &paint_of(&Fill::Solid(backing)), Transform::identity(), None);
        }
        let ink = [block.color[0], block.color[1], block.color[2]];
        for (i, line) in block.lines.iter().enumerate() {
            text.draw(pixmap, line, layout.origin.x, layout.origin.y + lh * i as f32, ink);
        }
    }
}

/// Draws frames of one run: the scene, painted by tiny-skia.
pub struct SceneRenderer {
    scene: Scene,
    painter: SkiaPainter,
}

impl SceneRenderer {
    /// A renderer for `model` seen as `view`; `title` goes in the top-right corner.
    pub fn new(model: Model, view: ViewSpec, title: &str) -> Self {
        Self { scene: Scene::new(model, view, title), painter: SkiaPainter::new() }
    }

    /// The camera (for tests and for projecting known points).
    pub fn camera(&self) -> &Camera {
        self.scene.camera()
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// A pixmap of the frame's size.
    pub fn new_pixmap(&self) -> Pixmap {
        let view = self.scene.view();
        match Pixmap::new(view.width, view.height) {
            Some(p) => p,
            None => unreachable!("the size was validated to be non-zero"),
        }
    }

    /// Landmark positions with the pole at `pole_angle` (rad) in the frame the camera is fixed in.
    pub fn view_positions(&self, pole_angle: f64, s: &State) -> Positions {
        self.scene.view_positions(pole_angle, s)
    }

    /// Draws the frame of `overlay` (its time and pole angle) in state `s`; `trail` holds earlier tip positions in the view
    /// frame, oldest first.
    pub fn render(&mut self, pixmap: &mut Pixmap, s: &State, overlay: Overlay, trail: &[Point3]) {
        let list = self.scene.build(&FrameContent::new(*s, overlay, trail));
        self.painter.paint(pixmap, &list);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::scene::ViewFrame;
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
        let mut scene = SceneRenderer::new(m.clone(), spec(ViewFrame::World, 15.0), "test");
        let mut p = scene.new_pixmap();
        scene.render(&mut p, &s, Overlay::constant_rate(&m, t, &s), &[]);
        // The tip from the core's kinematics, projected by the renderer's camera.
        let tip = scene.camera().project(m.positions(t, &s).tip);
        let [r, g, b] = pixel(&p, tip.x, tip.y);
        assert!(r > 120 && g < 90 && b < 90, "tip pixel is the bob's red: {:?}", [r, g, b]);
        // Another state moves the bob away from that pixel.
        let other = State { theta1: -0.9, ..s };
        scene.render(&mut p, &other, Overlay::constant_rate(&m, t, &other), &[]);
        let [r2, g2, b2] = pixel(&p, tip.x, tip.y);
        assert!(!(r2 > 120 && g2 < 90 && b2 < 90), "the bob has moved: {:?}", [r2, g2, b2]);
    }

    #[test]
    fn pole_view_keeps_the_swing_plane_facing_the_camera() {
        let m = model(2.0);
        let s = State { theta1: 1.1, theta2: -0.7, theta1_dot: 0.0, theta2_dot: 0.0 };
        // The pole view's default azimuth 0 puts the camera on the pole's x axis, the swing
        // plane's normal; at elevation 0 the plane is exactly perpendicular to the view axis.
        let pole = SceneRenderer::new(m.clone(), ViewSpec { azimuth: 0.0, ..spec(ViewFrame::Pole, 0.0) }, "test");
        let world = SceneRenderer::new(m.clone(), spec(ViewFrame::World, 0.0), "test");
        let mut world_depths_differ = false;
        for k in 0..20 {
            let t = 0.173 * k as f64;
            // Pole view: every point of the swing plane at the same depth (plane ⟂ view axis),
            // and the picture of a state does not change with time.
            let x = pole.view_positions(2.0 * t, &s);
            let d = [x.hinge1, x.hinge2, x.tip].map(|p| pole.camera().project(p));
            assert!((d[0].depth - d[1].depth).abs() < 1e-9 && (d[0].depth - d[2].depth).abs() < 1e-9);
            let x0 = pole.view_positions(0.0, &s);
            let d0 = pole.camera().project(x0.tip);
            assert!((d0.x - d[2].x).abs() < 1e-9 && (d0.y - d[2].y).abs() < 1e-9);
            let w = world.view_positions(2.0 * t, &s);
            let dw = [w.hinge1, w.tip].map(|p| world.camera().project(p));
            world_depths_differ |= (dw[0].depth - dw[1].depth).abs() > 0.1;
        }
        assert!(world_depths_differ, "in the world view the plane turns");
    }

    #[test]
    fn a_kept_backdrop_paints_the_same_frame_as_a_fresh_one() {
        let m = model(2.0);
        let view = spec(ViewFrame::World, 15.0);
        let s = State { theta1: 0.4, theta2: 1.2, ..State::default() };
        let mut warm = SceneRenderer::new(m.clone(), view, "test");
        let mut p = warm.new_pixmap();
        // The second frame keeps the backdrop's pixels, the third starts from them.
        for t in [0.0, 0.1] {
            warm.render(&mut p, &State::default(), Overlay::constant_rate(&m, t, &State::default()), &[]);
        }
        warm.render(&mut p, &s, Overlay::constant_rate(&m, 0.3, &s), &[]);
        let mut cold = SceneRenderer::new(m.clone(), view, "test");
        let mut q = cold.new_pixmap();
        cold.render(&mut q, &s, Overlay::constant_rate(&m, 0.3, &s), &[]);
        assert!(p.data() == q.data());
    }
}
