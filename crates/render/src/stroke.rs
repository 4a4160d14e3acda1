//! Polylines with round caps and joins, and separate segments with flat ends (the floor's grid),
//! painted by each pixel centre's distance to the nearest segment: a pixel at distance d from the
//! line gets coverage `clamp(w/2 + 1/2 − d, 0, 1)` (times, for a flat end, how far inside it).
//!
//! The animation's trail, shadows and ghost are strokes two to ten pixels wide. tiny-skia fills a
//! stroke's outline with a supersampling scan converter whose spans, on so thin a shape, are a
//! pixel or two each, and it blends each span through its pipeline: the trail alone was a large
//! part of a frame's painting. Here every segment writes its coverage into a mask (the largest
//! where segments meet or the line crosses itself, so that a translucent stroke is blended once
//! per pixel, as a filled outline is), and the mask is then blended and cleared segment by segment.

use tiny_skia::Pixmap;

use crate::pixel_box::{PixelBox, PixelBoxes};
use crate::primitive::{Pt, Rgba};
use crate::raster::{centres_within, source_over};

/// Coverage of the pixels of the stroke being painted, zero everywhere between strokes.
#[derive(Debug, Default)]
pub struct StrokeMask {
    coverage: Vec<f32>,
}

impl StrokeMask {
    /// A mask with nothing allocated yet (it takes the size of the first pixmap painted).
    pub fn new() -> Self {
        Self::default()
    }

    /// Strokes `points` (px) `width` px wide in `color` (straight alpha) over `pixmap`, and adds
    /// the pixels it may have touched to `touched`. A single point is a round dot; a polyline
    /// with a coordinate that is not finite, or a width that is not positive, draws nothing.
    pub fn stroke(&mut self, pixmap: &mut Pixmap, points: &[Pt], width: f32, color: Rgba, touched: &mut PixelBoxes) {
        let finite = points.iter().all(|p| p.x.is_finite() && p.y.is_finite());
        if points.is_empty() || !finite || !(width > 0.0 && width.is_finite()) {
            return;
        }
        let (w, h) = (pixmap.width(), pixmap.height());
        self.fit(w, h);
        // A stroke thinner than a pixel is drawn one pixel wide and that much fainter.
        let (half, faint) = (0.5 * width.max(1.0), width.min(1.0));
        let segments = (0..points.len().saturating_sub(1).max(1)).map(|k| Segment {
            a: points[k],
            b: points[(k + 1).min(points.len() - 1)],
            reach: half + 0.5,
            flat: false,
        });
        self.paint(pixmap, segments, faint, color);
        // What the frame reports: a box for every few links (wider than the segments' boxes).
        let chain: Vec<(f32, f32)> = points.iter().map(|p| (p.x, p.y)).collect();
        touched.add_chain(&chain, half + 2.0, w, h);
    }

    /// Strokes separate segments (a grid) `width` px wide with flat ends in `color` over
    /// `pixmap`, where they cross blended once, and adds the pixels they may have touched to
    /// `touched` (one box). Segments of zero length, and all of them when a coordinate is not
    /// finite or the width is not positive, draw nothing.
    pub fn segments(
        &mut self,
        pixmap: &mut Pixmap,
        segments: &[[Pt; 2]],
        width: f32,
        color: Rgba,
        touched: &mut PixelBoxes,
    ) {
        let finite = segments.iter().flatten().all(|p| p.x.is_finite() && p.y.is_finite());
        if !(finite && width > 0.0 && width.is_finite()) {
            return;
        }
        let (w, h) = (pixmap.width(), pixmap.height());
        self.fit(w, h);
        let (half, faint) = (0.5 * width.max(1.0), width.min(1.0));
        let links = segments.iter().map(|&[a, b]| Segment { a, b, reach: half + 0.5, flat: true });
        self.paint(pixmap, links, faint, color);
        let points = segments.iter().flatten().map(|p| (p.x, p.y));
        if let Some((min, max)) = crate::pixel_box::bounds(points) {
            touched.add(PixelBox::covering(min, max, half + 2.0, w, h));
        }
    }

