//! What the painters that compute their own coverage ([`crate::stroke`], [`crate::shade`])
//! share: source-over blending of a straight-alpha colour onto premultiplied RGBA8 pixels
//! (tiny-skia's pixmap layout) in whole steps of alpha, and the pixels whose centres lie in a
//! range.

/// `v / 255` rounded to nearest, for `v ≤ 255 · 255`.
#[inline(always)]
pub(crate) fn div255(v: u32) -> u32 {
    ((v + 128) * 257) >> 16
}

/// Paints `color` (straight alpha) over the premultiplied pixel `px` where the shape covers
/// `coverage` (0 to 1) of it: `a = alpha · coverage` in 255ths, then `a/255` of the colour and
/// `(255 − a)/255` of what is there, each channel rounded.
#[inline(always)]
pub(crate) fn source_over(px: &mut [u8], color: [u8; 4], coverage: f32) {
    let a = (f32::from(color[3]) * coverage + 0.5) as u32;
    let src = [color[0], color[1], color[2], 255].map(u32::from);
    for (d, s) in px.iter_mut().zip(src) {
        *d = div255(s * a + u32::from(*d) * (255 - a)) as u8;
    }
}

/// The columns (or rows) of a picture `n` px wide (or high) whose centres `x + 1/2` lie within
/// `[lo, hi]` (without `ceil`/`floor`, which are library calls on baseline x86-64).
#[inline(always)]
pub(crate) fn centres_within(lo: f32, hi: f32, n: u32) -> std::ops::Range<usize> {
    let (first, end) = ((lo - 0.5).clamp(0.0, n as f32), (hi + 0.5).clamp(0.0, n as f32));
    // Both are at least 0, where `as` truncates downwards: rounding `first` up takes one more
    // when it had a fraction.
    let x0 = first as usize + usize::from((first as usize as f32) < first);
    x0..(end as usize).max(x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_within_a_range_are_those_of_its_pixels() {
        assert_eq!(centres_within(2.5, 5.5, 10), 2..6);
        assert_eq!(centres_within(2.6, 5.4, 10), 3..5);
        assert_eq!(centres_within(-3.0, 0.4, 10), 0..0);
        assert_eq!(centres_within(-3.0, 0.5, 10), 0..1);
        assert_eq!(centres_within(8.0, f32::INFINITY, 10), 8..10);
        assert_eq!(centres_within(f32::NEG_INFINITY, f32::INFINITY, 10), 0..10);
        assert_eq!(centres_within(6.0, 4.0, 10), 6..6);
        assert!(centres_within(f32::INFINITY, f32::NEG_INFINITY, 10).is_empty());
    }

    #[test]
    fn div255_rounds_to_nearest() {
        for v in 0..=255 * 255 {
            assert_eq!(div255(v), (f64::from(v) / 255.0).round() as u32, "{v}");
        }
    }

    #[test]
    fn full_cover_replaces_half_cover_mixes_none_keeps() {
        let mut px = [10, 20, 30, 255];
        source_over(&mut px, [200, 100, 0, 255], 1.0);
        assert_eq!(px, [200, 100, 0, 255]);
        source_over(&mut px, [0, 0, 0, 255], 0.5);
        assert_eq!(px, [100, 50, 0, 255]);
        source_over(&mut px, [255, 255, 255, 255], 0.0);
        assert_eq!(px, [100, 50, 0, 255]);
        // Onto a transparent pixel: the colour premultiplied by its alpha.
        let mut clear = [0, 0, 0, 0];
        source_over(&mut clear, [255, 0, 0, 128], 1.0);
        assert_eq!(clear, [128, 0, 0, 128]);
    }
}
