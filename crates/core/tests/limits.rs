//! Limits, symmetries and known solutions (docs/physics.md §7, STYLE habit 5).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{report_model, report_start};
use rotpend_core::analysis::linear_stability::{Linearization, equilibrium_start};
use rotpend_core::model::{Link, Model, ModelParams, State};
use rotpend_core::ode::{Method, OdeSystem, SolveError, Solver, SolverOptions};
use rotpend_core::simulate::{RunSpec, simulate};
use std::f64::consts::PI;

const G: f64 = 9.81;

/// Small-oscillation frequencies from the eigenvalues of the linearization, rad/s, ascending.
fn frequencies(model: &Model) -> [f64; 2] {
    let ev = Linearization::at(model, 0.0, 0.0).eigenvalues(false);
    let mut w: Vec<f64> = ev.iter().map(|e| e.im.abs()).collect();
    w.sort_by(f64::total_cmp);
    [w[0], w[2]]
}

#[test]
fn non_spinning_small_oscillations_have_the_textbook_frequencies() {
    let model = report_model(0.0, 0.0);
    let expected = [((3.0 - 6.0 / 7f64.sqrt()) * G).sqrt(), ((3.0 + 6.0 / 7f64.sqrt()) * G).sqrt()];
    let got = frequencies(&model);
    for k in 0..2 {
        assert!((got[k] - expected[k]).abs() < 1e-12 * expected[k], "ω{}: {} vs {}", k + 1, got[k], expected[k]);
    }
}

#[test]
fn a_small_oscillation_in_the_slow_mode_has_the_slow_period() {
    // Independent of the linear algebra: integrate a 1e-6 rad oscillation in the slow mode shape
    // and time its zero crossings.
    let model = report_model(0.0, 0.0);
    let w = ((3.0 - 6.0 / 7f64.sqrt()) * G).sqrt();
    // Mode shape from (K − ω² M) x = 0 with M = [[4/3, 1/2], [1/2, 1/3]], K = g diag(3/2, 1/2).
    let ratio = (1.5 * G - w * w * 4.0 / 3.0) / (w * w * 0.5);
    let amp = 1e-6;
    let y0 = [amp, amp * ratio, 0.0, 0.0];
    let opts = SolverOptions { rtol: 1e-13, atol: 1e-16, ..Default::default() };
    let mut solver = Solver::new(model, 0.0, y0, 40.0, opts).unwrap();
    let (mut last_t, mut last_y, mut crossings) = (0.0, y0[0], Vec::new());
    let dt = 1e-3;
    for i in 1..=40_000 {
        let t = i as f64 * dt;
        let y = solver.advance_to(t).unwrap()[0];
        if last_y > 0.0 && y <= 0.0 {
            crossings.push(last_t + dt * last_y / (last_y - y));
        }
        (last_t, last_y) = (t, y);
    }
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    assert!((period - 2.0 * PI / w).abs() < 1e-6, "period {period} vs {}", 2.0 * PI / w);
}

#[test]
fn undamped_run_integrated_back_returns_to_its_start() {
    for pole_rate in [0.0, PI, 2.0 * PI] {
        let model = report_model(pole_rate, 0.0);
        let opts = SolverOptions { rtol: 1e-13, atol: 1e-13, ..Default::default() };
        let mut fwd = Solver::new(&model, 0.0, report_start().to_array(), 3.0, opts).unwrap();
        let end = State::from_array(&fwd.advance_to(3.0).unwrap()).reversed();
        let mut back = Solver::new(&model, 0.0, end.to_array(), 3.0, opts).unwrap();
        let again = State::from_array(&back.advance_to(3.0).unwrap()).reversed();
        let err =
            again.to_array().iter().zip(report_start().to_array()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-8, "Ω = {pole_rate}: returned {err} away");
    }
}

#[test]
fn damped_preset_4_settles_on_the_tilted_equilibrium() {
    let model = report_model(PI, 2.0);
    let report = simulate(&model, report_start(), &RunSpec::default(), |_| Ok::<_, ()>(())).unwrap();
    let s = report.last.state;
    let (t1, t2) = (0.6861586314, 0.8516059023);
    let d = (s.theta1.abs() - t1).abs().max((s.theta2.abs() - t2).abs());
    assert!(d < 1e-5 && s.theta1.signum() == s.theta2.signum(), "ended at {s:?}");
    assert!(s.theta1_dot.abs() < 1e-4 && s.theta2_dot.abs() < 1e-4);
}

#[test]
fn hanging_state_loses_stability_at_the_first_natural_frequency() {
    // docs/physics.md §7: Ω² = (3 − 6/√7) g/l.
    let critical = ((3.0 - 6.0 / 7f64.sqrt()) * G).sqrt();
    let growth = |omega: f64| Linearization::at(&report_model(omega, 0.0), 0.0, 0.0).eigenvalues(false)[0].re;
    assert!(growth(critical * (1.0 - 1e-6)) < 1e-9, "stable just below");
    assert!(growth(critical * (1.0 + 1e-6)) > 1e-6, "unstable just above");
    assert!((critical - 2.6801).abs() < 1e-4);
}