    /// A mask of the picture's size, zero everywhere.
    fn fit(&mut self, w: u32, h: u32) {
        let size = w as usize * h as usize;
        if self.coverage.len() != size {
            self.coverage = vec![0.0; size];
        }
    }

    /// Covers the segments in the mask, then blends the mask: each pixel once, at the first
    /// visit of its segments' pixels, which clears it.
    fn paint(&mut self, pixmap: &mut Pixmap, segments: impl Iterator<Item = Segment> + Clone, faint: f32, color: Rgba) {
        let (w, h) = (pixmap.width(), pixmap.height());
        for s in segments.clone() {
            self.cover(&s, faint, w, h);
        }
        let data = pixmap.data_mut();
        for s in segments {
            for (y, xs) in s.pixels(w, h) {
                let row = y * w as usize;
                let pixels = data[4 * (row + xs.start)..4 * (row + xs.end)].chunks_exact_mut(4);
                for (cov, px) in self.coverage[row + xs.start..row + xs.end].iter_mut().zip(pixels) {
                    if *cov > 0.0 {
                        source_over(px, color, *cov);
                        *cov = 0.0;
                    }
                }
            }
        }
    }

    /// Writes into the mask the coverage of the segment's capsule (or, with flat ends, of its
    /// rectangle), scaled by `faint`, where it exceeds what is there.
    fn cover(&mut self, s: &Segment, faint: f32, w: u32, h: u32) {
        let (a, b) = (s.a, s.b);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len2 = dx * dx + dy * dy;
        let inv = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
        if s.flat {
            if len2 > 0.0 {
                self.cover_flat(s, len2.sqrt(), faint, w, h);
            }
            return;
        }
        for (y, xs) in s.pixels(w, h) {
            let py = y as f32 + 0.5 - a.y;
            let row = y * w as usize;
            for (x, cov) in (xs.start..).zip(&mut self.coverage[row + xs.start..row + xs.end]) {
                let px = x as f32 + 0.5 - a.x;
                // The nearest point of the segment, as a fraction of the way from a to b.
                let t = ((px * dx + py * dy) * inv).clamp(0.0, 1.0);
                let (ex, ey) = (px - t * dx, py - t * dy);
                let c = (s.reach - (ex * ex + ey * ey).sqrt()).clamp(0.0, 1.0) * faint;
                *cov = cov.max(c);
            }
        }
    }

    /// [`Self::cover`] for a segment of length `len` > 0 with flat ends: the coverage across
    /// (by the distance to the line) times the coverage along (by how far inside the ends).
    fn cover_flat(&mut self, s: &Segment, len: f32, faint: f32, w: u32, h: u32) {
        let (a, b) = (s.a, s.b);
        let (ux, uy) = ((b.x - a.x) / len, (b.y - a.y) / len);
        for (y, xs) in s.pixels(w, h) {
            let py = y as f32 + 0.5 - a.y;
            let row = y * w as usize;
            for (x, cov) in (xs.start..).zip(&mut self.coverage[row + xs.start..row + xs.end]) {
                let px = x as f32 + 0.5 - a.x;
                let along = px * ux + py * uy;
                let across = (px * uy - py * ux).abs();
                let inside = along.min(len - along);
                let c = (s.reach - across).clamp(0.0, 1.0) * (inside + 0.5).clamp(0.0, 1.0) * faint;
                *cov = cov.max(c);
            }
        }
    }
}

/// One link of a polyline (or a separate segment), how far from it (px) a pixel centre can be
/// covered, and whether its ends are flat (cut square at the end points) rather than round.
#[derive(Debug, Clone, Copy)]
struct Segment {
    a: Pt,
    b: Pt,
    reach: f32,
    flat: bool,
}

