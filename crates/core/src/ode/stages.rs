//! The one stage loop that runs every tableau, and the per-method error norms and dense output.

use super::OdeSystem;
use super::dense::{DenseSegment, MAX_DENSE_TERMS};
use super::tableau::{self, ButcherTableau};

/// Stage storage: DOP853 with its dense-output stages needs 16.
pub(crate) type Stages<const N: usize> = [[f64; N]; 16];

/// Evaluates stages `1 … S−2` of `tab` for a step of size `h` from `(t, y)`, with `k[0] = f(t, y)`
/// given, and returns the propagated solution `y + h Σ b_j k_j`. The closing stage
/// `k[S−1] = f(t + h, y_new)` is evaluated here only if `closing` is set; a method whose error
/// estimate does not use it (DOP853) evaluates it once the step is accepted, so a rejected step
/// costs one evaluation less.
#[inline(always)]
pub(crate) fn run_stages<Sys: OdeSystem<N>, const N: usize, const S: usize>(
    sys: &Sys,
    tab: &ButcherTableau<S>,
    t: f64,
    y: &[f64; N],
    h: f64,
    k: &mut Stages<N>,
    closing: bool,
) -> [f64; N] {
    for i in 1..S - 1 {
        let y_stage = combine(y, h, &tab.a[i], k);
        k[i] = sys.rhs(t + tab.c[i] * h, &y_stage);
    }
    let y_new = combine(y, h, &tab.a[S - 1], k);
    if closing {
        k[S - 1] = sys.rhs(t + h, &y_new);
    }
    y_new
}

/// `y + h Σ_j w_j k_j` over the first `W` stages, skipping zero weights.
#[inline(always)]
pub(crate) fn combine<const N: usize, const W: usize>(y: &[f64; N], h: f64, w: &[f64; W], k: &Stages<N>) -> [f64; N] {
    let mut sum = [0.0; N];
    for (j, &wj) in w.iter().enumerate() {
        if wj != 0.0 {
            for n in 0..N {
                sum[n] += wj * k[j][n];
            }
        }
    }
    let mut out = *y;
    for n in 0..N {
        out[n] += h * sum[n];
    }
    out
}

/// Weight `atol + rtol · max(|y0|, |y1|)` of component `n` in the error norm (Hairer I, eq. II.4.10).
#[inline(always)]
fn scale(atol: f64, rtol: f64, y0: f64, y1: f64) -> f64 {
    atol + rtol * y0.abs().max(y1.abs())
}

/// Scaled RMS error of a DOPRI5 step.
pub(crate) fn dopri5_error<const N: usize>(
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &Stages<N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let zero = [0.0; N];
    let est = combine(&zero, h, &tableau::DOPRI5_ERROR, k);
    let mut sum = 0.0;
    for n in 0..N {
        let e = est[n] / scale(atol, rtol, y0[n], y1[n]);
        sum += e * e;
    }
    (sum / N as f64).sqrt()
}

/// DOP853's combined error `|h| err5² / sqrt(N (err5² + 0.01 err3²))` (Hairer's `dop853.f`).
pub(crate) fn dop853_error<const N: usize>(
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &Stages<N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let zero = [0.0; N];
    let e5 = combine(&zero, 1.0, &tableau::DOP853_ERROR5, k);
    let mut e3 = combine(&zero, 1.0, tableau::DOP853.b(), k);
    for (j, w) in tableau::DOP853_BHH {
        for n in 0..N {
            e3[n] -= w * k[j][n];
        }
    }
    let (mut err5, mut err3) = (0.0, 0.0);
    for n in 0..N {
        let sk = scale(atol, rtol, y0[n], y1[n]);
        err5 += (e5[n] / sk).powi(2);
        err3 += (e3[n] / sk).powi(2);
    }
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * err5 / (N as f64 * deno).sqrt()
}

/// Dense output of an RK4 step: cubic Hermite from the end values and slopes.
pub(crate) fn rk4_dense<const N: usize>(
    t0: f64,
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &Stages<N>,
) -> DenseSegment<N> {
    DenseSegment::hermite(t0, h, y0, y1, &k[0], &k[4])
}

/// Dense output of a DOPRI5 step (Hairer's `contd5`): fourth order, no extra evaluations.
pub(crate) fn dopri5_dense<const N: usize>(
    t0: f64,
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &Stages<N>,
) -> DenseSegment<N> {
    let mut seg = DenseSegment::hermite(t0, h, y0, y1, &k[0], &k[6]);
    let zero = [0.0; N];
    seg.r[4] = combine(&zero, h, &tableau::DOPRI5_DENSE, k);
    seg.terms = 5;
    seg
}

/// Dense output of a DOP853 step (Hairer's `contd8`): seventh order, three extra evaluations,
/// stored in `k[13..16]`.
pub(crate) fn dop853_dense<Sys: OdeSystem<N>, const N: usize>(
    sys: &Sys,
    t0: f64,
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &mut Stages<N>,
) -> DenseSegment<N> {
    for (i, (a, c)) in tableau::DOP853_EXTRA_A.iter().zip(tableau::DOP853_EXTRA_C).enumerate() {
        let y_stage = combine(y0, h, a, k);
        k[13 + i] = sys.rhs(t0 + c * h, &y_stage);
    }
    let mut seg = DenseSegment::hermite(t0, h, y0, y1, &k[0], &k[12]);
    let zero = [0.0; N];
    for (i, d) in tableau::DOP853_DENSE.iter().enumerate() {
        seg.r[4 + i] = combine(&zero, h, d, k);
    }
    seg.terms = MAX_DENSE_TERMS;
    seg
}
