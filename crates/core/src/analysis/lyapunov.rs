//! Lyapunov exponents: the variational equations `Φ' = J(y) Φ` integrated with the state, with
//! periodic QR (modified Gram–Schmidt) re-orthonormalization (Benettin et al. 1980; Shimada &
//! Nagashima 1979). Generic: nothing here knows about pendulums.

use std::ops::ControlFlow;

use crate::ode::{Jacobian, OdeSystem, SolveError, Solver, SolverOptions};

/// The state and its tangent matrix in one vector of `M = N + N²` components:
/// `[y, Φ row by row]`, column `j` of Φ being tangent vector `j`.
#[derive(Debug, Clone, Copy)]
pub struct Variational<S, const N: usize, const M: usize>(pub S);

impl<S: Jacobian<N>, const N: usize, const M: usize> OdeSystem<M> for Variational<S, N, M> {
    #[inline(always)]
    fn rhs(&self, t: f64, x: &[f64; M]) -> [f64; M] {
        self.rhs_in::<crate::arith::Fused>(t, x)
    }

    #[inline(always)]
    fn rhs_in<R: crate::arith::Rounding>(&self, t: f64, x: &[f64; M]) -> [f64; M] {
        let mut y = [0.0; N];
        y.copy_from_slice(&x[..N]);
        let f = self.0.rhs_in::<R>(t, &y);
        let jac = self.0.jacobian_in::<R>(t, &y);
        let mut out = [0.0; M];
        out[..N].copy_from_slice(&f);
        for i in 0..N {
            for j in 0..N {
                let mut s = 0.0;
                for k in 0..N {
                    s += jac[i][k] * x[N + k * N + j];
                }
                out[N + i * N + j] = s;
            }
        }
        out
    }
}

/// How to estimate the spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovOptions {
    /// Length of the run, s.
    pub t_end: f64,
    /// Time between re-orthonormalizations, s.
    pub renormalize_every: f64,
    /// Integrator.
    pub solver: SolverOptions,
}

/// The estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSpectrum<const N: usize> {
    /// Exponents, 1/s, largest first.
    pub exponents: [f64; N],
    /// Running estimates at each re-orthonormalization: `(t, exponents in QR order)`.
    pub history: Vec<(f64, [f64; N])>,
    /// The final state.
    pub final_state: [f64; N],
}

/// Modified Gram–Schmidt on the columns of the `N×N` matrix stored row by row in `phi`: replaces
/// it by Q and returns the diagonal of R.
fn orthonormalize<const N: usize>(phi: &mut [f64]) -> [f64; N] {
    let mut r = [0.0; N];
    for j in 0..N {
        for i in 0..j {
            let dot: f64 = (0..N).map(|k| phi[k * N + i] * phi[k * N + j]).sum();
            for k in 0..N {
                phi[k * N + j] -= dot * phi[k * N + i];
            }
        }
        let norm = (0..N).map(|k| phi[k * N + j].powi(2)).sum::<f64>().sqrt();
        r[j] = norm;
        for k in 0..N {
            phi[k * N + j] /= norm;
        }
    }
    r
}

