//! What a painter draws: screen-space primitives in paint order, with no tie to a drawing
//! library. The scene ([`crate::scene::Scene`]) builds the list once per frame; the tiny-skia
//! painter ([`crate::paint_skia`]) turns it into pixels for GIF and MP4, the viewer's egui painter
//! into shapes.
//!
//! Coordinates are pixels of the picture: x grows right, y grows down, (0, 0) is the top-left
//! corner.

/// A point on the picture, px.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pt {
    /// px from the left.
    pub x: f32,
    /// px from the top.
    pub y: f32,
}

impl Pt {
    /// The point `(x, y)`, px.
    pub fn new(x: f32, y: f32) -> Self {
        Self { x, y }
    }
}

/// A colour: red, green, blue and opacity, 0–255, not premultiplied.
pub type Rgba = [u8; 4];

/// An opaque colour.
pub fn opaque(c: [u8; 3]) -> Rgba {
    [c[0], c[1], c[2], 255]
}

/// `c` with opacity `alpha` (0 to 1, clamped).
pub fn with_alpha(c: [u8; 3], alpha: f32) -> Rgba {
    [c[0], c[1], c[2], (alpha.clamp(0.0, 1.0) * 255.0) as u8]
}

/// `c` darkened (`f < 1`: each channel times `f`) or lightened towards white (`f > 1`: by the
/// fraction `f − 1`).
pub fn shade(c: [u8; 3], f: f32) -> [u8; 3] {
    let m = |v: u8| {
        let v = v as f32;
        (if f >= 1.0 { v + (255.0 - v) * (f - 1.0) } else { v * f }).clamp(0.0, 255.0) as u8
    };
    [m(c[0]), m(c[1]), m(c[2])]
}

/// The top-left and bottom-right corners of the polygon `points` if it is a rectangle with
/// sides along the axes on whole pixels, where painting needs no antialiasing (the sky).
pub fn pixel_rect(points: &[Pt]) -> Option<(Pt, Pt)> {
    let [a, b, c, d] = points else { return None };
    if points.iter().any(|p| p.x.fract() != 0.0 || p.y.fract() != 0.0) {
        return None;
    }
    let across_first = a.y == b.y && b.x == c.x && c.y == d.y && d.x == a.x;
    let down_first = a.x == b.x && b.y == c.y && c.x == d.x && d.y == a.y;
    (across_first || down_first).then(|| (Pt::new(a.x.min(c.x), a.y.min(c.y)), Pt::new(a.x.max(c.x), a.y.max(c.y))))
}

/// One colour of a gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop {
    /// Where along the gradient, 0 to 1, increasing from stop to stop.
    pub offset: f32,
    /// The colour there.
    pub color: Rgba,
}

/// The colour of a gradient at `offset`: linear between the stops, the end colours beyond them.
pub fn gradient_at(stops: &[Stop], offset: f32) -> Rgba {
    let (Some(first), Some(last)) = (stops.first(), stops.last()) else { return [0; 4] };
    if offset <= first.offset {
        return first.color;
    }
    stops.windows(2).find(|w| offset <= w[1].offset).map_or(last.color, |w| between(&w[0], &w[1], offset))
}

/// The colour at `offset` on the way from stop `a` to stop `b`.
pub(crate) fn between(a: &Stop, b: &Stop, offset: f32) -> Rgba {
    let f = (offset - a.offset) / (b.offset - a.offset).max(f32::EPSILON);
    // Rounded half up by adding ½ (the values are not negative): `round` is a libm call on
    // baseline x86-64.
    let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * f + 0.5) as u8;
    let (a, b) = (a.color, b.color);
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2]), mix(a[3], b[3])]
}

/// How an area is filled.
#[derive(Debug, Clone, PartialEq)]
pub enum Fill {
    /// One colour.
    Solid(Rgba),
    /// Colour varying along the line `from` → `to` (offset 0 at `from`, 1 at `to`), constant
    /// across it.
    Linear { from: Pt, to: Pt, stops: Vec<Stop> },
    /// Two-point conical, as a light spot on a ball: offset `s` lies on the circle of radius
    /// `s · radius` centred `s` of the way from `focus` to `centre`.
    Radial { focus: Pt, centre: Pt, radius: f32, stops: Vec<Stop> },
}

/// A corner of the picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    /// Text runs right from the left edge.
    TopLeft,
    /// Text ends at the right edge.
    TopRight,
}

