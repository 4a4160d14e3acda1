//! Empirical convergence orders of the integrators and their dense output, on the nonlinear
//! rotating pendulum (a linear test problem would not exercise every order condition).
//!
//! The pendulum is chaotic, so the error of one step size can cancel by accident; each order is
//! the least-squares slope of log(error) against log(h) over several step sizes in the asymptotic
//! range (errors well above round-off, well below the pre-asymptotic regime).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::report_model;
use rotpend_core::model::Model;
use rotpend_core::ode::{Method, Solver, SolverOptions};
use std::f64::consts::PI;

/// Length of the test run, s.
const T_END: f64 = 5.0;
/// Allowed distance of a measured order from the theoretical one.
const ORDER_SLACK: f64 = 0.35;
/// Step of the fixed-step DOP853 reference, s (its error is far below round-off).
const REFERENCE_STEP: f64 = 2e-3;

/// Step sizes in the asymptotic range of Vern7 (global errors from 3e-9 down to 1e-12).
const VERN7_STEPS: [f64; 7] = [0.12, 0.1, 0.08, 0.07, 0.06, 0.05, 0.04];
/// Step sizes for Vern9 (global errors from 4e-8 down to 5e-11). Verner chose the pair to make
/// its leading (ninth-order) error term small, so on this problem the tenth-order term still
/// weighs at these steps and the measured slope is 9.2–10.5 depending on the range (smaller steps
/// reach the reference's round-off): the test asks for at least 9 and less than 10.5.
const VERN9_STEPS: [f64; 6] = [0.2, 0.17, 0.15, 0.13, 0.115, 0.1];
/// Largest slope accepted for Vern9 (see [`VERN9_STEPS`]).
const VERN9_MAX_SLOPE: f64 = 10.5;

fn model() -> Model {
    report_model(PI, 0.3)
}

/// A start of moderate amplitude: nonlinear, but regular (not chaotic), so round-off in the
/// reference does not grow exponentially and the asymptotic range is wide.
fn start() -> [f64; 4] {
    [0.5, 0.6, 0.0, 0.0]
}

/// Integrates with fixed steps of (about) `h` ending exactly on `T_END`.
fn fixed(method: Method, h: f64) -> Solver<Model, 4> {
    let opts = SolverOptions { method, ..Default::default() };
    let mut solver = Solver::new(model(), 0.0, start(), T_END, opts).unwrap();
    let steps = (T_END / h).round() as usize;
    let h = T_END / steps as f64;
    for i in 0..steps {
        let h_i = if i + 1 == steps { T_END - solver.t() } else { h };
        solver.step_exact(h_i).unwrap();
    }
    solver
}

fn max_error(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Least-squares slope of log(err) against log(h).
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|(h, e)| (h.ln(), e.ln())).unzip();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

fn measured_order(method: Method, steps: &[f64]) -> f64 {
    let exact = *fixed(Method::Dop853, REFERENCE_STEP).y();
    let points: Vec<_> = steps.iter().map(|&h| (h, max_error(fixed(method, h).y(), &exact))).collect();
    slope(&points)
}

#[test]
fn rk4_is_fourth_order() {
    let p = measured_order(Method::Rk4 { dt: 1.0 }, &[0.02, 0.015, 0.01, 0.0075]);
    assert!((p - 4.0).abs() < ORDER_SLACK, "order {p}");
}

#[test]
fn dopri5_is_fifth_order() {
    let p = measured_order(Method::Dopri5, &[0.015, 0.0125, 0.01, 0.008]);
    assert!((p - 5.0).abs() < ORDER_SLACK, "order {p}");
}

#[test]
fn dop853_is_eighth_order() {
    let p = measured_order(Method::Dop853, &[0.14, 0.12, 0.1, 0.08, 0.06]);
    assert!((p - 8.0).abs() < ORDER_SLACK, "order {p}");
}

#[test]
fn vern7_is_seventh_order() {
    let p = measured_order(Method::Vern7, &VERN7_STEPS);
    assert!((p - 7.0).abs() < ORDER_SLACK, "order {p}");
}

#[test]
fn vern9_is_ninth_order() {
    let p = measured_order(Method::Vern9, &VERN9_STEPS);
    assert!(p > 9.0 - ORDER_SLACK && p < VERN9_MAX_SLOPE, "order {p}");
}

/// Error of the dense output at 7 interior points of every step, against the reference's.
fn dense_error(method: Method, h: f64, reference: &mut Solver<Model, 4>) -> f64 {
    let steps = (T_END / h).round() as usize;
    let opts = SolverOptions { method, ..Default::default() };
    let mut solver = Solver::new(model(), 0.0, start(), T_END, opts).unwrap();
    let tight = SolverOptions { rtol: 1e-14, atol: 1e-14, ..Default::default() };
    *reference = Solver::new(model(), 0.0, start(), T_END, tight).unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        let t0 = solver.t();
        let h_i = h.min(T_END - t0);
        solver.step_exact(h_i).unwrap();
        for k in 1..8 {
            let t = t0 + h_i * k as f64 / 8.0;
            worst = worst.max(max_error(&solver.interpolate(t).unwrap(), &reference.advance_to(t).unwrap()));
        }
    }
    worst
}

#[test]
fn dense_output_has_the_expected_order() {
    // Hermite (RK4): 4; DOPRI5's continuous extension: 4 locally, 5 from the global error it
    // carries, so at least 4; DOP853's and Vern7's: 7; Vern9's: 9 (measured 10.3 here, the
    // leading term being small as in `VERN9_STEPS`).
    let mut reference = Solver::new(model(), 0.0, start(), T_END, SolverOptions::default()).unwrap();
    for (method, steps, expected) in [
        (Method::Rk4 { dt: 1.0 }, [0.02, 0.01, 0.005], 4.0),
        (Method::Dopri5, [0.02, 0.01, 0.005], 4.0),
        (Method::Dop853, [0.16, 0.12, 0.08], 7.0),
        (Method::Vern7, [0.16, 0.12, 0.08], 7.0),
        (Method::Vern9, [0.15, 0.12, 0.09], 9.0),
    ] {
        let points: Vec<_> = steps.iter().map(|&h| (h, dense_error(method, h, &mut reference))).collect();
        let p = slope(&points);
        println!("{}: dense order {p:.2} ({points:?})", method.name());
        assert!(p > expected - ORDER_SLACK, "{}: dense order {p}, expected ≥ {expected} ({points:?})", method.name());
    }
}

#[test]
fn adaptive_methods_meet_their_tolerance() {
    let exact = *fixed(Method::Dop853, REFERENCE_STEP).y();
    for method in [Method::Dopri5, Method::Dop853, Method::Vern7, Method::Vern9] {
        let mut errors = Vec::new();
        for tol in [1e-6, 1e-8, 1e-10] {
            let opts = SolverOptions { method, rtol: tol, atol: tol, ..Default::default() };
            let mut s = Solver::new(model(), 0.0, start(), T_END, opts).unwrap();
            let e = max_error(&s.advance_to(T_END).unwrap(), &exact);
            // Global error over 5 s of a chaotic system may exceed the local tolerance by a
            // modest factor, never by orders of magnitude.
            assert!(e < 1e3 * tol, "{} at tol {tol}: error {e}", method.name());
            errors.push(e);
        }
        assert!(errors[2] < errors[0] * 1e-2, "{}: tightening the tolerance must help: {errors:?}", method.name());
    }
}
