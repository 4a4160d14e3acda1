//! The integration methods, one file each: its tableau, error estimate, dense output and
//! step-size controller, behind the one `Scheme` trait that the solver runs.
//!
//! Adding a method is a file here implementing `Scheme`, its `Method` variant and one line in
//! `with_scheme!` (the compiler then points at every place that must know it), and its orders
//! in `crates/core/tests/convergence.rs`.

use super::OdeSystem;
use super::controller::StepController;
use super::dense::DenseSegment;
use super::stages::Stages;
use crate::arith::Rounding;

pub mod dop853;
pub mod dopri5;
pub mod rk4;
pub mod vern7;
pub mod vern9;

/// What the solver needs of a method. Everything is an associated constant or a static function,
/// so that the stage loop of each method is compiled for it (fixed sizes, no dynamic dispatch).
pub(crate) trait Scheme {
    /// The lowercase name on the command line and in files.
    const NAME: &'static str;
    /// Classical order of the propagating solution.
    const ORDER: u32;
    /// Stages of one step, the closing evaluation `f(t + h, y_new)` (index `STAGES − 1`) included.
    const STAGES: usize;
    /// Whether the error estimate uses the closing stage (then it is evaluated before the step
    /// is accepted; otherwise only once it is, so a rejected step costs one evaluation less).
    const CLOSING_IN_ERROR: bool;
    /// The step-size controller; `None` for a fixed-step method.
    const CONTROLLER: Option<StepController>;

    /// Evaluates stages `1 … STAGES − 2` of a step of size `h` from `(t, y)` with `k[0] = f(t, y)`
    /// given, and the closing stage if `closing`; returns the propagated solution.
    fn stages<R: Rounding, Sys: OdeSystem<N>, const N: usize>(
        sys: &Sys,
        t: f64,
        y: &[f64; N],
        h: f64,
        k: &mut Stages<N>,
        closing: bool,
    ) -> [f64; N];

    /// Scaled error norm of a step from `y0` to `y1` (accept when ≤ 1); 0 for a fixed-step method.
    fn error<R: Rounding, const N: usize>(
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        k: &Stages<N>,
        rtol: f64,
        atol: f64,
    ) -> f64;

    /// The dense output of an accepted step (closing stage in place), and how many extra
    /// evaluations of the right-hand side it took (stored in `k` after the step's stages).
    fn dense<R: Rounding, Sys: OdeSystem<N>, const N: usize>(
        sys: &Sys,
        t0: f64,
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        k: &mut Stages<N>,
    ) -> (DenseSegment<N>, u64);
}

/// Runs `$body` with `$m` the [`Scheme`] of the concrete method `$method`: the one place that
/// maps `Method` variants to their files (`Method::Auto` must have been resolved).
macro_rules! with_scheme {
    ($method:expr, $m:ident => $body:expr) => {
        match $method {
            $crate::ode::Method::Rk4 { .. } => {
                type $m = $crate::ode::methods::rk4::Rk4;
                $body
            }
            $crate::ode::Method::Dopri5 => {
                type $m = $crate::ode::methods::dopri5::Dopri5;
                $body
            }
            $crate::ode::Method::Dop853 => {
                type $m = $crate::ode::methods::dop853::Dop853;
                $body
            }
            $crate::ode::Method::Vern7 => {
                type $m = $crate::ode::methods::vern7::Vern7;
                $body
            }
            $crate::ode::Method::Vern9 => {
                type $m = $crate::ode::methods::vern9::Vern9;
                $body
            }
            $crate::ode::Method::Auto => unreachable!("Method::Auto is resolved by tolerance before it is run"),
        }
    };
}
pub(crate) use with_scheme;

