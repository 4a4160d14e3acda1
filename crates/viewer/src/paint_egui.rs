//! The egui painter of the scene's display list ([`rotpend_render::primitive`]): the very
//! primitives the animation's frames are painted from, as egui shapes. Gradients become meshes
//! with vertex colours, cut where the gradient bends so that the colour is exact.

use eframe::egui::{self, Color32, Mesh, Pos2, Shape, Stroke};
use rotpend_render::primitive::{DisplayList, Fill, Primitive, Pt, Rgba, Stop, TextBlock, gradient_at, pixel_rect};

/// Rings (at least) of the mesh of a radial gradient, besides one at each stop.
const RINGS: usize = 4;
/// Vertices around each ring of a radial gradient.
const RING_VERTICES: usize = 20;

fn color(c: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

fn at(origin: Pos2, p: Pt) -> Pos2 {
    Pos2::new(origin.x + p.x, origin.y + p.y)
}

/// Paints `list`, a picture `width` px wide, with its top-left corner at `origin`.
pub fn paint(painter: &egui::Painter, origin: Pos2, width: f32, list: &DisplayList) {
    for p in &list.primitives {
        match p {
            Primitive::Text(block) => text(painter, origin, width, block),
            other => painter.extend(shapes(other, origin)),
        }
    }
}

/// The shapes of a primitive other than text (text needs the painter's fonts), with the
/// picture's top-left corner at `origin`.
pub fn shapes(p: &Primitive, origin: Pos2) -> Vec<Shape> {
    match p {
        Primitive::Polygon { points, fill } => polygon(points, fill, origin),
        Primitive::Disc { centre, radius, fill } => disc(at(origin, *centre), *radius, fill, origin),
        Primitive::Polyline { points, width, color: c } => {
            vec![Shape::line(points.iter().map(|q| at(origin, *q)).collect(), Stroke::new(*width, color(*c)))]
        }
        Primitive::Segments { segments, width, color: c } => segments
            .iter()
            .map(|[a, b]| Shape::line_segment([at(origin, *a), at(origin, *b)], Stroke::new(*width, color(*c))))
            .collect(),
        Primitive::Text(_) => Vec::new(),
    }
}

/// The colour of the middle stop: the fill of the antialiased edge under a gradient mesh.
fn middle(stops: &[Stop]) -> Color32 {
    stops.get(stops.len() / 2).map_or(Color32::TRANSPARENT, |s| color(s.color))
}

fn polygon(picture: &[Pt], fill: &Fill, origin: Pos2) -> Vec<Shape> {
    let points: Vec<Pos2> = picture.iter().map(|q| at(origin, *q)).collect();
    match fill {
        Fill::Solid(c) => vec![Shape::convex_polygon(points, color(*c), Stroke::NONE)],
        Fill::Linear { from, to, stops } => {
            let mesh = Shape::mesh(linear_mesh(&points, at(origin, *from), at(origin, *to), stops));
            // egui does not antialias meshes: a plain polygon under the mesh gives the edge,
            // except where the edges lie on whole pixels (the sky: a full-size layer saved).
            match pixel_rect(picture) {
                Some(_) => vec![mesh],
                None => vec![Shape::convex_polygon(points, middle(stops), Stroke::NONE), mesh],
            }
        }
        Fill::Radial { stops, .. } => vec![Shape::convex_polygon(points, middle(stops), Stroke::NONE)],
    }
}

fn disc(centre: Pos2, radius: f32, fill: &Fill, origin: Pos2) -> Vec<Shape> {
    match fill {
        Fill::Solid(c) => vec![Shape::circle_filled(centre, radius, color(*c))],
        Fill::Radial { focus, centre: c, radius: r, stops } => {
            let edge = stops.last().map_or(Color32::TRANSPARENT, |s| color(s.color));
            let mesh = radial_mesh(at(origin, *focus), at(origin, *c), *r, stops);
            vec![Shape::circle_filled(centre, radius, edge), Shape::mesh(mesh)]
        }
        Fill::Linear { stops, .. } => vec![Shape::circle_filled(centre, radius, middle(stops))],
    }
}

/// The part of a convex polygon where `keep(p) ≥ 0` (`keep` linear): Sutherland–Hodgman.
fn clip(poly: &[Pos2], keep: impl Fn(Pos2) -> f32) -> Vec<Pos2> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (keep(a), keep(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

/// A convex polygon filled with a linear gradient from `from` to `to`: cut at every stop, so
/// that inside each piece the colour is linear in position and the vertex colours are exact.
fn linear_mesh(points: &[Pos2], from: Pos2, to: Pos2, stops: &[Stop]) -> Mesh {
    let axis = to - from;
    let offset = |p: Pos2| (p - from).dot(axis) / axis.length_sq().max(f32::EPSILON);
    let mut bounds: Vec<f32> = stops.iter().map(|s| s.offset).collect();
    bounds.insert(0, f32::NEG_INFINITY);
    bounds.push(f32::INFINITY);
    let mut mesh = Mesh::default();
    for w in bounds.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let piece = clip(&clip(points, |p| offset(p) - lo), |p| hi - offset(p));
        if piece.len() < 3 {
            continue;
        }
        let first = mesh.vertices.len() as u32;
        for p in &piece {
            mesh.colored_vertex(*p, color(gradient_at(stops, offset(*p))));
        }
        for k in 1..piece.len() as u32 - 1 {
            mesh.add_triangle(first, first + k, first + k + 1);
        }
    }
    mesh
}

/// A disc with a two-point conical gradient: rings at offset `s` (centre `s` of the way from
/// `focus` to `centre`, radius `s · radius`), one at every stop and at least [`RINGS`].
fn radial_mesh(focus: Pos2, centre: Pos2, radius: f32, stops: &[Stop]) -> Mesh {
    let mut rings: Vec<f32> = (1..=RINGS).map(|k| k as f32 / RINGS as f32).collect();
    rings.extend(stops.iter().map(|s| s.offset).filter(|s| *s > 0.0 && *s < 1.0));
    rings.sort_by(f32::total_cmp);
    rings.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
    let mut mesh = Mesh::default();
    mesh.colored_vertex(focus, color(gradient_at(stops, 0.0)));
    let n = RING_VERTICES as u32;
    for (k, &s) in rings.iter().enumerate() {
        let c = focus + (centre - focus) * s;
        let ring_color = color(gradient_at(stops, s));
        for j in 0..RING_VERTICES {
            let a = std::f32::consts::TAU * j as f32 / RING_VERTICES as f32;
            mesh.colored_vertex(c + egui::vec2(a.cos(), a.sin()) * (s * radius), ring_color);
        }
        let ring = 1 + k as u32 * n;
        for j in 0..n {
            let (here, next) = (ring + j, ring + (j + 1) % n);
            if k == 0 {
                mesh.add_triangle(0, here, next);
            } else {
                mesh.add_triangle(here - n, here, next);
                mesh.add_triangle(here - n, next, next - n);
            }
        }
    }
    mesh
}

/// Text in egui's proportional font, laid out by the block's own rule.
fn text(painter: &egui::Painter, origin: Pos2, width: f32, block: &TextBlock) {
    let font = egui::FontId::proportional(block.size_px);
    let ink = color(block.color);
    let galleys: Vec<_> = block.lines.iter().map(|l| painter.layout_no_wrap(l.clone(), font.clone(), ink)).collect();
    let line_height = galleys.first().map_or(block.size_px, |g| g.size().y);
    let text_width = galleys.iter().map(|g| g.size().x).fold(0.0f32, f32::max);
    let layout = block.layout(width, line_height, text_width);
    if let Some(backing) = block.backing {
        let size = egui::vec2(layout.backing_size.x, layout.backing_size.y);
        painter.rect_filled(egui::Rect::from_min_size(at(origin, layout.backing_min), size), 0.0, color(backing));
    }
    for (i, galley) in galleys.into_iter().enumerate() {
        let line = Pt::new(layout.origin.x, layout.origin.y + line_height * i as f32);
        painter.galley(at(origin, line), galley, ink);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use rotpend_core::model::{ModelParams, State};
    use rotpend_render::paint_skia::{SceneRenderer, SkiaPainter};
    use rotpend_render::scene::{BOB, FrameContent, Overlay, ViewFrame, ViewSpec};

    /// Pixels by which the egui picture of the bob may be off the camera's projection: the
    /// mesh's rings are polygons.
    const BOB_CENTRE_TOLERANCE_PX: f32 = 0.5;

    #[test]
    fn both_painters_draw_the_bob_where_the_one_list_puts_it() {
        // The view and state of the animation's tip-pixel test, where nothing hides the bob.
        let model = ModelParams { pole_rate: std::f64::consts::PI, ..ModelParams::default() }.validate().unwrap();
        let view = ViewSpec { frame: ViewFrame::World, azimuth: 0.6, elevation: 0.26, width: 320, height: 320 };
        let renderer = SceneRenderer::new(model.clone(), view, "test");
        let scene = renderer.scene();
        let (s, t) = (State { theta1: 0.9, theta2: -0.4, ..State::default() }, 0.37);
        let list = scene.build(&FrameContent::new(s, Overlay::constant_rate(&model, t, &s), &[]));
        let tip = scene.camera().project(scene.view_positions(model.pole_rate() * t, &s).tip);

        // tiny-skia: the bob's red at the tip.
        let mut pixmap = renderer.new_pixmap();
        SkiaPainter::new().paint(&mut pixmap, &list);
        let px = pixmap.pixel(tip.x.round() as u32, tip.y.round() as u32).unwrap();
        assert!(px.red() > 120 && px.green() < 90 && px.blue() < 90, "{px:?}");

        // egui: every shape primitive becomes shapes; the bob's mesh is centred on the tip.
        let origin = Pos2::new(50.0, 20.0);
        let bob = list
            .primitives
            .iter()
            .find(
                |p| matches!(p, Primitive::Disc { fill: Fill::Radial { stops, .. }, .. } if stops[1].color[..3] == BOB),
            )
            .unwrap();
        for p in list.primitives.iter().filter(|p| !matches!(p, Primitive::Text(_))) {
            assert!(!shapes(p, origin).is_empty(), "{p:?}");
        }
        let Shape::Mesh(mesh) = &shapes(bob, origin)[1] else { panic!("a gradient ball is a mesh") };
        let (min, max) = mesh
            .vertices
            .iter()
            .fold((Pos2::new(f32::MAX, f32::MAX), Pos2::ZERO), |(lo, hi), v| (lo.min(v.pos), hi.max(v.pos)));
        let centre = min + (max - min) * 0.5;
        let expected = Pos2::new(origin.x + tip.x as f32, origin.y + tip.y as f32);
        assert!(centre.distance(expected) < BOB_CENTRE_TOLERANCE_PX, "{centre:?} vs {expected:?}");
    }

    #[test]
    fn a_linear_gradient_mesh_covers_the_polygon_with_the_stops_colours() {
        let square = [Pt::new(0.0, 0.0), Pt::new(10.0, 0.0), Pt::new(10.0, 10.0), Pt::new(0.0, 10.0)];
        let stops = vec![
            Stop { offset: 0.0, color: [0, 0, 0, 255] },
            Stop { offset: 0.5, color: [200, 0, 0, 255] },
            Stop { offset: 1.0, color: [0, 0, 200, 255] },
        ];
        let fill = Fill::Linear { from: Pt::new(0.0, 0.0), to: Pt::new(10.0, 0.0), stops };
        let origin = Pos2::new(100.0, 50.0);
        let shapes = shapes(&Primitive::Polygon { points: square.to_vec(), fill }, origin);
        let Shape::Mesh(mesh) = shapes.last().unwrap() else { panic!("a gradient polygon is a mesh") };
        // Area of the triangles = area of the square: no piece lost or doubled.
        let area: f32 = mesh
            .indices
            .chunks(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| mesh.vertices[t[k] as usize].pos);
                0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()
            })
            .sum();
        assert!((area - 100.0).abs() < 1e-3, "{area}");
        // Vertices on the middle stop's line (moved with the picture) carry its colour.
        let mid: Vec<_> = mesh.vertices.iter().filter(|v| (v.pos.x - 105.0).abs() < 1e-4).collect();
        assert!(!mid.is_empty() && mid.iter().all(|v| v.color == Color32::from_rgb(200, 0, 0)));
    }
}
