//! What a sweep measures of one run: where it ends, when it first flips, how far its Jacobi
//! integral drifts.

use crate::model::{Model, State, WithPoleAndWork};
use crate::ode::events::{EventFn, first_crossing};
use crate::ode::{OdeSystem, SolveError, Solver, SolverOptions};
use crate::simulate::{Integration, Start};

/// Where a run of the links ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd {
    /// The links' state at `t_end`.
    pub state: State,
    /// Ω at `t_end`, rad/s.
    pub pole_rate: f64,
    /// Whether dry friction holds both hinges stuck at `t_end`.
    pub all_stuck: bool,
}

/// The end at `t_end` of a run from `start`. A constant rate without dry friction, which the
/// ensemble's lanes can run, integrates the links alone (the four-state model, the system the
/// lanes run: [`crate::ode::ensemble`]), so that a sweep's points give the same bits on lanes
/// and off; every other run is `rotpend run`'s own integration ([`Integration`]).
pub fn end_of_run(model: &Model, start: State, t_end: f64, options: SolverOptions) -> Result<RunEnd, SolveError> {
    if model.has_constant_rate() && !model.has_dry_friction() {
        let y = Solver::new(model, 0.0, start.to_array(), t_end, options)?.advance_to(t_end)?;
        return Ok(RunEnd { state: State::from_array(&y), pole_rate: model.pole_rate(), all_stuck: false });
    }
    let mut run = Integration::new(model, &Start::at_zero(model, start), t_end, options)?;
    let end = run.sample_at(t_end)?;
    Ok(RunEnd { state: end.state, pole_rate: end.pole_rate, all_stuck: end.stuck == [true, true] })
}

/// How exactly a flip's time is located, s.
pub const FLIP_TIME_TOLERANCE: f64 = 1e-10;

/// The first time either link passes over the top (θᵢ crosses an odd multiple of π, where
/// cos(θᵢ/2) changes sign), located by the event locator to [`FLIP_TIME_TOLERANCE`]; `None` if
/// neither does before `t_end`.
pub fn first_flip(model: &Model, start: State, t_end: f64, options: SolverOptions) -> Result<Option<f64>, SolveError> {
    if model.has_free_pole() {
        // The free pole's own system (with its work integrals, as `rotpend run` integrates it).
        let y0 = Start::at_zero(model, start).with_pole_and_work();
        flip_of(WithPoleAndWork(model.clone()), y0, t_end, options)
    } else {
        flip_of(model, start.to_array(), t_end, options)
    }
}

fn flip_of<S: OdeSystem<N>, const N: usize>(
    system: S,
    y0: [f64; N],
    t_end: f64,
    options: SolverOptions,
) -> Result<Option<f64>, SolveError> {
    let mut solver = Solver::new(system, 0.0, y0, t_end, options)?;
    let over_the_top: [EventFn<N>; 2] = [&|y| (y[0] / 2.0).cos(), &|y| (y[1] / 2.0).cos()];
    Ok(first_crossing(&mut solver, &over_the_top, FLIP_TIME_TOLERANCE)?.map(|c| c.t))
}

/// `max |h − h(0)|` of the Jacobi integral over the solver's steps from `start` to `t_end`, J:
/// how well a constant-rate run keeps it.
pub fn max_jacobi_drift(model: &Model, start: State, t_end: f64, options: SolverOptions) -> Result<f64, SolveError> {
    let h0 = model.energies(&start).jacobi;
    let mut solver = Solver::new(model, 0.0, start.to_array(), t_end, options)?;
    let mut drift: f64 = 0.0;
    while solver.t() < t_end {
        solver.step()?;
        drift = drift.max((model.energies(&State::from_array(solver.y())).jacobi - h0).abs());
    }
    Ok(drift)
}