impl Segment {
    /// The rows of a `w` × `h` picture, each with its columns, whose pixel centres may be within
    /// reach: a row's columns are those within reach across of the part of the segment within
    /// reach up or down (a long slanted segment is not visited over its whole bounding box).
    fn pixels(&self, w: u32, h: u32) -> impl Iterator<Item = (usize, std::ops::Range<usize>)> + use<> {
        let (a, b, r) = (self.a, self.b, self.reach);
        let ys = centres_within(a.y.min(b.y) - r, a.y.max(b.y) + r, h);
        let dy = b.y - a.y;
        ys.map(move |y| {
            let (lo, hi) = (y as f32 + 0.5 - r, y as f32 + 0.5 + r);
            // The fractions of the way from a to b between which the segment is within the band.
            let (t0, t1) = if dy == 0.0 {
                if (lo..=hi).contains(&a.y) { (0.0, 1.0) } else { (1.0, 0.0) }
            } else {
                let (u, v) = ((lo - a.y) / dy, (hi - a.y) / dy);
                (u.min(v).max(0.0), u.max(v).min(1.0))
            };
            if t0 > t1 {
                return (y, 0..0);
            }
            let (xa, xb) = (a.x + t0 * (b.x - a.x), a.x + t1 * (b.x - a.x));
            (y, centres_within(xa.min(xb) - r, xa.max(xb) + r, w))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paint(points: &[Pt], width: f32, color: Rgba) -> (Pixmap, PixelBoxes) {
        let mut pixmap = Pixmap::new(120, 80).unwrap();
        let mut touched = PixelBoxes::default();
        StrokeMask::new().stroke(&mut pixmap, points, width, color, &mut touched);
        (pixmap, touched)
    }

    /// Σ alpha / 255 over the picture: the stroke's area in px² for an opaque colour.
    fn ink(p: &Pixmap) -> f64 {
        p.data().chunks_exact(4).map(|px| f64::from(px[3]) / 255.0).sum()
    }

    #[test]
    fn a_stroke_covers_its_area_and_nothing_beyond_its_reach() {
        // A slanted line of length 50 and width 4, round caps: 50·4 + π·2² px².
        let (a, b) = (Pt::new(20.3, 15.7), Pt::new(60.3, 45.7));
        let (p, touched) = paint(&[a, b], 4.0, [200, 30, 30, 255]);
        let want = 50.0 * 4.0 + std::f64::consts::PI * 4.0;
        assert!((ink(&p) - want).abs() < 0.01 * want, "{} px² against {want}", ink(&p));
        for (i, px) in p.data().chunks_exact(4).enumerate() {
            let (x, y) = ((i % 120) as f32 + 0.5, (i / 120) as f32 + 0.5);
            let t = (((x - a.x) * 40.0 + (y - a.y) * 30.0) / 2500.0).clamp(0.0, 1.0);
            let d = ((x - a.x - 40.0 * t).powi(2) + (y - a.y - 30.0 * t).powi(2)).sqrt();
            if d <= 1.5 {
                assert_eq!(px, [200, 30, 30, 255], "({x}, {y}) inside");
            }
            if d >= 2.5 {
                assert_eq!(px, [0, 0, 0, 0], "({x}, {y}) outside");
            }
            if px[3] > 0 {
                assert!(touched.contains(i as u32 % 120, i as u32 / 120), "({x}, {y}) not reported");
            }
        }
    }

    #[test]
    fn a_translucent_stroke_is_blended_once_where_it_crosses_or_turns_back() {
        let half = [0, 0, 255, 128];
        let (once, _) = paint(&[Pt::new(10.0, 40.0), Pt::new(100.0, 40.0)], 3.0, half);
        let (back, _) = paint(&[Pt::new(10.0, 40.0), Pt::new(100.0, 40.0), Pt::new(30.0, 40.0)], 3.0, half);
        assert_eq!(once.data(), back.data());
        let cross = [Pt::new(10.0, 10.0), Pt::new(70.0, 70.0), Pt::new(70.0, 10.0), Pt::new(10.0, 70.0)];
        let (x, _) = paint(&cross, 3.0, half);
        let centre = 4 * (40 * 120 + 40);
        assert_eq!(x.data()[centre + 2..centre + 4], [128, 128]);
    }

    #[test]
    fn separate_segments_have_flat_ends_and_cross_once() {
        let mut pixmap = Pixmap::new(120, 80).unwrap();
        let mut touched = PixelBoxes::default();
        let (a, b) = (Pt::new(10.0, 20.5), Pt::new(50.0, 20.5));
        let slanted = [Pt::new(60.3, 10.2), Pt::new(100.7, 60.9)];
        let white = [255, 255, 255, 255];
        StrokeMask::new().segments(&mut pixmap, &[[a, b], slanted, [a, a]], 3.0, white, &mut touched);
        // 40 × 3 px and √(40.4² + 50.7²) × 3 px, no caps; tiny-skia's butt stroke agrees.
        let want = 3.0 * (40.0 + f64::from(40.4f32.hypot(50.7)));
        assert!((ink(&pixmap) - want).abs() < 0.01 * want, "{} px² against {want}", ink(&pixmap));
        let mut theirs = Pixmap::new(120, 80).unwrap();
        let mut pb = tiny_skia::PathBuilder::new();
        for [p, q] in [[a, b], slanted] {
            pb.move_to(p.x, p.y);
            pb.line_to(q.x, q.y);
        }
        let paint = tiny_skia::Paint::default();
        let stroke = tiny_skia::Stroke { width: 3.0, ..tiny_skia::Stroke::default() };
        theirs.stroke_path(&pb.finish().unwrap(), &paint, &stroke, tiny_skia::Transform::identity(), None);
        assert!(
            (ink(&pixmap) - ink(&theirs)).abs() < 0.02 * want,
            "{} against tiny-skia's {}",
            ink(&pixmap),
            ink(&theirs)
        );
        // Nothing past the flat ends, beyond antialiasing.
        let alpha = |x: usize, y: usize| pixmap.data()[4 * (y * 120 + x) + 3];
        assert_eq!((alpha(8, 20), alpha(51, 20), alpha(30, 20)), (0, 0, 255));
        for (i, px) in pixmap.data().chunks_exact(4).enumerate() {
            if px[3] > 0 {
                assert!(touched.contains(i as u32 % 120, i as u32 / 120));
            }
        }
        // A translucent cross is blended once where the two meet.
        let mut cross = Pixmap::new(120, 80).unwrap();
        let x = [[Pt::new(10.0, 40.5), Pt::new(70.0, 40.5)], [Pt::new(40.5, 10.0), Pt::new(40.5, 70.0)]];
        StrokeMask::new().segments(&mut cross, &x, 3.0, [0, 0, 255, 128], &mut touched);
        assert_eq!(cross.data()[4 * (40 * 120 + 40) + 3], 128);
    }

    #[test]
    fn thin_strokes_fade_and_bad_ones_draw_nothing() {
        let line = [Pt::new(10.0, 20.5), Pt::new(90.0, 20.5)];
        let (thin, _) = paint(&line, 0.5, [255, 255, 255, 255]);
        assert!((ink(&thin) - 0.5 * 80.0).abs() < 2.0, "{}", ink(&thin));
        let (dot, touched) = paint(&[Pt::new(30.5, 30.5)], 6.0, [255, 255, 255, 255]);
        assert!((ink(&dot) - std::f64::consts::PI * 9.0).abs() < 1.0, "{}", ink(&dot));
        assert!(touched.contains(30, 30));
        for (points, width) in [(vec![Pt::new(f32::NAN, 1.0), Pt::new(5.0, 5.0)], 2.0), (line.to_vec(), 0.0)] {
            let (p, touched) = paint(&points, width, [255, 255, 255, 255]);
            assert_eq!(ink(&p), 0.0);
            assert!(touched.boxes().is_empty());
        }
        let (none, _) = paint(&[], 2.0, [255, 255, 255, 255]);
        assert_eq!(ink(&none), 0.0);
    }
}
