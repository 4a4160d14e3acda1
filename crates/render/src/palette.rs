//! A fixed 256-colour palette for a whole animation, learned once from a few sample frames
//! (NeuQuant), and a 5-6-5-bit lookup table that maps every pixel to it in one load.

use tiny_skia::Pixmap;

use crate::pixel_box::PixelBoxes;

/// Palette index reserved for pixels that did not change since the previous frame.
pub const TRANSPARENT: u8 = 255;

/// Size of the lookup table: 5 bits red, 6 green, 5 blue.
const LUT_SIZE: usize = 1 << 16;

/// Maps RGB pixels to palette indices.
pub struct Quantizer {
    palette: Vec<u8>,
    lut: Box<[u8; LUT_SIZE]>,
}

/// The table cell of a colour: 5 bits red, 6 green, 5 blue, `(r >> 3) << 11 | (g >> 2) << 5 | b >> 3`,
/// of a pixel's four bytes read as one little-endian word (no bounds check on the table: the key is
/// below [`LUT_SIZE`] by construction).
#[inline(always)]
fn key_of(p: &[u8]) -> usize {
    let v = match p {
        [r, g, b, _] => u32::from_le_bytes([*r, *g, *b, 0]),
        _ => 0,
    } as usize;
    (((v >> 3) & 0x1F) << 11 | ((v >> 10) & 0x3F) << 5 | ((v >> 19) & 0x1F)) & (LUT_SIZE - 1)
}

impl Quantizer {
    /// Learns a palette from sample frames, plus `key_colors` (small but important objects,
    /// each given weight as if it covered a few thousand pixels).
    pub fn from_samples(samples: &[Pixmap], key_colors: &[[u8; 3]]) -> Self {
        let mut pixels = Vec::new();
        for c in key_colors {
            for _ in 0..3000 {
                pixels.extend_from_slice(&[c[0], c[1], c[2], 255]);
            }
        }
        for s in samples {
            // Every sixth pixel is plenty for NeuQuant (six frames of mostly sky and floor; the
            // small objects come in as key colours) and keeps this quick.
            for px in s.data().chunks_exact(4).step_by(6) {
                pixels.extend_from_slice(&[px[0], px[1], px[2], 255]);
            }
        }
        // 255 colours: index 255 is kept for "unchanged" (transparent) pixels. Sample factor 30
        // (NeuQuant's fastest) learns from every 30th of these: the frames differed from those
        // of factor 10 by nothing visible, and factor 10 made the palette a noticeable part of
        // `run --all`'s CPU time.
        let quant = color_quant::NeuQuant::new(30, 255, &pixels);
        let mut palette = quant.color_map_rgb();
        palette.resize(3 * 256, 0);
        // The colours by channel, so that the search below runs on vector lanes: each
        // candidate's distance and index packed as `distance << 8 | index`, the least wins (the
        // first of equal distances, as a scan would pick).
        let channel = |k: usize| -> Vec<i32> {
            palette[..3 * TRANSPARENT as usize].iter().skip(k).step_by(3).map(|&v| i32::from(v)).collect()
        };
        let (reds, greens, blues) = (channel(0), channel(1), channel(2));
        let mut lut = Box::new([0u8; LUT_SIZE]);
        for (k, slot) in lut.iter_mut().enumerate() {
            // Centre of the table cell.
            let r = (((k >> 11) & 31) << 3 | 4) as i32;
            let g = (((k >> 5) & 63) << 2 | 2) as i32;
            let b = ((k & 31) << 3 | 4) as i32;
            let best = (0..reds.len() as i32)
                .zip(reds.iter().zip(&greens).zip(&blues))
                .map(|(i, ((cr, cg), cb))| {
                    // Weighted to the eye's sensitivity (at most 9 · 255², well below 2²³).
                    let d = 3 * (cr - r) * (cr - r) + 4 * (cg - g) * (cg - g) + 2 * (cb - b) * (cb - b);
                    d << 8 | i
                })
                .min()
                .unwrap_or(0);
            *slot = (best & 0xFF) as u8;
        }
        Self { palette, lut }
    }

    /// The palette, `[r, g, b]` × 256.
    pub fn palette(&self) -> &[u8] {
        &self.palette
    }

    /// Palette indices of every pixel of an opaque pixmap.
    pub fn indices(&self, pixmap: &Pixmap, out: &mut Vec<u8>) {
        out.clear();
        out.extend(pixmap.data().chunks_exact(4).map(|p| self.lut[key_of(p)]));
    }

    /// Updates `out`, the palette indices of an earlier picture of the same size, to those of
    /// `pixmap` where `area` says pixels may have changed (all of them when `out` is of another
    /// size).
    pub fn update_indices(&self, pixmap: &Pixmap, area: &PixelBoxes, out: &mut Vec<u8>) {
        if out.len() != pixmap.data().len() / 4 {
            return self.indices(pixmap, out);
        }
        let stride = pixmap.width() as usize;
        let rows = area.boxes().iter().flat_map(|b| b.rows(stride, 1).zip(b.rows(stride, 4)));
        for (row, rgba) in rows {
            for (i, p) in out[row].iter_mut().zip(pixmap.data()[rgba].chunks_exact(4)) {
                *i = self.lut[key_of(p)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_key_of_a_pixel_is_its_5_6_5_bit_cell() {
        for r in (0..=255u8).step_by(3) {
            for g in (0..=255u8).step_by(5) {
                for b in [0u8, 7, 8, 100, 255] {
                    let want = ((r as usize >> 3) << 11) | ((g as usize >> 2) << 5) | (b as usize >> 3);
                    assert_eq!(key_of(&[r, g, b, 255 - b]), want, "({r}, {g}, {b})");
                }
            }
        }
    }
}
