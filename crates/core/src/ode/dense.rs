//! Dense output: a polynomial that interpolates one accepted step.

/// The most coefficient vectors any method here needs (Vern9's 9th-degree interpolant).
pub const MAX_DENSE_TERMS: usize = 10;

/// How the coefficient vectors of a [`DenseSegment`] combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DenseForm {
    /// Hairer's nested form `r0 + s (r1 + s' (r2 + s (r3 + …)))`, `s' = 1 − s`.
    Hairer,
    /// Powers of `s`: `r0 + s (r1 + s (r2 + …))` (Verner's interpolants).
    Power,
}

/// The continuous extension of one step from `t0` to `t0 + h`, in Hairer's nested form
///
/// ```text
/// y(t0 + s h) = r0 + s (r1 + s' (r2 + s (r3 + s' (r4 + …))))      with s' = 1 − s,
/// ```
///
/// the form used by Hairer's `contd5` (DOPRI5) and `contd8` (DOP853) routines (Hairer, Nørsett &
/// Wanner, *Solving ODEs I*, 2nd ed., §II.6). A cubic Hermite interpolant fits the same form with
/// four terms, so every method shares one evaluator. Verner's interpolants come as polynomials in
/// `s` ([`DenseForm::Power`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DenseSegment<const N: usize> {
    /// Start of the step, s.
    pub t0: f64,
    /// Step size, s (positive).
    pub h: f64,
    /// Coefficient vectors `r0 … r(terms−1)`; `r0` is the state at `t0`.
    pub r: [[f64; N]; MAX_DENSE_TERMS],
    /// How many of `r` are used.
    pub terms: usize,
    /// How `r` combines.
    pub form: DenseForm,
}

impl<const N: usize> DenseSegment<N> {
    /// The cubic Hermite interpolant through `(t0, y0, f0)` and `(t0 + h, y1, f1)`:
    /// fourth-order accurate, used for the fixed-step RK4.
    pub fn hermite(t0: f64, h: f64, y0: &[f64; N], y1: &[f64; N], f0: &[f64; N], f1: &[f64; N]) -> Self {
        let mut r = [[0.0; N]; MAX_DENSE_TERMS];
        for i in 0..N {
            let dy = y1[i] - y0[i];
            let bspl = h * f0[i] - dy;
            r[0][i] = y0[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * f1[i] - bspl;
        }
        Self { t0, h, r, terms: 4, form: DenseForm::Hairer }
    }

    /// End of the step, s.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolated state at time `t` (meant for `t0 ≤ t ≤ t0 + h`; outside, it extrapolates).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let mut acc = self.r[self.terms - 1];
        for j in (0..self.terms - 1).rev() {
            let factor = match self.form {
                DenseForm::Hairer if j % 2 == 1 => s1,
                _ => s,
            };
            for (a, r) in acc.iter_mut().zip(&self.r[j]) {
                *a = r + factor * *a;
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Interpolation of a cubic is exact up to round-off.
    const CUBIC_EXACT: f64 = 1e-13;

    #[test]
    fn hermite_reproduces_a_cubic_exactly() {
        let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 0.25 * t * t * t;
        let dp = |t: f64| -2.0 + t + 0.75 * t * t;
        let (t0, h) = (0.3, 0.7);
        let seg = DenseSegment::<1>::hermite(t0, h, &[p(t0)], &[p(t0 + h)], &[dp(t0)], &[dp(t0 + h)]);
        for k in 0..=10 {
            let t = t0 + h * k as f64 / 10.0;
            assert!((seg.eval(t)[0] - p(t)).abs() < CUBIC_EXACT, "t = {t}");
        }
    }
}