#[test]
fn single_point_mass_loses_the_hanging_state_at_g_over_l() {
    // Link 1 a point mass at its tip (a = l, J = 0); link 2 negligible. K11(0) = G1 − Ω² I1.
    let l = 0.7;
    let link1 = Link { m: 1.0, l, a: l, j: 0.0, axial: 0.0 };
    let link2 = Link { m: 1e-12, l: 1e-3, a: 5e-4, j: 1e-20, axial: 0.0 };
    let params = |pole_rate| ModelParams { link1, link2, pole_rate, ..ModelParams::default() };
    let critical = (G / l).sqrt();
    let k11 = |w: f64| params(w).validate().unwrap().effective_potential_hessian(0.0, 0.0)[0][0];
    assert!(k11(critical * 0.999) > 0.0 && k11(critical * 1.001) < 0.0);
    assert!((k11(critical) / G).abs() < 1e-9);
}

#[test]
fn starts_on_equilibria_are_recognized() {
    // Scenario 5's start (π, π) at Ω = π is an unstable equilibrium; scenario 3's start is none;
    // the hanging state at Ω = 0 is a stable one.
    let inverted = State { theta1: PI, theta2: PI, ..State::default() };
    let start = equilibrium_start(&report_model(PI, 0.0), &inverted).expect("(π, π) is an equilibrium");
    assert!(start.is_unstable());
    let tau = start.e_folding_time().unwrap();
    assert!(tau > 0.05 && tau < 1.0, "e-folding time {tau}");
    assert!(equilibrium_start(&report_model(PI, 0.0), &report_start()).is_none());
    let hanging = equilibrium_start(&report_model(0.0, 2.0), &State::default()).unwrap();
    assert!(!hanging.is_unstable());
    // Without friction a stable equilibrium's eigenvalues are imaginary: the round-off in their
    // real parts is no growth (it once made hanging at rest "unstable", e-folding in 4e14 s).
    let defaults = ModelParams::default().validate().unwrap();
    for model in [report_model(0.0, 0.0), report_model(2.0, 0.0), defaults] {
        let pole_rate = model.pole_rate();
        let hanging = equilibrium_start(&model, &State::default()).unwrap();
        assert!(!hanging.is_unstable() && hanging.growth_rate == 0.0, "Ω = {pole_rate}: {hanging:?}");
        assert!(hanging.eigenvalues.iter().all(|e| e.im.abs() > 1.0), "oscillatory modes: {hanging:?}");
    }
    // Still unstable without friction: the inverted state.
    assert!(equilibrium_start(&report_model(PI, 0.0), &inverted).unwrap().growth_rate > 1.0);
}

#[test]
fn inverted_start_keeps_the_jacobi_integral_at_two_mgl() {
    // docs/physics.md §9: h = U(π, π) = 2 m g l = 19.62 J, and stays there without friction.
    let model = report_model(PI, 0.0);
    let inverted = State { theta1: PI, theta2: PI, ..State::default() };
    let solver = SolverOptions { rtol: 1e-12, atol: 1e-12, ..Default::default() };
    let report = simulate(&model, inverted, &RunSpec { solver, ..RunSpec::default() }, |_| Ok::<_, ()>(())).unwrap();
    assert!((report.initial.energies.jacobi - 2.0 * G).abs() < 1e-12);
    assert!(report.max_jacobi_drift < 1e-9 * 2.0 * G, "drift {}", report.max_jacobi_drift);
}

struct Blowup;
impl OdeSystem<1> for Blowup {
    fn rhs(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
        [y[0] * y[0]]
    }
}

#[test]
fn finite_time_blowup_is_an_error_that_says_when() {
    // y' = y², y(0) = 1 blows up at t = 1.
    for method in [Method::Dopri5, Method::Dop853, Method::Rk4 { dt: 1e-3 }] {
        let mut s = Solver::new(Blowup, 0.0, [1.0], 2.0, SolverOptions { method, ..Default::default() }).unwrap();
        match s.advance_to(2.0) {
            Err(
                SolveError::StepSizeUnderflow { t, .. }
                | SolveError::NonFinite { t, .. }
                | SolveError::StepBudgetExhausted { t, .. },
            ) => {
                assert!((t - 1.0).abs() < 0.01, "{}: stopped at {t}", method.name())
            }
            other => panic!("{}: expected an error, got {other:?}", method.name()),
        }
    }
}

#[test]
fn step_budget_is_enforced() {
    let opts = SolverOptions { max_steps: 10, ..Default::default() };
    let mut s = Solver::new(report_model(PI, 0.0), 0.0, report_start().to_array(), 100.0, opts).unwrap();
    assert!(matches!(s.advance_to(100.0), Err(SolveError::StepBudgetExhausted { max_steps: 10, .. })));
}

#[test]
fn samples_land_exactly_on_the_output_grid() {
    let spec = RunSpec { t_end: 1.0, dt_out: 0.3, ..RunSpec::default() };
    let mut times = Vec::new();
    simulate(&report_model(PI, 0.0), report_start(), &spec, |s| {
        times.push(s.t);
        Ok::<_, ()>(())
    })
    .unwrap();
    assert_eq!(times, vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]);
    let spec = RunSpec { t_end: 20.0, dt_out: 0.01, ..RunSpec::default() };
    assert_eq!(spec.sample_count(), 2001);
    assert_eq!(spec.sample_time(2000), 20.0);
}