/// Lines of text in a corner of the picture. Each painter measures with its own font; where the
/// lines and the backing go follows from the measures by [`TextBlock::layout`], the same for all.
#[derive(Debug, Clone, PartialEq)]
pub struct TextBlock {
    /// Which corner.
    pub corner: Corner,
    /// The lines, top first.
    pub lines: Vec<String>,
    /// Font size, px.
    pub size_px: f32,
    /// Text colour.
    pub color: Rgba,
    /// A box behind the text, if any.
    pub backing: Option<Rgba>,
}

/// Where a text block goes, px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextLayout {
    /// Top-left corner of the first line.
    pub origin: Pt,
    /// Line `i` starts at `origin.y + i · line_height`.
    pub line_height: f32,
    /// Top-left corner of the backing box.
    pub backing_min: Pt,
    /// Width and height of the backing box.
    pub backing_size: Pt,
}

impl TextBlock {
    /// The layout in a picture `picture_width` px wide, for a font of `line_height` px whose
    /// widest line of this block is `text_width` px: a margin of half a line from the edges.
    pub fn layout(&self, picture_width: f32, line_height: f32, text_width: f32) -> TextLayout {
        let pad = 0.5 * line_height;
        let x = match self.corner {
            Corner::TopLeft => pad,
            Corner::TopRight => picture_width - text_width - pad,
        };
        let origin = Pt::new(x, 0.75 * pad);
        TextLayout {
            origin,
            line_height,
            backing_min: Pt::new(origin.x - 0.5 * pad, origin.y - 0.25 * pad),
            backing_size: Pt::new(text_width + 1.2 * pad, line_height * self.lines.len() as f32 + 0.6 * pad),
        }
    }
}

/// One thing to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// A filled convex polygon.
    Polygon { points: Vec<Pt>, fill: Fill },
    /// A filled disc of `radius` px.
    Disc { centre: Pt, radius: f32, fill: Fill },
    /// A polyline of `width` px with round caps and joins, stroked once (no overlap is painted
    /// twice).
    Polyline { points: Vec<Pt>, width: f32, color: Rgba },
    /// Separate straight segments of `width` px with flat ends, stroked once (a grid).
    Segments { segments: Vec<[Pt; 2]>, width: f32, color: Rgba },
    /// Text in a corner.
    Text(TextBlock),
}

/// A frame's primitives in paint order: farthest first, the overlay last.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisplayList {
    /// Everything, in paint order.
    pub primitives: Vec<Primitive>,
    /// The first `backdrop_len` primitives are the sky and the floor, which do not depend on the
    /// pendulum's state: a painter may keep them from frame to frame while they are unchanged.
    pub backdrop_len: usize,
}

impl DisplayList {
    /// The sky and the floor.
    pub fn backdrop(&self) -> &[Primitive] {
        &self.primitives[..self.backdrop_len]
    }

    /// Everything in front of the backdrop, in paint order.
    pub fn foreground(&self) -> &[Primitive] {
        &self.primitives[self.backdrop_len..]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_interpolate_between_stops_and_pad_beyond() {
        let stops = [Stop { offset: 0.2, color: [0, 0, 0, 255] }, Stop { offset: 0.6, color: [200, 100, 40, 255] }];
        assert_eq!(gradient_at(&stops, 0.0), [0, 0, 0, 255]);
        assert_eq!(gradient_at(&stops, 0.4), [100, 50, 20, 255]);
        assert_eq!(gradient_at(&stops, 1.0), [200, 100, 40, 255]);
    }

    #[test]
    fn only_whole_pixel_axis_rectangles_are_pixel_rects() {
        let rect = [Pt::new(0.0, 0.0), Pt::new(4.0, 0.0), Pt::new(4.0, 3.0), Pt::new(0.0, 3.0)];
        assert_eq!(pixel_rect(&rect), Some((Pt::new(0.0, 0.0), Pt::new(4.0, 3.0))));
        let fractional = [Pt::new(0.5, 0.0), Pt::new(4.0, 0.0), Pt::new(4.0, 3.0), Pt::new(0.5, 3.0)];
        assert_eq!(pixel_rect(&fractional), None);
        let slanted = [Pt::new(0.0, 0.0), Pt::new(4.0, 1.0), Pt::new(4.0, 3.0), Pt::new(0.0, 3.0)];
        assert_eq!(pixel_rect(&slanted), None);
    }

    #[test]
    fn text_in_the_right_corner_ends_half_a_line_from_the_edge() {
        let block = TextBlock {
            corner: Corner::TopRight,
            lines: vec!["a".into()],
            size_px: 10.0,
            color: [0, 0, 0, 255],
            backing: None,
        };
        let l = block.layout(200.0, 12.0, 50.0);
        assert!((l.origin.x + 50.0 + 6.0 - 200.0).abs() < 1e-6);
    }
}