/// Estimates the full spectrum from `y0`; `on_interval(t)` is called after each
/// re-orthonormalization (for progress bars; `ControlFlow::Break` stops the run with
/// [`SolveError::Stopped`]), and `observe(t, y)` at eight points per interval (for time averages
/// along the orbit).
pub fn spectrum<S: Jacobian<N> + Clone, const N: usize, const M: usize>(
    system: S,
    y0: [f64; N],
    options: &LyapunovOptions,
    mut on_interval: impl FnMut(f64) -> ControlFlow<()>,
    mut observe: impl FnMut(f64, &[f64; N]),
) -> Result<LyapunovSpectrum<N>, SolveError> {
    assert_eq!(M, N + N * N, "the variational system of N components has N + N² of them");
    let bad = |field, reason: &str| Err(SolveError::InvalidOptions { field, value: None, reason: reason.to_string() });
    if !(options.t_end.is_finite() && options.t_end > 0.0) {
        return bad("t_end", "must be a finite number > 0 s");
    }
    if !(options.renormalize_every.is_finite() && options.renormalize_every > 0.0) {
        return bad("renormalize_every", "must be a finite number > 0 s");
    }
    let mut x0 = [0.0; M];
    x0[..N].copy_from_slice(&y0);
    for i in 0..N {
        x0[N + i * N + i] = 1.0;
    }
    let mut solver = Solver::new(Variational::<S, N, M>(system), 0.0, x0, options.t_end, options.solver)?;
    let mut sums = [0.0; N];
    let mut history = Vec::new();
    let intervals = (options.t_end / options.renormalize_every).ceil().max(1.0) as usize;
    let mut t_prev = 0.0;
    for k in 1..=intervals {
        let t = (k as f64 * options.renormalize_every).min(options.t_end);
        // Steps end exactly on the re-orthonormalization time, where the tangent vectors are
        // replaced.
        solver.set_t_bound(t);
        for s in 1..=8 {
            let ts = t_prev + (t - t_prev) * s as f64 / 8.0;
            let x = solver.advance_to(ts)?;
            let mut y = [0.0; N];
            y.copy_from_slice(&x[..N]);
            observe(ts, &y);
        }
        let mut x = solver.advance_to(t)?;
        let r = orthonormalize::<N>(&mut x[N..]);
        for j in 0..N {
            sums[j] += r[j].ln();
        }
        solver.replace_state(x);
        let mut est = [0.0; N];
        for j in 0..N {
            est[j] = sums[j] / t;
        }
        history.push((t, est));
        if on_interval(t).is_break() {
            return Err(SolveError::Stopped { t });
        }
        t_prev = t;
    }
    let mut exponents = history.last().map_or([0.0; N], |h| h.1);
    exponents.sort_by(|a, b| b.total_cmp(a));
    let mut final_state = [0.0; N];
    final_state.copy_from_slice(&solver.y()[..N]);
    Ok(LyapunovSpectrum { exponents, history, final_state })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone)]
    struct Linear([[f64; 2]; 2]);
    impl OdeSystem<2> for Linear {
        fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
            let a = self.0;
            [a[0][0] * y[0] + a[0][1] * y[1], a[1][0] * y[0] + a[1][1] * y[1]]
        }
    }
    impl Jacobian<2> for Linear {
        fn jacobian(&self, _t: f64, _y: &[f64; 2]) -> [[f64; 2]; 2] {
            self.0
        }
    }

    fn exponents(a: [[f64; 2]; 2]) -> [f64; 2] {
        let opts = LyapunovOptions { t_end: 200.0, renormalize_every: 0.5, solver: SolverOptions::default() };
        spectrum::<_, 2, 6>(Linear(a), [1.0, 0.5], &opts, |_| ControlFlow::Continue(()), |_, _| {})
            .unwrap_or_else(|e| panic!("{e}"))
            .exponents
    }

    /// A linear system's exponents are its eigenvalues' real parts; over 200 s the transient
    /// of the start leaves an error of order 1/200 s.
    const LINEAR: f64 = 2e-2;

    #[test]
    fn linear_systems_have_their_eigenvalues_real_parts() {
        // Non-normal, real eigenvalues −1 and −3.
        let e = exponents([[-1.0, 2.0], [0.0, -3.0]]);
        assert!((e[0] + 1.0).abs() < LINEAR && (e[1] + 3.0).abs() < LINEAR, "{e:?}");
        // Complex pair 0.5 ± 2i: both exponents 0.5.
        let e = exponents([[0.5, -2.0], [2.0, 0.5]]);
        assert!((e[0] - 0.5).abs() < LINEAR && (e[1] - 0.5).abs() < LINEAR, "{e:?}");
    }
}