/// What a method's file says of it (here, so that `options.rs`, which names the methods, does
/// not also import their files).
impl super::Method {
    /// The lowercase name used on the command line and in files.
    pub fn name(&self) -> &'static str {
        match self {
            super::Method::Auto => "auto",
            m => with_scheme!(m, M => M::NAME),
        }
    }

    /// Classical order of the propagating solution; 0 for `Auto`, whose method (and order)
    /// depends on the tolerance ([`super::Method::resolve`]).
    pub fn order(&self) -> u32 {
        match self {
            super::Method::Auto => 0,
            m => with_scheme!(m, M => M::ORDER),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::ode::tableau::ButcherTableau;

    /// Row sums and order conditions hold to round-off of the printed 30–40-digit coefficients
    /// (coefficients of size up to ~10³ in Vern9's interpolant lose a few digits in f64 sums).
    pub(crate) const CONDITION: f64 = 1e-13;

    /// `Σ_j a_ij = c_i` for every row of a tableau, and the closing stage's node is exactly 1
    /// (the stage loop evaluates it at `t + c h`, which must be `t + h`).
    pub(crate) fn check_row_sums<const S: usize>(name: &str, tab: &ButcherTableau<S>) {
        assert_eq!(tab.c[S - 1], 1.0, "{name}: closing node");
        for i in 0..S {
            let sum: f64 = tab.a[i].iter().sum();
            assert!((sum - tab.c[i]).abs() < CONDITION, "{name} row {i}: Σa = {sum}, c = {}", tab.c[i]);
        }
    }

    /// The eight order conditions up to order 4 (Hairer, Nørsett & Wanner I, Table II.2.1), for
    /// weights `b` over the stages of `tab`.
    pub(crate) fn check_order4<const S: usize>(name: &str, tab: &ButcherTableau<S>, b: &[f64]) {
        let (a, c) = (&tab.a, &tab.c);
        let ac = |i: usize, p: i32| (0..S).map(|j| a[i][j] * c[j].powi(p)).sum::<f64>();
        let aac = |i: usize| (0..S).map(|j| a[i][j] * ac(j, 1)).sum::<f64>();
        let sum = |f: &dyn Fn(usize) -> f64| (0..b.len()).map(|i| b[i] * f(i)).sum::<f64>();
        let conditions = [
            ("Σb", sum(&|_| 1.0), 1.0),
            ("Σbc", sum(&|i| c[i]), 0.5),
            ("Σbc²", sum(&|i| c[i] * c[i]), 1.0 / 3.0),
            ("Σbac", sum(&|i| ac(i, 1)), 1.0 / 6.0),
            ("Σbc³", sum(&|i| c[i].powi(3)), 0.25),
            ("Σbcac", sum(&|i| c[i] * ac(i, 1)), 0.125),
            ("Σbac²", sum(&|i| ac(i, 2)), 1.0 / 12.0),
            ("Σbaac", sum(&aac), 1.0 / 24.0),
        ];
        for (what, got, want) in conditions {
            assert!((got - want).abs() < CONDITION, "{name}: {what} = {got}, want {want}");
        }
    }

    #[test]
    fn tableaus_are_consistent_to_fourth_order() {
        check_row_sums("rk4", &super::rk4::TABLEAU);
        check_row_sums("dopri5", &super::dopri5::TABLEAU);
        check_row_sums("dop853", &super::dop853::TABLEAU);
        check_order4("rk4", &super::rk4::TABLEAU, super::rk4::TABLEAU.b());
        check_order4("dopri5", &super::dopri5::TABLEAU, super::dopri5::TABLEAU.b());
        check_order4("dop853", &super::dop853::TABLEAU, super::dop853::TABLEAU.b());
    }

    #[test]
    fn error_weights_sum_to_zero() {
        // Both solutions of an embedded pair integrate y' = 1 exactly.
        assert!(super::dopri5::ERROR.iter().sum::<f64>().abs() < CONDITION);
        assert!(super::dop853::ERROR5.iter().sum::<f64>().abs() < CONDITION);
        let bhh_sum: f64 = super::dop853::BHH.iter().map(|(_, w)| w).sum();
        assert!((bhh_sum - 1.0).abs() < CONDITION);
    }

    /// Verner's pairs: rows (the interpolant's extra stages too) sum to their nodes; `b` and the
    /// embedded `b̂ = b − (b − b̂)` satisfy the conditions to order 4; the interpolant is `y0` at
    /// θ = 0 with slope `f(y0)`, and the propagated solution at θ = 1.
    fn check_verner<const S: usize, const T: usize, const E: usize, const X: usize, const P: usize>(
        name: &str,
        tab: &ButcherTableau<S>,
        error: &[f64; E],
        extra: (&[[f64; T]; X], &[f64; X]),
        interp: &[[f64; T]; P],
    ) {
        check_row_sums(name, tab);
        check_order4(name, tab, tab.b());
        let b_hat: Vec<f64> = (0..E).map(|i| tab.b()[i] - error[i]).collect();
        check_order4(&format!("{name} embedded"), tab, &b_hat);
        for (row, c) in extra.0.iter().zip(extra.1) {
            let sum: f64 = row.iter().sum();
            assert!((sum - c).abs() < CONDITION, "{name} extra stage: Σa = {sum}, c = {c}");
        }
        for i in 0..T {
            // Vern9's interpolant weights reach ~4000 in size: round-off scales with them.
            let at_one: f64 = interp.iter().map(|w| w[i]).sum();
            let size: f64 = interp.iter().map(|w| w[i].abs()).sum::<f64>().max(1.0);
            let b = if i < S { tab.b()[i] } else { 0.0 };
            assert!(
                (at_one - b).abs() < CONDITION * size,
                "{name}: interpolant at θ = 1, stage {i}: {at_one} ≠ b = {b}"
            );
            let slope = if i == 0 { 1.0 } else { 0.0 };
            assert!((interp[0][i] - slope).abs() < CONDITION, "{name}: slope at θ = 0, stage {i}");
        }
    }

    #[test]
    fn verner_pairs_are_consistent() {
        use super::{vern7, vern9};
        check_verner("vern7", &vern7::TABLEAU, &vern7::ERROR, (&vern7::EXTRA_A, &vern7::EXTRA_C), &vern7::INTERP);
        check_verner("vern9", &vern9::TABLEAU, &vern9::ERROR, (&vern9::EXTRA_A, &vern9::EXTRA_C), &vern9::INTERP);
    }

    #[test]
    fn dop853_extra_stages_sum_to_their_nodes() {
        for (row, c) in super::dop853::EXTRA_A.iter().zip(super::dop853::EXTRA_C) {
            let sum: f64 = row.iter().sum();
            assert!((sum - c).abs() < CONDITION, "extra stage: Σa = {sum}, c = {c}");
        }
    }
}
