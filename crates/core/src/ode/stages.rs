//! The one stage loop that runs every tableau, and the pieces of error norms and dense output
//! that the methods share.

use super::OdeSystem;
use super::dense::{DenseForm, DenseSegment, MAX_DENSE_TERMS};
use super::dispatch::stage_rhs;
use super::tableau::ButcherTableau;
use crate::arith::Rounding;

/// Most stages any method stores: Vern9 with its interpolant's stages needs 26.
pub(crate) const MAX_STAGES: usize = 26;

/// Stage storage: `k[i] = f(t + c_i h, Y_i)`.
pub(crate) type Stages<const N: usize> = [[f64; N]; MAX_STAGES];

/// Evaluates stages `1 … S−2` of `tab` for a step of size `h` from `(t, y)`, with `k[0] = f(t, y)`
/// given, and returns the propagated solution `y + h Σ b_j k_j`. The closing stage
/// `k[S−1] = f(t + h, y_new)` is evaluated here only if `closing` is set; a method whose error
/// estimate does not use it (DOP853) evaluates it once the step is accepted, so a rejected step
/// costs one evaluation less.
#[inline(always)]
pub(crate) fn run_stages<R: Rounding, Sys: OdeSystem<N>, const N: usize, const S: usize>(
    sys: &Sys,
    tab: &ButcherTableau<S>,
    t: f64,
    y: &[f64; N],
    h: f64,
    k: &mut Stages<N>,
    closing: bool,
) -> [f64; N] {
    // The closing stage runs in the same loop (its row is `b`, its node exactly 1): evaluated
    // after the loop, its right-hand side was compiled with scalar instead of two-lane trig,
    // and an RK4 step took longer (see docs/performance.md, Measurement notes).
    let last = if closing { S } else { S - 1 };
    for i in 1..last {
        let y_stage = combine::<R, N, S>(y, h, &tab.a[i], k);
        k[i] = stage_rhs::<R, Sys, N>(sys, t + tab.c[i] * h, &y_stage);
    }
    // Row S − 1 has no weight on stage S − 1, so this is the closing stage's argument exactly.
    combine::<R, N, S>(y, h, &tab.a[S - 1], k)
}

/// [`run_stages`] for a constant tableau, written out stage by stage (`$i` lists stages
/// `1 … S − 2`): every row is then a constant, so the terms of zero weights are left out at
/// compile time and no weight is loaded or tested at run time. The same operations in the same
/// order as the loop, so the same bits.
macro_rules! unrolled_stages {
    ($r:ty, $tab:expr, $sys:expr, $t:expr, $y:expr, $h:expr, $k:expr, $closing:expr; $($i:literal)*) => {{
        let (sys, t, y, h, k) = ($sys, $t, $y, $h, $k);
        const S: usize = $tab.c.len();
        $(
            let y_stage = $crate::ode::stages::combine::<$r, _, S>(y, h, &$tab.a[$i], k);
            k[$i] = $crate::ode::dispatch::stage_rhs::<$r, _, _>(sys, t + $tab.c[$i] * h, &y_stage);
        )*
        let y_new = $crate::ode::stages::combine::<$r, _, S>(y, h, &$tab.a[S - 1], k);
        if $closing {
            k[S - 1] = $crate::ode::dispatch::stage_rhs::<$r, _, _>(sys, t + $tab.c[S - 1] * h, &y_new);
        }
        y_new
    }};
}
pub(crate) use unrolled_stages;

/// `y + h Σ_j w_j k_j` over the first `W` stages, skipping zero weights; the sum starts from its
/// first term (not from zero plus it: one addition fewer per component, the same value but for
/// the sign of a zero sum), and each further term and `y + h · sum` are multiply–adds in the
/// rounding `R` (`crate::arith`), as the lanes' stage sums are.
#[inline(always)]
pub(crate) fn combine<R: Rounding, const N: usize, const W: usize>(
    y: &[f64; N],
    h: f64,
    w: &[f64; W],
    k: &Stages<N>,
) -> [f64; N] {
    let mut sum = [0.0; N];
    // The first nonzero weight found first, rather than a flag tested in the loop: with the
    // flag, LLVM no longer packed a DOP853 step's scalar arithmetic into SSE2 pairs.
    if let Some(first) = w.iter().position(|&wj| wj != 0.0) {
        for n in 0..N {
            sum[n] = w[first] * k[first][n];
        }
        for j in first + 1..W {
            if w[j] != 0.0 {
                for n in 0..N {
                    sum[n] = R::mul_add(w[j], k[j][n], sum[n]);
                }
            }
        }
    }
    let mut out = *y;
    for n in 0..N {
        out[n] = R::mul_add(h, sum[n], out[n]);
    }
    out
}

/// The extra stages of a dense output, `k[first + i] = f(t0 + c_i h, y0 + h Σ_j a_ij k_j)`;
/// returns how many evaluations they took.
#[inline(always)]
pub(crate) fn extra_stages<R: Rounding, Sys: OdeSystem<N>, const N: usize, const W: usize, const E: usize>(
    sys: &Sys,
    (t0, h, y0): (f64, f64, &[f64; N]),
    k: &mut Stages<N>,
    first: usize,
    (a, c): (&[[f64; W]; E], &[f64; E]),
) -> u64 {
    for (i, (a, c)) in a.iter().zip(c).enumerate() {
        let y_stage = combine::<R, N, W>(y0, h, a, k);
        k[first + i] = stage_rhs::<R, Sys, N>(sys, t0 + c * h, &y_stage);
    }
    E as u64
}

/// A dense segment in powers of `s` (Verner's interpolants): `r0 = y0` and
/// `r_(p+1) = h Σ_j w_pj k_j` for each row `w_p` of `interp`.
#[inline(always)]
pub(crate) fn power_segment<R: Rounding, const N: usize, const W: usize, const P: usize>(
    (t0, h, y0): (f64, f64, &[f64; N]),
    k: &Stages<N>,
    interp: &[[f64; W]; P],
) -> DenseSegment<N> {
    let zero = [0.0; N];
    let mut seg = DenseSegment { t0, h, r: [zero; MAX_DENSE_TERMS], terms: P + 1, form: DenseForm::Power };
    seg.r[0] = *y0;
    for (p, w) in interp.iter().enumerate() {
        seg.r[p + 1] = combine::<R, N, W>(&zero, h, w, k);
    }
    seg
}

/// Weight `atol + rtol · max(|y0|, |y1|)` of component `n` in the error norm (Hairer I, eq. II.4.10).
#[inline(always)]
pub(crate) fn scale(atol: f64, rtol: f64, y0: f64, y1: f64) -> f64 {
    atol + rtol * y0.abs().max(y1.abs())
}

/// Scaled RMS norm of the error estimate `h Σ_j w_j k_j` with error weights `w = b − b̂`
/// (Hairer I, eq. II.4.11).
#[inline(always)]
pub(crate) fn rms_error<R: Rounding, const N: usize, const W: usize>(
    h: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    k: &Stages<N>,
    rtol: f64,
    atol: f64,
    weights: &[f64; W],
) -> f64 {
    let zero = [0.0; N];
    let est = combine::<R, N, W>(&zero, h, weights, k);
    let mut sum = 0.0;
    for n in 0..N {
        let e = est[n] / scale(atol, rtol, y0[n], y1[n]);
        sum += e * e;
    }
    (sum / N as f64).sqrt()
}
