//! Lyapunov sum rules on the pendulum (PHYSICS §6: Hamiltonian without friction).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{report_model, report_start};
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::{Model, State};
use rotpend_core::ode::SolverOptions;
use std::f64::consts::PI;

/// Finite-time estimates over 400 s converge like 1/T; these bounds leave room for that.
const PAIRING: f64 = 0.02;
const SUM_RULE: f64 = 1e-3;

fn run(model: Model, t_end: f64) -> ([f64; 4], f64) {
    run_from(model, report_start(), t_end)
}

fn run_from(model: Model, start: State, t_end: f64) -> ([f64; 4], f64) {
    let opts = LyapunovOptions {
        t_end,
        renormalize_every: 0.5,
        solver: SolverOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() },
    };
    let (mut trace_sum, mut n) = (0.0, 0usize);
    let result = spectrum::<_, 4, 20>(
        model,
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
    (result.exponents, trace_sum / n as f64)
}

#[test]
fn undamped_exponents_come_in_pairs_and_sum_to_zero() {
    let (e, _) = run(report_model(PI, 0.0), 400.0);
    let sum: f64 = e.iter().sum();
    assert!(sum.abs() < SUM_RULE, "sum {sum} ({e:?})");
    assert!((e[0] + e[3]).abs() < PAIRING && (e[1] + e[2]).abs() < PAIRING, "± pairs: {e:?}");
    assert!(e[1].abs() < PAIRING && e[2].abs() < PAIRING, "two ≈ 0: {e:?}");
}

#[test]
fn a_high_energy_start_is_chaotic_with_the_same_structure() {
    let start = State { theta1: 2.5, theta2: 2.8, theta1_dot: 0.0, theta2_dot: 0.0 };
    let (e, _) = run_from(report_model(PI, 0.0), start, 400.0);
    let sum: f64 = e.iter().sum();
    assert!(e[0] > 0.3, "chaotic: {e:?}");
    assert!(sum.abs() < SUM_RULE, "sum {sum} ({e:?})");
    assert!((e[0] + e[3]).abs() < PAIRING && e[1].abs() < PAIRING && e[2].abs() < PAIRING, "{e:?}");
}

#[test]
fn damped_sum_equals_the_mean_trace() {
    let (e, mean_trace) = run(report_model(PI, 0.3), 200.0);
    let sum: f64 = e.iter().sum();
    assert!((sum - mean_trace).abs() < 1e-2 * mean_trace.abs(), "sum {sum} vs ⟨−tr M⁻¹D⟩ {mean_trace} ({e:?})");
    assert!(mean_trace < 0.0);
}
