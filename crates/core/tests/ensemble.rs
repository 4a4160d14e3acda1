//! Ensembles on SIMD lanes give, for every trajectory, exactly the scalar solver's result.

use std::f64::consts::PI;

use rotpend_core::model::{Damping, Model, ModelParams};
use rotpend_core::ode::controller::{Powers, StepController};
use rotpend_core::ode::ensemble::{
    LaneSystem, Lanes, Trajectory, lane_width, lane_widths, solve_ensemble, solve_ensemble_with,
};
use rotpend_core::ode::{Method, OdeSystem, SolveError, Solver, SolverOptions};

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

fn scalar<S: OdeSystem<N>, const N: usize>(
    system: &S,
    tr: &Trajectory<N>,
    options: SolverOptions,
) -> Result<[f64; N], SolveError> {
    Solver::new(system, tr.t0, tr.y0, tr.t_end, options)?.advance_to(tr.t_end)
}

fn bits<const N: usize>(r: &Result<[f64; N], SolveError>) -> Result<[u64; N], String> {
    r.as_ref().map(|y| y.map(f64::to_bits)).map_err(|e| e.to_string())
}

/// Every lane count this CPU has gives, trajectory by trajectory, the scalar solver's bits (or
/// its error).
fn check(model: &Model, options: SolverOptions, count: usize) {
    check_these(model, options, &trajectories(count));
}

/// [`check`] on the given trajectories of any system.
fn check_these<S: LaneSystem<N>, const N: usize>(system: &S, options: SolverOptions, trs: &[Trajectory<N>]) {
    let want: Vec<_> = trs.iter().map(|tr| bits(&scalar(system, tr, options))).collect();
    let mut runs: Vec<_> = lane_widths()
        .into_iter()
        .map(|lanes| {
            let run = solve_ensemble_with(system, trs, options, lanes);
            (lanes.to_string(), run.unwrap_or_else(|| panic!("lane_widths lists {lanes}")))
        })
        .collect();
    runs.push(("auto".to_string(), solve_ensemble(system, trs, options)));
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
    assert!([2, 4, 8, 16].contains(&lane_width()));
    assert!(lane_widths().contains(&lane_width()) && solve_ensemble_with(&preset3(), &[], options(1e-8), 3).is_none());
    assert!(solve_ensemble_with(&preset3(), &[], options(1e-8), 1).is_none());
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

/// `y' = y²` (blowing up at t = 1/y(0)) beside `z' = 1`: on lanes as in the scalar solver.
struct BlowUp;

impl OdeSystem<2> for BlowUp {
    fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[0] * y[0], 1.0]
    }
}

impl LaneSystem<2> for BlowUp {
    fn has_lanes(&self) -> bool {
        true
    }

    fn rhs_lanes<S: pulp::Simd>(&self, y: &[Lanes<S>; 2]) -> [Lanes<S>; 2] {
        [y[0] * y[0], Lanes::splat(y[0].simd(), 1.0)]
    }
}

#[test]
fn a_trajectory_that_blows_up_gets_the_scalar_solvers_error_and_its_neighbours_their_states() {
    // Over 0 … 3 s, starts from 0.4 up blow up before the end: the solution, its error estimate
    // or its closing evaluation turns infinite or NaN, the steps shrink to nothing, and the
    // scalar solver stops with its error; the others end with their states.
    let trs: Vec<_> = [0.1, 1.0, -2.0, 0.5, 0.3, 3.0, 0.2, 1e100, 0.0, 0.9, -0.5, 0.33, 2.0]
        .iter()
        .map(|&y| Trajectory { t0: 0.0, y0: [y, 0.0], t_end: 3.0 })
        .collect();
    for tol in [1e-6, 1e-10] {
        check_these(&BlowUp, options(tol), &trs);
        let results = solve_ensemble(&BlowUp, &trs, options(tol));
        let failed = results.iter().filter(|r| r.is_err()).count();
        assert!(failed >= 5 && failed < trs.len(), "{failed} of {} failed at {tol}", trs.len());
    }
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
