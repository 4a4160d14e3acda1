//! Rectangles of pixels: what a frame's foreground may cover, and what may have changed since
//! the previous frame (so that only those pixels are restored, quantized and compared).

/// The pixels `[x0, x1) × [y0, y1)` of a picture; empty when `x0 ≥ x1` or `y0 ≥ y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelBox {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl PixelBox {
    /// No pixel.
    pub const EMPTY: PixelBox = PixelBox { x0: 0, y0: 0, x1: 0, y1: 0 };

    /// Every pixel of a `width` × `height` picture.
    pub fn full(width: u32, height: u32) -> Self {
        Self { x0: 0, y0: 0, x1: width, y1: height }
    }

    /// Whether it holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// The pixels of a `width` × `height` picture that a shape within `[min, max]` (px) can
    /// touch when it reaches up to `margin` px beyond (antialiasing, half a stroke); the whole
    /// picture when a coordinate is not finite (nothing is assumed of such a shape).
    pub fn covering(min: (f32, f32), max: (f32, f32), margin: f32, width: u32, height: u32) -> Self {
        if ![min.0, min.1, max.0, max.1, margin].iter().all(|v| v.is_finite()) {
            return Self::full(width, height);
        }
        let clamp = |v: f32, limit: u32| v.clamp(0.0, limit as f32) as u32;
        let b = Self {
            x0: clamp((min.0 - margin).floor(), width),
            y0: clamp((min.1 - margin).floor(), height),
            x1: clamp((max.0 + margin).ceil() + 1.0, width),
            y1: clamp((max.1 + margin).ceil() + 1.0, height),
        };
        if b.is_empty() { Self::EMPTY } else { b }
    }

    /// The smallest box holding both.
    pub fn union(self, other: PixelBox) -> Self {
        match (self.is_empty(), other.is_empty()) {
            (true, _) => other,
            (_, true) => self,
            _ => Self {
                x0: self.x0.min(other.x0),
                y0: self.y0.min(other.y0),
                x1: self.x1.max(other.x1),
                y1: self.y1.max(other.y1),
            },
        }
    }

    /// Columns, px.
    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    /// Rows, px.
    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }

    /// Pixels.
    pub fn area(&self) -> u64 {
        u64::from(self.width()) * u64::from(self.height())
    }

    /// The index ranges of its rows in a row-major buffer of `stride` items per row and
    /// `bytes` items per pixel.
    pub fn rows(&self, stride: usize, bytes: usize) -> impl Iterator<Item = std::ops::Range<usize>> + use<> {
        let (x0, x1) = (self.x0 as usize * bytes, self.x1.max(self.x0) as usize * bytes);
        let row = stride * bytes;
        (self.y0 as usize..self.y1.max(self.y0) as usize).map(move |y| y * row + x0..y * row + x1)
    }
}

impl PixelBox {
    /// Whether the two share a pixel.
    pub fn intersects(&self, other: &PixelBox) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// Whether `(x, y)` is one of its pixels.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        (self.x0..self.x1).contains(&x) && (self.y0..self.y1).contains(&y)
    }
}

/// Boxes of pixels, which may overlap: a box added merges with one it meets when their union
/// holds no more pixels than the two apart (so merging never adds pixels to visit), and stays
/// beside it otherwise. What a frame's text in two corners, its pendulum and a trail covered
/// piece by piece cover is a few small boxes, not one large one. A pixel in two boxes is visited
/// twice; every use here (restoring, quantizing, comparing) gives the same result for it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PixelBoxes(Vec<PixelBox>);

impl PixelBoxes {
    /// Every pixel of a `width` × `height` picture.
    pub fn full(width: u32, height: u32) -> Self {
        let mut all = Self::default();
        all.add(PixelBox::full(width, height));
        all
    }

    /// Adds the pixels of `b` (merged with the boxes whose union with it is no larger than
    /// the two apart).
    pub fn add(&mut self, mut b: PixelBox) {
        if b.is_empty() {
            return;
        }
        while let Some(i) = self.0.iter().position(|o| o.union(b).area() <= o.area() + b.area()) {
            b = b.union(self.0.swap_remove(i));
        }
        self.0.push(b);
    }

    /// Adds the pixels a chain of points joined by strokes can touch when the strokes reach
    /// `margin` px beyond the points: a box for every few links, so that a long thin curve is
    /// not covered by its whole bounding box.
    pub fn add_chain(&mut self, points: &[(f32, f32)], margin: f32, width: u32, height: u32) {
        /// Links of the chain per box.
        const LINKS: usize = 4;
        let cover = |piece: &[(f32, f32)]| {
            bounds(piece.iter().copied())
                .map_or(PixelBox::EMPTY, |(min, max)| PixelBox::covering(min, max, margin, width, height))
        };
        if points.len() < 2 {
            return self.add(cover(points));
        }
        for start in (0..points.len() - 1).step_by(LINKS) {
            self.add(cover(&points[start..(start + LINKS + 1).min(points.len())]));
        }
    }

