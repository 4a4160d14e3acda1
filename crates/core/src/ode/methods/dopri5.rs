//! Dormand–Prince 5(4) with Shampine's fourth-order dense output, as Hairer's `dopri5.f`.

use super::Scheme;
use crate::arith::Rounding;
use crate::ode::OdeSystem;
use crate::ode::controller::StepController;
use crate::ode::dense::DenseSegment;
use crate::ode::stages::{Stages, combine, rms_error, run_stages};
use crate::ode::tableau::ButcherTableau;

/// Dormand & Prince (1980), "A family of embedded Runge–Kutta formulae", J. Comp. Appl. Math. 6,
/// the 5(4) pair of Hairer's `dopri5` (Hairer, Nørsett & Wanner I, Table II.5.2).
pub const TABLEAU: ButcherTableau<7> = ButcherTableau {
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    ],
    order: 5,
};

/// Error weights `b − b̂` (the embedded fourth-order solution's difference).
pub const ERROR: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Dense-output weights `d_i` (Shampine 1986; Hairer's `dopri5`, coefficients `d1…d7`): the
/// fifth coefficient vector of the fourth-order continuous extension is `h Σ d_i k_i`.
pub const DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// DOPRI5: 6 evaluations per step (first same as last), fourth-order estimator.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5;

impl Scheme for Dopri5 {
    const NAME: &'static str = "dopri5";
    const ORDER: u32 = TABLEAU.order;
    const STAGES: usize = 7;
    const CLOSING_IN_ERROR: bool = true;
    const CONTROLLER: Option<StepController> = Some(StepController::DOPRI5);

    #[inline(always)]
    fn stages<R: Rounding, Sys: OdeSystem<N>, const N: usize>(
        sys: &Sys,
        t: f64,
        y: &[f64; N],
        h: f64,
        k: &mut Stages<N>,
        closing: bool,
    ) -> [f64; N] {
        run_stages::<R, _, N, _>(sys, &TABLEAU, t, y, h, k, closing)
    }

    #[inline(always)]
    fn error<R: Rounding, const N: usize>(
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        k: &Stages<N>,
        rtol: f64,
        atol: f64,
    ) -> f64 {
        rms_error::<R, N, _>(h, y0, y1, k, rtol, atol, &ERROR)
    }

    /// Hairer's `contd5`: fourth order, no extra evaluations.
    #[inline(always)]
    fn dense<R: Rounding, Sys: OdeSystem<N>, const N: usize>(
        _: &Sys,
        t0: f64,
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        k: &mut Stages<N>,
    ) -> (DenseSegment<N>, u64) {
        let mut seg = DenseSegment::hermite(t0, h, y0, y1, &k[0], &k[6]);
        seg.r[4] = combine::<R, N, _>(&[0.0; N], h, &DENSE, k);
        seg.terms = 5;
        (seg, 0)
    }
}
