//! Ensembles on SIMD lanes give, for every trajectory, exactly the scalar solver's result.

use std::f64::consts::PI;

use rotpend_core::model::{Damping, Model, ModelParams};
use rotpend_core::ode::controller::{Powers, StepController};
use rotpend_core::ode::ensemble::{Trajectory, lane_width, lane_widths, solve_ensemble, solve_ensemble_with};
use rotpend_core::ode::{Method, SolveError, Solver, SolverOptions};

/// Random starts over the whole torus with rates up to ±4 rad/s, and end times of 0 to 6 s
/// (some trajectories end where they start), from a fixed seed.
fn trajectories(count: usize) -> Vec<Trajectory<4>> {
    let mut state = 0x9E3779B97F4A7C15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|i| {
            let y0 = [PI * (2.0 * next() - 1.0), PI * (2.0 * next() - 1.0), 8.0 * next() - 4.0, 8.0 * next() - 4.0];
            let t0 = if i % 5 == 0 { 1.5 } else { 0.0 };
            let t_end = if i % 11 == 3 { t0 } else { t0 + 6.0 * next() };
            Trajectory { t0, y0, t_end }
        })
        .collect()
}

fn scalar(model: &Model, tr: &Trajectory<4>, options: SolverOptions) -> Result<[f64; 4], SolveError> {
    Solver::new(model, tr.t0, tr.y0, tr.t_end, options)?.advance_to(tr.t_end)
}

fn bits(r: &Result<[f64; 4], SolveError>) -> Result<[u64; 4], String> {
    r.as_ref().map(|y| y.map(f64::to_bits)).map_err(|e| e.to_string())
}

/// Every lane count this CPU has gives, trajectory by trajectory, the scalar solver's bits (or
/// its error).
fn check(model: &Model, options: SolverOptions, count: usize) {
    let trs = trajectories(count);
    let want: Vec<_> = trs.iter().map(|tr| bits(&scalar(model, tr, options))).collect();
    let mut runs: Vec<_> = lane_widths()
        .into_iter()
        .map(|lanes| {
            let run = solve_ensemble_with(model, &trs, options, lanes);
            (lanes.to_string(), run.unwrap_or_else(|| panic!("lane_widths lists {lanes}")))
        })
        .collect();
    runs.push(("auto".to_string(), solve_ensemble(model, &trs, options)));
    for (lanes, run) in &runs {
        let got: Vec<_> = run.iter().map(bits).collect();
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g, w, "{lanes} lanes, trajectory {i}: {:?}", trs[i]);
        }
    }
}

fn model(params: ModelParams) -> Model {
    params.validate().unwrap_or_else(|e| panic!("{e}"))
}

fn preset3() -> Model {
    model(ModelParams { pole_rate: PI, ..ModelParams::default() })
}

fn options(tol: f64) -> SolverOptions {
    SolverOptions { method: Method::Vern9, rtol: tol, atol: tol, ..SolverOptions::default() }
}

#[test]
fn lanes_give_the_scalar_solvers_bits_for_every_lane_count() {
    check(&preset3(), options(1e-8), 120);
    check(&preset3(), SolverOptions { method: Method::Auto, ..options(1e-6) }, 60);
    assert!([1, 2, 4, 8].contains(&lane_width()));
    assert!(lane_widths().contains(&lane_width()) && solve_ensemble_with(&preset3(), &[], options(1e-8), 3).is_none());
}

#[test]
fn lanes_give_the_scalar_bits_with_damping_a_hub_offset_and_step_limits() {
    let damped = ModelParams {
        pole_rate: 2.0 * PI,
        hub_offset: 0.2,
        damping: Damping::Joint { c1: 0.05, c2: 0.02 },
        ..ModelParams::default()
    };
    check(&model(damped), options(1e-10), 40);
    check(&preset3(), SolverOptions { h_max: 0.01, h_init: Some(1e-3), ..options(1e-7) }, 40);
}

#[test]
fn a_trajectory_the_lanes_cannot_finish_gets_the_scalar_solvers_error() {
    // The budget runs out on the longer trajectories only: their error, the others' states.
    let opts = SolverOptions { max_steps: 60, ..options(1e-8) };
    check(&preset3(), opts, 40);
    let errors = solve_ensemble(&preset3(), &trajectories(40), opts).iter().filter(|r| r.is_err()).count();
    assert!(errors > 0 && errors < 40, "{errors} of 40 ran out of steps");
}

#[test]
fn other_methods_and_drives_run_the_scalar_solver() {
    check(&preset3(), SolverOptions { method: Method::Dop853, ..options(1e-8) }, 20);
    let dry = ModelParams {
        pole_rate: PI,
        dry_friction: rotpend_core::model::DryFriction { hinge1: 0.1, hinge2: 0.0 },
        ..ModelParams::default()
    };
    check(&model(dry), options(1e-8), 10);
}

#[test]
fn lanes_give_the_scalar_bits_with_a_controller_of_the_users() {
    // A PI controller with other bounds runs on lanes; one with libm's powers (which lanes
    // cannot repeat) is called lane by lane: the scalar solver's bits either way.
    let wide = StepController { safety: 0.8, fac_min: 0.05, fac_max: 40.0, ..StepController::VERN9 };
    let libm = StepController { powers: Powers::Libm, ..StepController::VERN9 };
    for controller in [wide, libm] {
        check(&preset3(), SolverOptions { controller: Some(controller), ..options(1e-8) }, 40);
    }
}
