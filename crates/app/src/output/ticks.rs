//! Axis tick labels that tell their values apart on any range, as matplotlib's do: plain
//! decimals with just enough digits, scientific notation for very large or very small values,
//! and an offset (shown in the axis title) when the range is tiny beside its values.

/// Roughly how many ticks an axis shows (plotters' default mesh gives about ten).
const TICKS: f64 = 10.0;
/// Magnitudes at or above this, or below [`SMALL`], are written in scientific notation.
const LARGE: f64 = 1e5;
/// See [`LARGE`].
const SMALL: f64 = 1e-3;
/// More significant digits than this in a label: subtract an offset instead.
const MAX_DIGITS: i32 = 6;

/// How the ticks of one axis range are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickFormat {
    /// Subtracted from every tick value (shown in the axis title when not zero).
    pub offset: f64,
    /// Decimal places of the offset as written.
    offset_decimals: usize,
    /// Decimal places (plain) or mantissa decimals (scientific).
    decimals: usize,
    scientific: bool,
}

impl TickFormat {
    /// The format for ticks spread over `[lo, hi]`.
    pub fn for_range(lo: f64, hi: f64) -> TickFormat {
        let span = (hi - lo).abs();
        let magnitude = lo.abs().max(hi.abs());
        if !(span > 0.0 && span.is_finite()) {
            return TickFormat { offset: 0.0, offset_decimals: 0, decimals: 2, scientific: false };
        }
        let step_exp = (span / TICKS).log10().floor() as i32;
        let mag_exp = magnitude.log10().floor() as i32;
        if mag_exp - step_exp > MAX_DIGITS {
            // Values huge beside their spread: label the differences from the roundest offset
            // that lies within one span of the middle.
            let mid = 0.5 * (lo + hi);
            let mut exp = mag_exp;
            let offset = loop {
                let unit = 10f64.powi(exp);
                let offset = (mid / unit).round() * unit;
                if (offset - mid).abs() <= span || exp <= step_exp {
                    break offset;
                }
                exp -= 1;
            };
            let inner = TickFormat::for_range(lo - offset, hi - offset);
            return TickFormat { offset, offset_decimals: (-exp).max(0) as usize, ..inner };
        }
        if !(SMALL..LARGE).contains(&magnitude) {
            TickFormat {
                offset: 0.0,
                offset_decimals: 0,
                decimals: (mag_exp - step_exp).max(0) as usize,
                scientific: true,
            }
        } else {
            TickFormat { offset: 0.0, offset_decimals: 0, decimals: (-step_exp).max(0) as usize, scientific: false }
        }
    }

    /// The label of tick value `v`.
    pub fn label(&self, v: f64) -> String {
        let x = v - self.offset;
        // No "-0.0": a value that rounds to zero is zero.
        let text = if self.scientific {
            if x == 0.0 { "0".to_string() } else { format!("{x:.*e}", self.decimals) }
        } else {
            format!("{x:.*}", self.decimals)
        };
        match text.strip_prefix('-') {
            Some(rest) if rest.chars().all(|c| matches!(c, '0' | '.')) => rest.to_string(),
            _ => text,
        }
    }

    /// What to add to the axis title: ` + offset` (or ` − |offset|`), or nothing.
    pub fn title_suffix(&self) -> String {
        match self.offset {
            0.0 => String::new(),
            o if o < 0.0 => format!(" − {:.*}", self.offset_decimals, -o),
            o => format!(" + {o:.*}", self.offset_decimals),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eleven ticks over the range, as an axis would place them.
    fn labels(lo: f64, hi: f64) -> Vec<String> {
        let f = TickFormat::for_range(lo, hi);
        (0..=10).map(|i| f.label(lo + (hi - lo) * i as f64 / 10.0)).collect()
    }

    fn all_distinct(v: &[String]) -> bool {
        (0..v.len()).all(|i| (i + 1..v.len()).all(|j| v[i] != v[j]))
    }

    #[test]
    fn a_tiny_range_around_zero_keeps_its_ticks_apart() {
        // The work panel of scenario 1: ~1e-8 J.
        let l = labels(-1.2e-8, 1.0e-8);
        assert!(all_distinct(&l), "{l:?}");
        assert!(l.iter().all(|s| s != "0.0" && s != "-0.0" && !s.starts_with("-0")), "{l:?}");
        assert!(l[0].contains('e'), "scientific: {l:?}");
    }

    #[test]
    fn a_tiny_range_far_from_zero_gets_an_offset() {
        let lo = -29.430000001;
        let f = TickFormat::for_range(lo, lo + 2e-8);
        assert!(f.offset != 0.0 && f.title_suffix().contains("29.43"), "{f:?}");
        let l = labels(lo, lo + 2e-8);
        assert!(all_distinct(&l), "{l:?}");
    }

    #[test]
    fn ordinary_ranges_read_plainly() {
        assert_eq!(labels(0.0, 20.0)[10], "20");
        assert_eq!(labels(-1.0, 1.0)[5], "0.0");
        assert_eq!(labels(-3.0, 3.0)[0], "-3.0");
        assert!(labels(0.0, 3e6)[10].contains('e'));
    }
}
