//! The classical fourth-order Runge–Kutta method with a fixed step and cubic Hermite dense output.

use super::Scheme;
use crate::arith::Rounding;
use crate::ode::OdeSystem;
use crate::ode::controller::StepController;
use crate::ode::dense::DenseSegment;
use crate::ode::stages::{Stages, run_stages};
use crate::ode::tableau::ButcherTableau;

/// The classical fourth-order Runge–Kutta method (Kutta 1901), plus the closing evaluation at
/// `y_new` used by the Hermite dense output.
pub const TABLEAU: ButcherTableau<5> = ButcherTableau {
    c: [0.0, 0.5, 0.5, 1.0, 1.0],
    a: [
        [0.0; 5],
        [0.5, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0, 0.0],
    ],
    order: 4,
};

/// Classical RK4: fixed step (`Method::Rk4 { dt }`), no error estimate.
#[derive(Debug, Clone, Copy)]
pub struct Rk4;

impl Scheme for Rk4 {
    const NAME: &'static str = "rk4";
    const ORDER: u32 = TABLEAU.order;
    const STAGES: usize = 5;
    const CLOSING_IN_ERROR: bool = true;
    const CONTROLLER: Option<StepController> = None;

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

    fn error<R: Rounding, const N: usize>(_: f64, _: &[f64; N], _: &[f64; N], _: &Stages<N>, _: f64, _: f64) -> f64 {
        0.0
    }

    /// Cubic Hermite from the end values and slopes: fourth order, no extra evaluations.
    #[inline(always)]
    fn dense<R: Rounding, Sys: OdeSystem<N>, const N: usize>(
        _: &Sys,
        t0: f64,
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        k: &mut Stages<N>,
    ) -> (DenseSegment<N>, u64) {
        (DenseSegment::hermite(t0, h, y0, y1, &k[0], &k[4]), 0)
    }
}
