//! Lyapunov sum rules on the pendulum (docs/physics.md §6: Hamiltonian without friction).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{report_model, report_start};
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::{Model, State};
use rotpend_core::ode::SolverOptions;
use std::f64::consts::PI;

/// Finite-time estimates over 400 s converge like 1/T; these bounds leave room for that.
const PAIRING: f64 = 0.02;
/// In the coordinates (θ, θ̇) the tangent volume is not conserved: Liouville holds for (θ, p)
/// with p = M θ̇, so the exponents' sum over a finite time T is exactly
/// (ln det M(0) − ln det M(T)) / T + ⟨−tr M⁻¹D⟩. For the report's rods det M lies in
/// [0.194, 0.444] kg²m⁴, so without friction |sum| ≤ ln(0.444/0.194)/400 s = 2.1e-3 1/s.
const SUM_RULE: f64 = 2.5e-3;
/// A chaotic orbit's two near-zero exponents converge slowest (like 1/T, with a large constant):
/// over 400 s they sit at ±0.026 1/s, over 1000 s well inside [`PAIRING`].
const CHAOTIC_T_END: f64 = 1000.0;
/// The finite-time identity above, with an exact Jacobian: rounding and integration error only.
const LIOUVILLE: f64 = 1e-9;

fn run(model: Model, t_end: f64) -> ([f64; 4], f64) {
    run_from(model, report_start(), t_end).0
}

/// The exponents, the mean of −tr M⁻¹D along the orbit and (ln det M(0) − ln det M(T)) / T.
fn run_from(model: Model, start: State, t_end: f64) -> (([f64; 4], f64), f64) {
    let opts = LyapunovOptions {
        t_end,
        renormalize_every: 0.5,
        solver: SolverOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() },
    };
    let (mut trace_sum, mut n) = (0.0, 0usize);
    let result = spectrum::<_, 4, 20>(
        &model,
        start.to_array(),
        &opts,
        |_| std::ops::ControlFlow::Continue(()),
        |_, y| {
            let s = State::from_array(y);
            trace_sum -= model.damping_rate(s.theta1, s.theta2);
            n += 1;
        },
    )
    .unwrap();
    let ln_det = |s: &State| {
        let m = model.mass_matrix(s.theta1, s.theta2);
        (m[0][0] * m[1][1] - m[0][1] * m[1][0]).ln()
    };
    let boundary = (ln_det(&start) - ln_det(&State::from_array(&result.final_state))) / t_end;
    ((result.exponents, trace_sum / n as f64), boundary)
}

#[test]
fn undamped_exponents_come_in_pairs_and_sum_to_zero() {
    let ((e, _), boundary) = run_from(report_model(PI, 0.0), report_start(), 400.0);
    let sum: f64 = e.iter().sum();
    assert!(sum.abs() < SUM_RULE, "sum {sum} ({e:?})");
    assert!((sum - boundary).abs() < LIOUVILLE, "sum {sum} vs (ln det M(0) − ln det M(T))/T = {boundary}");
    assert!((e[0] + e[3]).abs() < PAIRING && (e[1] + e[2]).abs() < PAIRING, "± pairs: {e:?}");
    assert!(e[1].abs() < PAIRING && e[2].abs() < PAIRING, "two ≈ 0: {e:?}");
}

#[test]
fn a_high_energy_start_is_chaotic_with_the_same_structure() {
    let start = State { theta1: 2.5, theta2: 2.8, theta1_dot: 0.0, theta2_dot: 0.0 };
    let ((e, _), boundary) = run_from(report_model(PI, 0.0), start, CHAOTIC_T_END);
    let sum: f64 = e.iter().sum();
    assert!(e[0] > 0.3, "chaotic: {e:?}");
    assert!(sum.abs() < SUM_RULE, "sum {sum} ({e:?})");
    assert!((sum - boundary).abs() < LIOUVILLE, "sum {sum} vs (ln det M(0) − ln det M(T))/T = {boundary}");
    assert!((e[0] + e[3]).abs() < PAIRING && e[1].abs() < PAIRING && e[2].abs() < PAIRING, "{e:?}");
}

#[test]
fn damped_sum_equals_the_mean_trace() {
    let (e, mean_trace) = run(report_model(PI, 0.3), 200.0);
    let sum: f64 = e.iter().sum();
    assert!((sum - mean_trace).abs() < 1e-2 * mean_trace.abs(), "sum {sum} vs ⟨−tr M⁻¹D⟩ {mean_trace} ({e:?})");
    assert!(mean_trace < 0.0);
}
