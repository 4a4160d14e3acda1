//! Convex polygons and discs with a solid, linear or radial fill, painted by each pixel centre's
//! signed distance to the shape's edge (coverage `clamp(1/2 − d, 0, 1)`), the fill looked up in a
//! table of 256 colours along the gradient.
//!
//! The rods, the pole and the balls are painted every frame. tiny-skia's path filler hands its
//! pipeline a span per run of equal coverage, and its gradient stage works on 16 pixels at a time
//! whatever the span's length, so a rod 20 px wide cost it a few 16-pixel gradient passes per
//! row. Here each row is cut, from the edges' distances, into the pixels an edge crosses and the
//! run between them that the shape covers wholly, whose colours are looked up along the row:
//! several times faster on the pole (`cargo bench --bench animation`, `shade_pole_over_tiny_skia`;
//! docs/performance.md).

use tiny_skia::Pixmap;

use crate::primitive::{Fill, Pt, Rgba, Stop, between};
use crate::raster::{centres_within, source_over};

/// Steps of a gradient's table.
const STEPS: usize = 256;

/// Gradients kept by a [`Shading`]: a frame's rods and balls repeat theirs frame after frame.
const KEPT_TABLES: usize = 16;

/// Paints shaded convex polygons and discs, keeping the colour tables of the last few gradients.
#[derive(Default)]
pub struct Shading {
    tables: Vec<(Vec<Stop>, Box<Table>)>,
}

/// A gradient's colours at `STEPS` offsets from 0 to 1.
struct Table {
    /// `colors[k]`: the colour at offset `k / (STEPS − 1)`.
    colors: [Rgba; STEPS],
    /// Whether every colour is opaque.
    opaque: bool,
}

impl Table {
    /// [`gradient_at`](crate::primitive::gradient_at) at the table's steps, walking the stops once
    /// (so for stops in increasing order, as [`Stop`] asks).
    fn of(stops: &[Stop]) -> Self {
        let mut colors = [[0u8; 4]; STEPS];
        if let (Some(first), Some(last)) = (stops.first(), stops.last()) {
            // The first stop whose offset is at or past the step's.
            let mut next = 0;
            for (k, c) in colors.iter_mut().enumerate() {
                let offset = k as f32 / (STEPS - 1) as f32;
                while next < stops.len() && stops[next].offset < offset {
                    next += 1;
                }
                *c = match next {
                    0 => first.color,
                    n if n == stops.len() => last.color,
                    n => between(&stops[n - 1], &stops[n], offset),
                };
            }
        }
        Self { colors, opaque: colors.iter().all(|c| c[3] == 255) }
    }

    /// The colour at offset `s` (clamped to [0, 1]).
    #[inline(always)]
    fn at(&self, s: f32) -> Rgba {
        // The clamp keeps the index below STEPS; the mask says so to the compiler.
        self.colors[(s.clamp(0.0, 1.0) * (STEPS - 1) as f32 + 0.5) as usize & (STEPS - 1)]
    }
}

/// A fill as a colour at every pixel centre.
enum Paint<'t> {
    /// One colour everywhere.
    Solid(Rgba),
    /// Offset `(p − from) · along`, clamped to [0, 1].
    Linear { from: Pt, along: Pt, table: &'t Table },
    /// The offset `s` of the circle of radius `s · radius` centred `s` of the way from `focus` to
    /// `centre` through the pixel: the positive root of `|q − s e|² = s² r²`, `q = p − focus`,
    /// `e = centre − focus`.
    Radial { focus: Pt, e: Pt, a: f32, table: &'t Table },
}

impl Shading {
    /// A shader with no table kept yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The table of `stops`, kept or made.
    fn table(&mut self, stops: &[Stop]) -> &Table {
        let i = match self.tables.iter().position(|(kept, _)| kept.as_slice() == stops) {
            Some(i) => i,
            None => {
                if self.tables.len() == KEPT_TABLES {
                    self.tables.remove(0);
                }
                self.tables.push((stops.to_vec(), Box::new(Table::of(stops))));
                self.tables.len() - 1
            }
        };
        &self.tables[i].1
    }

    /// `fill` as a paint; `None` for a gradient that has no direction (zero length or radius) or
    /// is not finite: the caller paints those some other way.
    fn paint(&mut self, fill: &Fill) -> Option<Paint<'_>> {
        let finite = |p: &Pt| p.x.is_finite() && p.y.is_finite();
        match fill {
            Fill::Solid(c) => Some(Paint::Solid(*c)),
            Fill::Linear { from, to, stops } => {
                let (dx, dy) = (to.x - from.x, to.y - from.y);
                let len2 = dx * dx + dy * dy;
                let ok = finite(from) && finite(to) && len2 > 0.0 && len2.is_finite() && !stops.is_empty();
                ok.then(|| Paint::Linear {
                    from: *from,
                    along: Pt::new(dx / len2, dy / len2),
                    table: self.table(stops),
                })
            }
            Fill::Radial { focus, centre, radius, stops } => {
                let e = Pt::new(centre.x - focus.x, centre.y - focus.y);
                let a = e.x * e.x + e.y * e.y - radius * radius;
                // The focus must lie inside the circle (a < 0): then every pixel has one offset.
                let ok = finite(focus) && finite(centre) && radius.is_finite() && a < 0.0 && !stops.is_empty();
                ok.then(|| Paint::Radial { focus: *focus, e, a, table: self.table(stops) })
            }
        }
    }
}

