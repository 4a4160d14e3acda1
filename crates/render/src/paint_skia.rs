//! The frame painter: a [`DisplayList`] into a tiny-skia RGBA pixmap, for the GIF and MP4
//! frames. Strokes and shaded shapes are painted by distance ([`crate::stroke`],
//! [`crate::shade`]), text by [`crate::text`], the rest (the floor, and what those leave) by
//! tiny-skia. [`SceneRenderer`] puts the scene and this painter together for one run.
//!
//! Frame after frame on a [`Canvas`], the painter restores only the pixels the previous frame's
//! foreground covered (from the kept backdrop) and says which pixels may have changed, so that
//! the animation quantizes and compares those alone.

use std::sync::atomic::{AtomicU64, Ordering};

use rotpend_core::model::{Model, Point3, Positions, State};
use tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Paint, Path, PathBuilder, Pixmap, Point, RadialGradient, Rect,
    Shader, SpreadMode, Transform,
};

use crate::camera::Camera;
use crate::pixel_box::{PixelBox, PixelBoxes, bounds};
use crate::primitive::{DisplayList, Fill, Primitive, Pt, Rgba, Stop, TextBlock, pixel_rect};
use crate::scene::{FrameContent, Overlay, Scene, ViewSpec};
use crate::shade::Shading;
use crate::stroke::StrokeMask;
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

/// The closed path through `points`; `None` for no points (or, as tiny-skia decides, a path it
/// cannot fill: a coordinate that is not finite).
fn polygon(points: &[Pt]) -> Option<Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    pb.close();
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

/// A picture painted frame after frame by one [`SkiaPainter`], with a record of what it holds.
pub struct Canvas {
    pixmap: Pixmap,
    painted: Option<Painted>,
}

/// What a canvas holds: the kept backdrop `layer` with a foreground within `foreground`.
#[derive(Debug, Clone, PartialEq)]
struct Painted {
    layer: u64,
    foreground: PixelBoxes,
}

impl Canvas {
    /// A transparent canvas of `width` × `height` px (`None` for a zero size).
    pub fn new(width: u32, height: u32) -> Option<Self> {
        Some(Self { pixmap: Pixmap::new(width, height)?, painted: None })
    }

    /// The pixels of the last frame painted.
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }
}

/// A backdrop's pixels, with an identity unique in the process.
type KeptLayer = (u64, Pixmap);

/// Identities of kept backdrops, unique in the process (a canvas records which one it holds).
static NEXT_LAYER: AtomicU64 = AtomicU64::new(1);

