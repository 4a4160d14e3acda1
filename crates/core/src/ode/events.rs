//! Locating where a scalar function of the state crosses zero inside a step, on the dense output.

use super::DenseSegment;

/// Locates `t` in `[ta, tb]` with `g(y(t)) = 0`, given `g(y(ta))` and `g(y(tb))` of opposite
/// signs, by the Illinois variant of regula falsi on the step's interpolant (Dowell & Jarratt
/// 1971), to `time_tolerance` (s). Returns the time and the interpolated state there.
pub fn locate_crossing<const N: usize>(
    segment: &DenseSegment<N>,
    g: impl Fn(&[f64; N]) -> f64,
    (mut ta, mut ga): (f64, f64),
    (mut tb, mut gb): (f64, f64),
    time_tolerance: f64,
) -> (f64, [f64; N]) {
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= time_tolerance {
            break;
        }
        let mut t = (ta * gb - tb * ga) / (gb - ga);
        if !(t > ta.min(tb) && t < ta.max(tb)) {
            t = 0.5 * (ta + tb);
        }
        let gt = g(&segment.eval(t));
        if gt == 0.0 {
            return (t, segment.eval(t));
        }
        if gt.signum() == gb.signum() {
            (tb, gb) = (t, gt);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            (ta, ga) = (t, gt);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    let t = if ga.abs() < gb.abs() { ta } else { tb };
    (t, segment.eval(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_an_interpolated_cubic() {
        // y(t) = t³ − 2 on [1, 2] through its Hermite interpolant (exact for a cubic).
        let seg = DenseSegment::<1>::hermite(1.0, 1.0, &[-1.0], &[6.0], &[3.0], &[12.0]);
        let (t, y) = locate_crossing(&seg, |y| y[0], (1.0, -1.0), (2.0, 6.0), 1e-14);
        assert!((t - 2f64.cbrt()).abs() < 1e-13 && y[0].abs() < 1e-12);
    }
}
