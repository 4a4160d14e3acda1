//! Text on frames: glyphs rasterized once with ab_glyph from the bundled font, then blended.

use std::collections::HashMap;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use tiny_skia::Pixmap;

use crate::pixel_box::PixelBox;

/// DejaVu Sans (see `assets/fonts/DejaVu-LICENSE.txt`), for the frames and the plots.
pub const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// A glyph's coverage mask and metrics at one size.
struct GlyphMask {
    /// Offset of the mask from the pen position, px.
    left: i32,
    top: i32,
    width: usize,
    height: usize,
    coverage: Vec<u8>,
    advance: f32,
}

/// Rasterizes and caches glyphs of one font at one size.
pub struct TextRenderer {
    font: FontRef<'static>,
    scale: PxScale,
    cache: HashMap<char, GlyphMask>,
}

impl TextRenderer {
    /// The bundled font at `size_px`.
    pub fn new(size_px: f32) -> Self {
        let font = match FontRef::try_from_slice(FONT) {
            Ok(f) => f,
            // The font is compiled in and known to parse; a corrupt build would fail its tests.
            Err(_) => unreachable!("the bundled font parses"),
        };
        Self { font, scale: PxScale::from(size_px), cache: HashMap::new() }
    }

    /// Line height, px.
    pub fn line_height(&self) -> f32 {
        let s = self.font.as_scaled(self.scale);
        s.ascent() - s.descent() + s.line_gap()
    }

    fn glyph(&mut self, c: char) -> &GlyphMask {
        let (font, scale) = (&self.font, self.scale);
        self.cache.entry(c).or_insert_with(|| {
            let scaled = font.as_scaled(scale);
            let id = font.glyph_id(c);
            let advance = scaled.h_advance(id);
            let glyph = id.with_scale_and_position(scale, point(0.0, scaled.ascent()));
            match font.outline_glyph(glyph) {
                Some(outline) => {
                    let b = outline.px_bounds();
                    let (width, height) = (b.width() as usize, b.height() as usize);
                    let mut coverage = vec![0u8; width * height];
                    outline.draw(|x, y, c| {
                        let i = y as usize * width + x as usize;
                        if i < coverage.len() {
                            coverage[i] = (c.clamp(0.0, 1.0) * 255.0) as u8;
                        }
                    });
                    GlyphMask { left: b.min.x as i32, top: b.min.y as i32, width, height, coverage, advance }
                }
                None => GlyphMask { left: 0, top: 0, width: 0, height: 0, coverage: Vec::new(), advance },
            }
        })
    }

    /// Width of `text`, px.
    pub fn width(&mut self, text: &str) -> f32 {
        text.chars().map(|c| self.glyph(c).advance).sum()
    }

    /// Draws `text` with its top-left corner at `(x, y)` in an opaque colour; returns the pixels
    /// its glyphs cover.
    pub fn draw(&mut self, pixmap: &mut Pixmap, text: &str, x: f32, y: f32, rgb: [u8; 3]) -> PixelBox {
        let (w, h) = (pixmap.width() as i32, pixmap.height() as i32);
        let mut touched = PixelBox::EMPTY;
        let mut pen = x;
        for c in text.chars() {
            let (gx, gy) = (pen.round() as i32, y.round() as i32);
            let g = self.glyph(c);
            let clamp = |v: i32, limit: i32| v.clamp(0, limit) as u32;
            let (left, top) = (gx + g.left, gy + g.top);
            let glyph = PixelBox {
                x0: clamp(left, w),
                y0: clamp(top, h),
                x1: clamp(left + g.width as i32, w),
                y1: clamp(top + g.height as i32, h),
            };
            if !glyph.is_empty() {
                touched = touched.union(glyph);
            }
            let data = pixmap.data_mut();
            for row in 0..g.height {
                let py = gy + g.top + row as i32;
                if py < 0 || py >= h {
                    continue;
                }
                for col in 0..g.width {
                    let px = gx + g.left + col as i32;
                    let a = g.coverage[row * g.width + col] as u32;
                    if px < 0 || px >= w || a == 0 {
                        continue;
                    }
                    let i = 4 * (py * w + px) as usize;
                    for k in 0..3 {
                        let dst = data[i + k] as u32;
                        data[i + k] = ((rgb[k] as u32 * a + dst * (255 - a) + 127) / 255) as u8;
                    }
                }
            }
            pen += g.advance;
        }
        touched
    }
}
