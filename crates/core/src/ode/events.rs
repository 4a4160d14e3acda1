//! Locating where a scalar function of the state crosses zero inside a step, on the dense output.

use super::{DenseSegment, OdeSystem, SolveError, Solver};

/// Points per step at which [`first_crossing`] samples the event functions on the dense output,
/// so that a function crossing zero twice within one long step is still seen.
pub const SUBDIVISIONS: usize = 4;

/// An event function of the state: an event happens where it changes sign.
pub type EventFn<'a, const N: usize> = &'a dyn Fn(&[f64; N]) -> f64;

/// Where an event function first crossed zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing<const N: usize> {
    /// Which of the event functions, by index.
    pub event: usize,
    /// When, s.
    pub t: f64,
    /// The interpolated state there.
    pub y: [f64; N],
}

/// Steps `solver` to its bound until one of `events` changes sign, and locates the earliest such
/// crossing on the dense output to `time_tolerance` (s). Each step's interpolant is sampled at
/// [`SUBDIVISIONS`] points, and the crossing is located between the samples that bracket it.
/// Returns `None` when no event crosses before the bound.
pub fn first_crossing<S: OdeSystem<N>, const N: usize>(
    solver: &mut Solver<S, N>,
    events: &[EventFn<'_, N>],
    time_tolerance: f64,
) -> Result<Option<Crossing<N>>, SolveError> {
    while solver.t() < solver.t_bound() {
        solver.step()?;
        let seg = solver.dense_segment();
        let (t0, t1) = (seg.t0, seg.t1());
        let (mut ta, mut ya) = (t0, seg.eval(t0));
        for p in 1..=SUBDIVISIONS {
            let tb = if p == SUBDIVISIONS { t1 } else { t0 + (t1 - t0) * p as f64 / SUBDIVISIONS as f64 };
            let yb = seg.eval(tb);
            let earliest = events
                .iter()
                .enumerate()
                .filter_map(|(event, g)| {
                    let (ga, gb) = (g(&ya), g(&yb));
                    (ga.signum() != gb.signum()).then(|| {
                        let (t, y) = locate_crossing(seg, g, (ta, ga), (tb, gb), time_tolerance);
                        Crossing { event, t, y }
                    })
                })
                .min_by(|a, b| a.t.total_cmp(&b.t));
            if earliest.is_some() {
                return Ok(earliest);
            }
            (ta, ya) = (tb, yb);
        }
    }
    Ok(None)
}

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
    use crate::ode::{Method, SolverOptions};

    /// A harmonic oscillator y'' = −y from (1, 0): y = cos t.
    struct Oscillator;
    impl OdeSystem<2> for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
            [y[1], -y[0]]
        }
    }

    #[test]
    fn first_crossing_is_the_earliest_of_several_events() {
        let opts = SolverOptions { method: Method::Dop853, rtol: 1e-12, atol: 1e-12, ..SolverOptions::default() };
        let mut solver = Solver::new(Oscillator, 0.0, [1.0, 0.0], 10.0, opts).unwrap_or_else(|e| panic!("{e}"));
        // cos t = −0.5 first at 2π/3; cos t = 0 first at π/2.
        let events: [EventFn<2>; 2] = [&|y| y[0] + 0.5, &|y| y[0]];
        let c = first_crossing(&mut solver, &events, 1e-13)
            .unwrap_or_else(|e| panic!("{e}"))
            .unwrap_or_else(|| panic!("crosses"));
        assert_eq!(c.event, 1);
        assert!((c.t - std::f64::consts::FRAC_PI_2).abs() < 1e-10, "{}", c.t);
        // None when nothing crosses before the bound.
        let mut solver = Solver::new(Oscillator, 0.0, [1.0, 0.0], 1.0, opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(first_crossing(&mut solver, &events, 1e-13).unwrap_or_else(|e| panic!("{e}")), None);
    }

    #[test]
    fn finds_the_root_of_an_interpolated_cubic() {
        // y(t) = t³ − 2 on [1, 2] through its Hermite interpolant (exact for a cubic).
        let seg = DenseSegment::<1>::hermite(1.0, 1.0, &[-1.0], &[6.0], &[3.0], &[12.0]);
        let (t, y) = locate_crossing(&seg, |y| y[0], (1.0, -1.0), (2.0, 6.0), 1e-14);
        assert!((t - 2f64.cbrt()).abs() < 1e-13 && y[0].abs() < 1e-12);
    }
}
