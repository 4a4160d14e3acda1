//! Poincaré sections of the pendulum: crossings of `θᵢ = c` (mod 2π) in the positive direction,
//! located on the dense output, and starts that share one Jacobi integral.

use crate::model::{Model, State};
use crate::ode::events::locate_crossing;
use crate::ode::{SolveError, Solver, SolverOptions};

/// Crossing times are located to this, s.
pub const TIME_TOLERANCE: f64 = 1e-13;
/// Each step is checked for crossings in this many pieces (so a fast rotation cannot hide two).
const SUBDIVISIONS: usize = 4;

/// Which angle the section fixes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionAngle {
    /// θ₁ = c.
    Theta1,
    /// θ₂ = c.
    Theta2,
}

/// The section `angle = value` (mod 2π), crossed with the angle increasing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Which angle.
    pub angle: SectionAngle,
    /// Where, rad.
    pub value: f64,
}

impl Section {
    fn index(&self) -> usize {
        match self.angle {
            SectionAngle::Theta1 => 0,
            SectionAngle::Theta2 => 1,
        }
    }

    /// `sin(θ − c)`: crosses zero upwards at the section when θ̇ > 0 and cos(θ − c) > 0.
    fn g(&self, y: &[f64; 4]) -> f64 {
        (y[self.index()] - self.value).sin()
    }
}

/// Calls `on_crossing(t, state)` for every positive crossing of `section` from `start` up to
/// `t_end`. Returns the number of crossings. (A `dyn` callback, so that this function and its
/// solver are compiled here once, not again in every crate that calls it.)
pub fn crossings(
    model: &Model,
    start: State,
    t_end: f64,
    solver: SolverOptions,
    section: Section,
    on_crossing: &mut dyn FnMut(f64, &State),
) -> Result<usize, SolveError> {
    let mut s = Solver::new(model, 0.0, start.to_array(), t_end, solver)?;
    let mut count = 0;
    let i = section.index();
    while s.t() < t_end {
        s.step()?;
        let seg = s.dense_segment().clone();
        let (t0, t1) = (seg.t0, seg.t1());
        let mut ta = t0;
        let mut ya = seg.eval(ta);
        for p in 1..=SUBDIVISIONS {
            let tb = if p == SUBDIVISIONS { t1 } else { t0 + (t1 - t0) * p as f64 / SUBDIVISIONS as f64 };
            let yb = seg.eval(tb);
            let (ga, gb) = (section.g(&ya), section.g(&yb));
            let rising = ga < 0.0 && gb >= 0.0;
            let near_section = (yb[i] - section.value).cos() > 0.0;
            if rising && near_section {
                let (t, y) = locate_crossing(&seg, |y| section.g(y), (ta, ga), (tb, gb), TIME_TOLERANCE);
                if y[i + 2] > 0.0 {
                    on_crossing(t, &State::from_array(&y));
                    count += 1;
                }
            }
            (ta, ya) = (tb, yb);
        }
    }
    Ok(count)
}

/// Up to `count` states on the section with the Jacobi integral `jacobi` (J): the other angle
/// spread over (−π, π], both rates of the other link zero, and the section angle's rate the
/// positive root of h(θ̇) = `jacobi`. Fewer are returned when fewer such states exist.
pub fn starts_with_jacobi(model: &Model, section: Section, jacobi: f64, count: usize) -> Vec<State> {
    let candidates = 8 * count.max(1);
    let mut valid = Vec::new();
    for k in 0..candidates {
        let other = -std::f64::consts::PI + std::f64::consts::TAU * (k as f64 + 0.5) / candidates as f64;
        let mut s = State::default();
        match section.angle {
            SectionAngle::Theta1 => (s.theta1, s.theta2) = (section.value, other),
            SectionAngle::Theta2 => (s.theta1, s.theta2) = (other, section.value),
        }
        // With the other rate zero, h = ½ I θ̇² + U: the section angle's inertia is I1 or I2.
        let rest = model.energies(&s).jacobi;
        let (i1, i2, ..) = model.constants();
        let inertia = match section.angle {
            SectionAngle::Theta1 => i1,
            SectionAngle::Theta2 => i2,
        };
        let kinetic = jacobi - rest;
        if kinetic > 0.0 {
            let rate = (2.0 * kinetic / inertia).sqrt();
            match section.angle {
                SectionAngle::Theta1 => s.theta1_dot = rate,
                SectionAngle::Theta2 => s.theta2_dot = rate,
            }
            valid.push(s);
        }
    }
    if valid.len() <= count {
        return valid;
    }
    (0..count).map(|k| valid[k * valid.len() / count]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelParams;

    #[test]
    fn crossings_lie_on_the_section_and_keep_h() {
        let model = ModelParams { pole_rate: std::f64::consts::PI, ..ModelParams::default() }
            .validate()
            .unwrap_or_else(|e| panic!("{e}"));
        let start = State { theta1: 1.0, theta2: 1.5, theta1_dot: 0.0, theta2_dot: 0.0 };
        let h0 = model.energies(&start).jacobi;
        let section = Section { angle: SectionAngle::Theta1, value: 0.0 };
        let starts = starts_with_jacobi(&model, section, h0, 5);
        assert_eq!(starts.len(), 5);
        let opts = SolverOptions { rtol: 1e-12, atol: 1e-12, ..SolverOptions::default() };
        let mut total = 0;
        for s in starts {
            assert!((model.energies(&s).jacobi - h0).abs() < 1e-12);
            total += crossings(&model, s, 60.0, opts, section, &mut |_, c| {
                let off = (c.theta1 - 0.0).sin().abs();
                assert!(off < 1e-10, "off the section by {off}");
                assert!(c.theta1_dot > 0.0);
                assert!((model.energies(c).jacobi - h0).abs() < 1e-8);
            })
            .unwrap_or_else(|e| panic!("{e}"));
        }
        assert!(total > 20, "{total} crossings");
    }
}