impl Paint<'_> {
    #[inline(always)]
    /// The colour at the point `(x, y)`, px.
    fn at(&self, x: f32, y: f32) -> Rgba {
        match self {
            Paint::Solid(c) => *c,
            Paint::Linear { from, along, table } => table.at((x - from.x) * along.x + (y - from.y) * along.y),
            Paint::Radial { focus, e, a, table } => {
                let (qx, qy) = (x - focus.x, y - focus.y);
                let qe = qx * e.x + qy * e.y;
                let s = (qe - (qe * qe - a * (qx * qx + qy * qy)).max(0.0).sqrt()) / a;
                table.at(s)
            }
        }
    }

    /// Paints the wholly covered pixels `row` (RGBA, premultiplied), the first of them at column
    /// `x0`, on the row whose centre is at `y` px.
    fn cover_run(&self, row: &mut [u8], x0: usize, y: f32) {
        let pixels = row.chunks_exact_mut(4);
        let x = x0 as f32 + 0.5;
        match self {
            // Along a row the linear offset grows by `along.x` a pixel; opaque colours are
            // copied (premultiplied is the same).
            // A gradient down the picture (the sky): one colour along the row.
            Paint::Linear { from, along, table } if table.opaque && along.x == 0.0 => {
                let c = table.at((y - from.y) * along.y);
                pixels.for_each(|px| px.copy_from_slice(&c));
            }
            Paint::Linear { from, along, table } if table.opaque => {
                let s0 = (x - from.x) * along.x + (y - from.y) * along.y;
                for (k, px) in pixels.enumerate() {
                    px.copy_from_slice(&table.at(s0 + k as f32 * along.x));
                }
            }
            _ => {
                for (k, px) in pixels.enumerate() {
                    source_over(px, self.at(x + k as f32, y), 1.0);
                }
            }
        }
    }
}

/// An edge's line as `n · p ≤ c` inside, `n` of unit length pointing out.
#[derive(Clone, Copy)]
struct HalfPlane {
    nx: f32,
    ny: f32,
    c: f32,
}