    /// Adds every pixel of `other`.
    pub fn add_all(&mut self, other: &PixelBoxes) {
        for b in &other.0 {
            self.add(*b);
        }
    }

    /// The boxes (which may overlap).
    pub fn boxes(&self) -> &[PixelBox] {
        &self.0
    }

    /// Whether `(x, y)` is in one of the boxes.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        self.0.iter().any(|b| b.contains(x, y))
    }
}

/// The bounds `(min, max)` of some points, px.
pub fn bounds(points: impl IntoIterator<Item = (f32, f32)>) -> Option<((f32, f32), (f32, f32))> {
    points.into_iter().fold(None, |b, (x, y)| {
        Some(match b {
            None => ((x, y), (x, y)),
            Some(((x0, y0), (x1, y1))) => ((x0.min(x), y0.min(y)), (x1.max(x), y1.max(y))),
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_cover_their_shapes_and_stay_in_the_picture() {
        let b = PixelBox::covering((10.2, 20.7), (30.5, 40.0), 2.0, 100, 50);
        assert_eq!(b, PixelBox { x0: 8, y0: 18, x1: 34, y1: 43 });
        assert_eq!(
            PixelBox::covering((-50.0, -5.0), (500.0, 5.5), 1.0, 100, 50),
            PixelBox { x0: 0, y0: 0, x1: 100, y1: 8 }
        );
        assert!(PixelBox::covering((200.0, 0.0), (300.0, 5.0), 1.0, 100, 50).is_empty());
        assert_eq!(PixelBox::covering((f32::NAN, 0.0), (1.0, 1.0), 1.0, 100, 50), PixelBox::full(100, 50));
        let u = b.union(PixelBox { x0: 50, y0: 1, x1: 60, y1: 2 });
        assert_eq!(u, PixelBox { x0: 8, y0: 1, x1: 60, y1: 43 });
        assert_eq!(PixelBox::EMPTY.union(b), b);
        let rows: Vec<_> = PixelBox { x0: 1, y0: 2, x1: 3, y1: 4 }.rows(10, 4).collect();
        assert_eq!(rows, vec![84..92, 124..132]);
        assert_eq!(PixelBox::EMPTY.rows(10, 4).count(), 0);
    }

    #[test]
    fn boxes_merge_only_when_the_union_is_no_larger_than_the_two() {
        let b = |x0, y0, x1, y1| PixelBox { x0, y0, x1, y1 };
        let mut set = PixelBoxes::default();
        set.add(b(0, 0, 10, 10));
        set.add(b(50, 50, 60, 60));
        set.add(PixelBox::EMPTY);
        assert_eq!(set.boxes().len(), 2);
        // Side by side, the union is exactly the two: one box.
        set.add(b(10, 0, 20, 10));
        assert_eq!(set.boxes(), &[b(50, 50, 60, 60), b(0, 0, 20, 10)]);
        // Inside another: nothing new.
        set.add(b(2, 2, 5, 5));
        assert_eq!(set.boxes().len(), 2);
        // Overlapping but their union would be much larger: kept apart, the shared pixels
        // covered twice.
        set.add(b(15, 5, 52, 8));
        assert_eq!(set.boxes().len(), 3);
        assert!(set.contains(51, 7) && set.contains(19, 9) && !set.contains(30, 20));
        // This one fills the square the three span, and then some: one box.
        set.add(b(0, 0, 60, 61));
        assert_eq!(set.boxes(), &[b(0, 0, 60, 61)]);
        assert!(set.contains(59, 0) && !set.contains(60, 0));
        assert_eq!(PixelBoxes::full(4, 3).boxes(), &[b(0, 0, 4, 3)]);
    }

    #[test]
    fn a_chain_is_covered_piece_by_piece_and_wholly() {
        // A diagonal of 41 points, 5 px apart: far fewer pixels than its bounding box.
        let points: Vec<(f32, f32)> = (0..41).map(|k| (5.0 * k as f32, 5.0 * k as f32)).collect();
        let mut set = PixelBoxes::default();
        set.add_chain(&points, 3.0, 400, 400);
        let area: u64 = set.boxes().iter().map(PixelBox::area).sum();
        assert!(set.boxes().len() >= 10 && area < 40_000 / 4, "{} boxes, {area} px", set.boxes().len());
        // Every pixel within the margin of a link is covered.
        for k in 0..400 {
            let s = k as f32 * 0.5;
            for (dx, dy) in [(0.0, 0.0), (2.9, -2.9), (-2.9, 2.9)] {
                let (x, y) = ((s + dx).round() as u32, (s + dy).round() as u32);
                assert!(set.contains(x, y), "({x}, {y})");
            }
        }
        let mut one = PixelBoxes::default();
        one.add_chain(&[(10.0, 10.0)], 1.0, 400, 400);
        assert_eq!(one.boxes(), &[PixelBox { x0: 9, y0: 9, x1: 12, y1: 12 }]);
        let mut none = PixelBoxes::default();
        none.add_chain(&[], 1.0, 400, 400);
        assert!(none.boxes().is_empty());
    }
}