/// Paints display lists; keeps the last backdrop painted, for frames whose backdrop is the same
/// (the world view's sky and floor do not move).
#[derive(Default)]
pub struct SkiaPainter {
    /// Glyphs of the last text size used.
    text: Option<(f32, TextRenderer)>,
    /// The last backdrop painted, and its pixels once it was painted twice in a row.
    backdrop: Option<(Vec<Primitive>, Option<KeptLayer>)>,
    /// Polylines and grids: painted by distance, not through tiny-skia's path filler.
    strokes: StrokeMask,
    /// Shaded rods, balls and the sky, likewise, with their gradients' tables.
    shading: Shading,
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
        self.paint_over(pixmap, None, list);
    }

    /// Paints `list` on `canvas`, whatever it held, and returns the pixels that may differ from
    /// what it held (every pixel outside them is unchanged): with the backdrop kept, the previous
    /// frame's foreground and this one's.
    pub fn paint_canvas(&mut self, canvas: &mut Canvas, list: &DisplayList) -> PixelBoxes {
        let before = canvas.painted.take();
        let (changed, painted) = self.paint_over(&mut canvas.pixmap, before, list);
        canvas.painted = painted;
        changed
    }

    /// Paints `list` over `pixmap`, which holds `before` (or anything, when `None`): the pixels
    /// that may have changed, and what the pixmap holds now.
    fn paint_over(
        &mut self,
        pixmap: &mut Pixmap,
        before: Option<Painted>,
        list: &DisplayList,
    ) -> (PixelBoxes, Option<Painted>) {
        let full = PixelBoxes::full(pixmap.width(), pixmap.height());
        let same = self.backdrop.as_ref().is_some_and(|(b, _)| b.as_slice() == list.backdrop());
        let (changed, layer) = match self.backdrop.as_mut() {
            Some((_, Some((id, layer)))) if same && layer.data().len() == pixmap.data().len() => {
                match before {
                    // Only the previous foreground differs from the backdrop.
                    Some(b) if b.layer == *id => {
                        let stride = pixmap.width() as usize;
                        for row in b.foreground.boxes().iter().flat_map(|area| area.rows(stride, 4)) {
                            pixmap.data_mut()[row.clone()].copy_from_slice(&layer.data()[row]);
                        }
                        (b.foreground, Some(*id))
                    }
                    _ => {
                        pixmap.data_mut().copy_from_slice(layer.data());
                        (full, Some(*id))
                    }
                }
            }
            _ => {
                let mut ignored = PixelBoxes::default();
                for p in list.backdrop() {
                    self.primitive(pixmap, p, &mut ignored);
                }
                // Keep the pixels once the backdrop repeats: a moving one (the pole view) is
                // never copied.
                let layer = same.then(|| (NEXT_LAYER.fetch_add(1, Ordering::Relaxed), pixmap.clone()));
                let id = layer.as_ref().map(|(id, _)| *id);
                self.backdrop = Some((list.backdrop().to_vec(), layer));
                (full, id)
            }
        };
        let mut foreground = PixelBoxes::default();
        for p in list.foreground() {
            self.primitive(pixmap, p, &mut foreground);
        }
        let mut changed = changed;
        changed.add_all(&foreground);
        (changed, layer.map(|layer| Painted { layer, foreground }))
    }

    /// Paints one primitive; adds to `touched` the pixels it may have touched.
    fn primitive(&mut self, pixmap: &mut Pixmap, p: &Primitive, touched: &mut PixelBoxes) {
        let id = Transform::identity();
        let (w, h) = (pixmap.width(), pixmap.height());
        // Antialiasing reaches a pixel beyond a shape's edge; two are allowed.
        let covering = |points: &mut dyn Iterator<Item = (f32, f32)>, reach: f32| {
            bounds(points).map_or(PixelBox::EMPTY, |(min, max)| PixelBox::covering(min, max, reach + 2.0, w, h))
        };
        match p {
            Primitive::Polygon { points, fill } => {
                // Shaded rods and the sky by distance (`shade`); solid areas (the floor) and
                // whatever `shade` leaves, by tiny-skia.
                if matches!(fill, Fill::Solid(_)) || !self.shading.fill_convex(pixmap, points, fill) {
                    if let Some(rect) = pixel_rect(points).and_then(|(a, b)| Rect::from_ltrb(a.x, a.y, b.x, b.y)) {
                        // tiny-skia fills whole-pixel rectangles much faster than paths.
                        pixmap.fill_rect(rect, &paint_of(fill), id, None);
                    } else if let Some(path) = polygon(points) {
                        pixmap.fill_path(&path, &paint_of(fill), FillRule::Winding, id, None);
                    }
                }
                touched.add(covering(&mut points.iter().map(|p| (p.x, p.y)), 0.0));
            }
            Primitive::Disc { centre, radius, fill } => {
                if !self.shading.fill_disc(pixmap, *centre, *radius, fill)
                    && let Some(path) = PathBuilder::from_circle(centre.x, centre.y, *radius)
                {
                    pixmap.fill_path(&path, &paint_of(fill), FillRule::Winding, id, None);
                }
                touched.add(covering(
                    &mut [(centre.x - radius, centre.y - radius), (centre.x + radius, centre.y + radius)].into_iter(),
                    0.0,
                ));
            }
            Primitive::Polyline { points, width, color: c } => self.strokes.stroke(pixmap, points, *width, *c, touched),
            Primitive::Segments { segments, width, color: c } => {
                self.strokes.segments(pixmap, segments, *width, *c, touched);
            }
            Primitive::Text(block) => touched.add(self.text_block(pixmap, block)),
        }
    }

    /// Text in the bundled font; returns the pixels it may have touched.
    fn text_block(&mut self, pixmap: &mut Pixmap, block: &TextBlock) -> PixelBox {
        let (w, h) = (pixmap.width(), pixmap.height());
        let text = self.text(block.size_px);
        let lh = text.line_height();
        let width = block.lines.iter().map(|l| text.width(l)).fold(0.0f32, f32::max);
        let layout = block.layout(pixmap.width() as f32, lh, width);
        let mut touched = PixelBox::EMPTY;
        if let Some(backing) = block.backing
            && let Some(rect) = Rect::from_xywh(
                layout.backing_min.x,
                layout.backing_min.y,
                layout.backing_size.x,
                layout.backing_size.y,
            )
        {
            pixmap.fill_rect(rect, &paint_of(&Fill::Solid(backing)), Transform::identity(), None);
            touched = PixelBox::covering((rect.left(), rect.top()), (rect.right(), rect.bottom()), 2.0, w, h);
        }
        let ink = [block.color[0], block.color[1], block.color[2]];
        for (i, line) in block.lines.iter().enumerate() {
            let glyphs = text.draw(pixmap, line, layout.origin.x, layout.origin.y + lh * i as f32, ink);
            touched = touched.union(glyphs);
        }
        touched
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

    /// A canvas of the frame's size, for [`SceneRenderer::render_canvas`].
    pub fn new_canvas(&self) -> Canvas {
        let view = self.scene.view();
        match Canvas::new(view.width, view.height) {
            Some(c) => c,
            None => unreachable!("the size was validated to be non-zero"),
        }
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

    /// [`SceneRenderer::render`] on a canvas: returns the pixels that may differ from what the
    /// canvas held (see [`SkiaPainter::paint_canvas`]).
    pub fn render_canvas(&mut self, canvas: &mut Canvas, s: &State, overlay: Overlay, trail: &[Point3]) -> PixelBoxes {
        let list = self.scene.build(&FrameContent::new(*s, overlay, trail));
        self.painter.paint_canvas(canvas, &list)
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

    /// A canvas painted frame after frame (only the changed pixels restored) holds exactly the
    /// frame painted afresh, and every pixel outside the box it reports is unchanged.
    fn canvas_frames_are_fresh_frames(frame: ViewFrame) {
        let m = model(2.0);
        let view = spec(frame, 15.0);
        let mut warm = SceneRenderer::new(m.clone(), view, "test");
        let mut canvas = warm.new_canvas();
        let mut trail = Vec::new();
        let mut restored_part = false;
        for k in 0..24 {
            let t = 0.09 * k as f64;
            // A swing that goes round, with the trail and the text changing.
            let s = State { theta1: 3.0 * (1.3 * t).sin(), theta2: 2.0 * t, ..State::default() };
            trail.push(warm.view_positions(2.0 * t, &s).tip);
            let before = canvas.pixmap().clone();
            let changed = warm.render_canvas(&mut canvas, &s, Overlay::constant_rate(&m, t, &s), &trail);
            let mut cold = SceneRenderer::new(m.clone(), view, "test");
            let mut fresh = cold.new_pixmap();
            cold.render(&mut fresh, &s, Overlay::constant_rate(&m, t, &s), &trail);
            assert!(canvas.pixmap().data() == fresh.data(), "frame {k}");
            let (w, h) = (view.width, view.height);
            restored_part |= changed != PixelBoxes::full(w, h);
            for y in 0..h {
                for x in 0..w {
                    let i = 4 * (y * w + x) as usize;
                    if !changed.contains(x, y) {
                        assert_eq!(before.data()[i..i + 4], fresh.data()[i..i + 4], "frame {k}: ({x}, {y}) changed");
                    }
                }
            }
        }
        // The world view's backdrop is kept, so its frames change in part only.
        assert_eq!(restored_part, frame == ViewFrame::World);
    }

    #[test]
    fn canvas_frames_are_fresh_frames_in_both_views() {
        canvas_frames_are_fresh_frames(ViewFrame::World);
        canvas_frames_are_fresh_frames(ViewFrame::Pole);
    }
}