/// The half-planes whose intersection is the convex polygon `points`: its edges, and at each
/// corner the bevel square to the corner's bisector (so that the largest signed distance, which
/// is the coverage's, does not reach far past a sharp corner). `None` when the polygon has fewer
/// than three corners, a coordinate or size that is not finite, is not convex (every turn the
/// same way and once round in all), or is thinner than a pixel somewhere across (left to
/// tiny-skia, whose coverage of thin shapes is exact).
fn half_planes(points: &[Pt]) -> Option<Vec<HalfPlane>> {
    let n = points.len();
    if n < 3 || !points.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
        return None;
    }
    let edge = |i: usize| (points[(i + 1) % n].x - points[i].x, points[(i + 1) % n].y - points[i].y);
    // Twice the signed area, and every turn of its sign (or straight), adding up to one turn.
    let area2: f32 = (0..n).map(|i| points[i].x * points[(i + 1) % n].y - points[(i + 1) % n].x * points[i].y).sum();
    if area2 == 0.0 || !area2.is_finite() {
        return None;
    }
    let mut turning = 0.0f64;
    for i in 0..n {
        let ((ax, ay), (bx, by)) = (edge(i), edge((i + 1) % n));
        let (cross, dot) = (ax * by - ay * bx, ax * bx + ay * by);
        if cross * area2 < 0.0 {
            return None;
        }
        turning += f64::from(cross).atan2(f64::from(dot));
    }
    if (turning.abs() - std::f64::consts::TAU).abs() > 1e-3 {
        return None;
    }
    let sign = area2.signum();
    let mut edges = Vec::with_capacity(2 * n);
    for (i, a) in points.iter().enumerate() {
        let (dx, dy) = edge(i);
        let len = (dx * dx + dy * dy).sqrt();
        if len > 0.0 && len.is_finite() {
            // With y down, a positive area runs clockwise on screen: (dy, −dx) points out.
            let (nx, ny) = (sign * dy / len, -sign * dx / len);
            edges.push(HalfPlane { nx, ny, c: nx * a.x + ny * a.y });
        }
    }
    // Across each edge the polygon reaches as far as its farthest corner.
    let across = |e: &HalfPlane| points.iter().map(|p| e.c - (e.nx * p.x + e.ny * p.y)).fold(0.0f32, f32::max);
    if edges.iter().any(|e| across(e) < 1.0) {
        return None;
    }
    for i in 0..edges.len() {
        let (e, f) = (edges[i], edges[(i + 1) % edges.len()]);
        let (bx, by) = (e.nx + f.nx, e.ny + f.ny);
        let len = (bx * bx + by * by).sqrt();
        if len > 1e-6 {
            // The corner between them is the polygon's farthest point along the bisector.
            let (nx, ny) = (bx / len, by / len);
            let c = points.iter().map(|p| nx * p.x + ny * p.y).fold(f32::NEG_INFINITY, f32::max);
            edges.push(HalfPlane { nx, ny, c });
        }
    }
    Some(edges)
}

impl Shading {
    /// Paints the convex polygon `points` with `fill` over `pixmap` (the centres of its pixels lie
    /// within half a pixel of the corners' bounds); `false`, having painted nothing, when the
    /// polygon has fewer than three corners, a coordinate or size that is not finite, is not
    /// convex, or is thinner than a pixel somewhere across, or the fill has no direction.
    pub fn fill_convex(&mut self, pixmap: &mut Pixmap, points: &[Pt], fill: &Fill) -> bool {
        let Some(edges) = half_planes(points) else { return false };
        let Some(paint) = self.paint(fill) else { return false };
        let (w, h) = (pixmap.width(), pixmap.height());
        // Nothing is painted beyond half a pixel of the corners' bounds.
        let (left, right) =
            points.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, r), p| (l.min(p.x), r.max(p.x)));
        let (left, right) = (left - 0.5, right + 0.5);
        let data = pixmap.data_mut();
        for y in rows_of(points.iter().map(|p| p.y), h) {
            let yc = y as f32 + 0.5;
            // Along the row each edge's signed distance is `nx · x + base`: the pixel centres that
            // every edge puts less than half a pixel outside are touched (`outer`), those it puts
            // half a pixel inside or more are wholly covered (`inner`).
            let (mut outer, mut inner) = ((f32::NEG_INFINITY, f32::INFINITY), (f32::NEG_INFINITY, f32::INFINITY));
            for e in &edges {
                let base = e.ny * yc - e.c;
                if e.nx == 0.0 {
                    if base >= 0.5 {
                        outer = (f32::INFINITY, f32::NEG_INFINITY);
                    }
                    if base > -0.5 {
                        inner = (f32::INFINITY, f32::NEG_INFINITY);
                    }
                } else {
                    let (to_outer, to_inner) = ((0.5 - base) / e.nx, (-0.5 - base) / e.nx);
                    if e.nx > 0.0 {
                        (outer.1, inner.1) = (outer.1.min(to_outer), inner.1.min(to_inner));
                    } else {
                        (outer.0, inner.0) = (outer.0.max(to_outer), inner.0.max(to_inner));
                    }
                }
            }
            let xs = centres_within(outer.0.max(left), outer.1.min(right), w);
            let whole = centres_within(inner.0, inner.1, w);
            let (i0, i1) = (whole.start.clamp(xs.start, xs.end), whole.end.clamp(xs.start, xs.end));
            let i1 = i1.max(i0);
            let row = 4 * (y * w as usize);
            let pixel = |x: usize| row + 4 * x..row + 4 * x + 4;
            for x in (xs.start..i0).chain(i1..xs.end) {
                let xc = x as f32 + 0.5;
                let d = edges.iter().fold(f32::NEG_INFINITY, |d, e| d.max(e.nx * xc + e.ny * yc - e.c));
                let cov = (0.5 - d).clamp(0.0, 1.0);
                if cov > 0.0 {
                    source_over(&mut data[pixel(x)], paint.at(xc, yc), cov);
                }
            }
            paint.cover_run(&mut data[row + 4 * i0..row + 4 * i1], i0, yc);
        }
        true
    }

    /// Paints the disc of `radius` px about `centre` with `fill` over `pixmap` (the centres of its
    /// pixels lie within half a pixel of the disc); `false`, having painted nothing, for a centre or radius that is
    /// not finite, a radius under half a pixel, or a fill with no direction.
    pub fn fill_disc(&mut self, pixmap: &mut Pixmap, centre: Pt, radius: f32, fill: &Fill) -> bool {
        // A disc under a pixel across is left to tiny-skia, whose coverage of it is exact.
        if !(centre.x.is_finite() && centre.y.is_finite() && radius.is_finite() && radius >= 0.5) {
            return false;
        }
        let Some(paint) = self.paint(fill) else { return false };
        let (w, h) = (pixmap.width(), pixmap.height());
        let reach = radius + 0.5;
        let rows = rows_of([centre.y - radius, centre.y + radius].into_iter(), h);
        let data = pixmap.data_mut();
        for y in rows {
            let yc = y as f32 + 0.5;
            let dy = yc - centre.y;
            let half = (reach * reach - dy * dy).max(0.0).sqrt();
            let xs = centres_within(centre.x - half, centre.x + half, w);
            let row = y * w as usize;
            for (x, px) in xs.clone().zip(data[4 * (row + xs.start)..4 * (row + xs.end)].chunks_exact_mut(4)) {
                let xc = x as f32 + 0.5;
                let dx = xc - centre.x;
                let cov = (reach - (dx * dx + dy * dy).sqrt()).clamp(0.0, 1.0);
                if cov > 0.0 {
                    source_over(px, paint.at(xc, yc), cov);
                }
            }
        }
        true
    }
}

/// The rows of a picture `h` px high whose centres lie within half a pixel of `ys`' range.
fn rows_of(ys: impl Iterator<Item = f32>, h: u32) -> std::ops::Range<usize> {
    let (lo, hi) = ys.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
    centres_within(lo - 0.5, hi + 0.5, h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::{
        FillRule, GradientStop, LinearGradient, PathBuilder, Point, RadialGradient, SpreadMode, Transform,
    };

    fn stops() -> Vec<Stop> {
        let stop = |offset, color| Stop { offset, color };
        vec![stop(0.0, [60, 80, 160, 255]), stop(0.3, [170, 190, 250, 255]), stop(1.0, [20, 30, 70, 255])]
    }

    fn skia_stops() -> Vec<GradientStop> {
        stops()
            .iter()
            .map(|s| GradientStop::new(s.offset, tiny_skia::Color::from_rgba8(s.color[0], s.color[1], s.color[2], 255)))
            .collect()
    }

    /// Σ alpha / 255: the area painted, px², for opaque fills.
    fn ink(p: &Pixmap) -> f64 {
        p.data().chunks_exact(4).map(|px| f64::from(px[3]) / 255.0).sum()
    }

    /// The largest channel difference between two pictures over the pixels both cover fully,
    /// and how many such pixels there are.
    fn interior_difference(a: &Pixmap, b: &Pixmap) -> (u8, usize) {
        let both = a.data().chunks_exact(4).zip(b.data().chunks_exact(4)).filter(|(p, q)| p[3] == 255 && q[3] == 255);
        both.fold((0, 0), |(d, n), (p, q)| (d.max((0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0)), n + 1))
    }

    #[test]
    fn a_slanted_rod_matches_tiny_skia_in_area_and_colour() {
        let quad = [Pt::new(20.3, 30.1), Pt::new(150.7, 90.4), Pt::new(143.9, 105.2), Pt::new(13.5, 44.9)];
        let (from, to) = (Pt::new(80.0, 60.0), Pt::new(75.0, 72.0));
        let mut ours = Pixmap::new(200, 140).unwrap();
        let fill = Fill::Linear { from, to, stops: stops() };
        assert!(Shading::new().fill_convex(&mut ours, &quad, &fill));
        let mut theirs = Pixmap::new(200, 140).unwrap();
        let mut pb = PathBuilder::new();
        pb.move_to(quad[0].x, quad[0].y);
        for p in &quad[1..] {
            pb.line_to(p.x, p.y);
        }
        pb.close();
        let shader = LinearGradient::new(
            Point::from_xy(from.x, from.y),
            Point::from_xy(to.x, to.y),
            skia_stops(),
            SpreadMode::Pad,
            Transform::identity(),
        )
        .unwrap();
        let paint = tiny_skia::Paint { shader, ..Default::default() };
        theirs.fill_path(&pb.finish().unwrap(), &paint, FillRule::Winding, Transform::identity(), None);
        // The quad's area by the shoelace formula.
        let area: f64 = (0..4)
            .map(|i| {
                let (a, b) = (quad[i], quad[(i + 1) % 4]);
                0.5 * f64::from(a.x * b.y - b.x * a.y)
            })
            .sum::<f64>()
            .abs();
        assert!((ink(&ours) - area).abs() < 0.01 * area, "ours {} px² against {area}", ink(&ours));
        assert!((ink(&theirs) - area).abs() < 0.01 * area, "tiny-skia {} px² against {area}", ink(&theirs));
        let (diff, n) = interior_difference(&ours, &theirs);
        assert!(n > 1500 && diff <= 3, "{n} pixels, up to {diff} apart");
        // Nothing beyond a pixel of the corners' bounds.
        for (i, px) in ours.data().chunks_exact(4).enumerate() {
            let (x, y) = ((i % 200) as f32 + 0.5, (i / 200) as f32 + 0.5);
            if !(12.5..=151.7).contains(&x) || !(29.1..=106.2).contains(&y) {
                assert_eq!(px[3], 0, "({x}, {y})");
            }
        }
    }

    #[test]
    fn a_ball_matches_tiny_skia_in_area_and_colour() {
        let (centre, radius) = (Pt::new(60.4, 50.2), 31.0);
        let focus = Pt::new(centre.x - 0.35 * radius, centre.y - 0.35 * radius);
        let mut ours = Pixmap::new(120, 100).unwrap();
        assert!(Shading::new().fill_disc(
            &mut ours,
            centre,
            radius,
            &Fill::Radial { focus, centre, radius, stops: stops() }
        ));
        let mut theirs = Pixmap::new(120, 100).unwrap();
        let shader = RadialGradient::new(
            Point::from_xy(focus.x, focus.y),
            0.0,
            Point::from_xy(centre.x, centre.y),
            radius,
            skia_stops(),
            SpreadMode::Pad,
            Transform::identity(),
        )
        .unwrap();
        let paint = tiny_skia::Paint { shader, ..Default::default() };
        let circle = PathBuilder::from_circle(centre.x, centre.y, radius).unwrap();
        theirs.fill_path(&circle, &paint, FillRule::Winding, Transform::identity(), None);
        let area = std::f64::consts::PI * f64::from(radius).powi(2);
        assert!((ink(&ours) - area).abs() < 0.005 * area, "ours {} px² against {area}", ink(&ours));
        let (diff, n) = interior_difference(&ours, &theirs);
        assert!(n > 2500 && diff <= 3, "{n} pixels, up to {diff} apart");
        assert!(ours.data()[4 * (50 * 120 + 27) + 3] == 0 && ours.data()[4 * (50 * 120 + 94) + 3] == 0);
    }

    #[test]
    fn the_table_is_the_gradient_at_its_steps() {
        let stop = |offset, color| Stop { offset, color };
        let sets = [
            stops(),
            vec![stop(0.2, [0, 0, 0, 255]), stop(0.2, [255, 255, 255, 255]), stop(0.7, [10, 200, 30, 128])],
            vec![stop(0.5, [9, 9, 9, 9])],
            vec![],
        ];
        for s in &sets {
            let t = Table::of(s);
            assert_eq!(t.opaque, !s.is_empty() && s.iter().all(|stop| stop.color[3] == 255));
            for (k, c) in t.colors.iter().enumerate() {
                let want = crate::primitive::gradient_at(s, k as f32 / (STEPS - 1) as f32);
                assert_eq!(*c, want, "step {k} of {s:?}");
            }
        }
    }

    #[test]
    fn a_sharp_corner_is_not_painted_past_its_corner() {
        // A sliver: its corner at x = 10 is 5.7° wide.
        let sliver = [Pt::new(10.0, 50.5), Pt::new(110.0, 45.5), Pt::new(110.0, 55.5)];
        let mut p = Pixmap::new(130, 100).unwrap();
        let fill = Fill::Linear { from: Pt::new(0.0, 45.0), to: Pt::new(0.0, 56.0), stops: stops() };
        assert!(Shading::new().fill_convex(&mut p, &sliver, &fill));
        for (i, px) in p.data().chunks_exact(4).enumerate() {
            let x = (i % 130) as f32 + 0.5;
            assert!(px[3] == 0 || x >= 9.5, "pixel at {x} painted past the corner at 10");
        }
        // 100 × 10 / 2 px², within what antialiasing at the tip can shift.
        assert!((ink(&p) - 500.0).abs() < 10.0, "{} px²", ink(&p));
    }

    #[test]
    fn shapes_it_cannot_paint_are_left_to_the_caller() {
        let mut p = Pixmap::new(50, 50).unwrap();
        let solid = Fill::Solid([255, 0, 0, 255]);
        let concave = [Pt::new(0.0, 0.0), Pt::new(40.0, 0.0), Pt::new(10.0, 10.0), Pt::new(0.0, 40.0)];
        assert!(!Shading::new().fill_convex(&mut p, &concave, &solid));
        assert!(!Shading::new().fill_convex(&mut p, &[Pt::new(0.0, 0.0), Pt::new(5.0, 5.0)], &solid));
        let nan = [Pt::new(0.0, 0.0), Pt::new(f32::NAN, 0.0), Pt::new(0.0, 9.0)];
        assert!(!Shading::new().fill_convex(&mut p, &nan, &solid));
        let flat = Fill::Linear { from: Pt::new(1.0, 1.0), to: Pt::new(1.0, 1.0), stops: stops() };
        assert!(!Shading::new().fill_convex(&mut p, &[Pt::new(0.0, 0.0), Pt::new(9.0, 0.0), Pt::new(0.0, 9.0)], &flat));
        let outside =
            Fill::Radial { focus: Pt::new(0.0, 0.0), centre: Pt::new(20.0, 20.0), radius: 5.0, stops: stops() };
        assert!(!Shading::new().fill_disc(&mut p, Pt::new(20.0, 20.0), 5.0, &outside));
        assert!(!Shading::new().fill_disc(&mut p, Pt::new(20.0, 20.0), f32::INFINITY, &solid));
        assert!(!Shading::new().fill_disc(&mut p, Pt::new(20.0, 20.0), 0.3, &solid));
        // A pentagram turns the same way at every corner, but twice round.
        let star: Vec<Pt> = (0..5)
            .map(|k| std::f32::consts::TAU * (2 * k) as f32 / 5.0)
            .map(|a| Pt::new(25.0 + 20.0 * a.sin(), 25.0 - 20.0 * a.cos()))
            .collect();
        assert!(!Shading::new().fill_convex(&mut p, &star, &solid));
        // Thinner than a pixel across, and too large to compute with.
        let thin = [Pt::new(5.0, 5.0), Pt::new(40.0, 5.0), Pt::new(40.0, 5.6), Pt::new(5.0, 5.6)];
        assert!(!Shading::new().fill_convex(&mut p, &thin, &solid));
        let huge = [Pt::new(-2e19, -2e19), Pt::new(2e19, -2e19), Pt::new(2e19, 2e19), Pt::new(-2e19, 2e19)];
        assert!(!Shading::new().fill_convex(&mut p, &huge, &solid));
        assert!(p.data().iter().all(|&b| b == 0));
        // Either winding is one shape.
        let cw = [Pt::new(5.0, 5.0), Pt::new(30.0, 5.0), Pt::new(30.0, 20.0), Pt::new(5.0, 20.0)];
        let mut ccw_pixmap = Pixmap::new(50, 50).unwrap();
        assert!(Shading::new().fill_convex(&mut p, &cw, &solid));
        let ccw: Vec<Pt> = cw.iter().rev().copied().collect();
        assert!(Shading::new().fill_convex(&mut ccw_pixmap, &ccw, &solid));
        assert_eq!(p.data(), ccw_pixmap.data());
        assert!((ink(&p) - 25.0 * 15.0).abs() < 1e-9);
    }
}
