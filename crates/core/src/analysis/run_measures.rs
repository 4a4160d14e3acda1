//! What a sweep measures of one run, integrated on the links (the system the ensemble's lanes
//! run), or with the pole's angle and rate for a free pole: where it ends, when it first flips,
//! how far its Jacobi integral drifts.

use crate::model::{Model, PoleDrive, State, StickSlip, WithPole};
use crate::ode::events::{EventFn, first_crossing};
use crate::ode::{OdeSystem, SolveError, Solver, SolverOptions};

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

/// The end at `t_end` of a run from `start`, integrated on the links alone (the four-state
/// model, whose prescribed Ω(t) is exact) or with the pole's angle and rate for a free pole,
/// stick–slip with dry friction: the system the ensemble's lanes run
/// ([`crate::ode::ensemble`]), so that a sweep's points give the same bits on lanes and off.
pub fn end_of_run(model: &Model, start: State, t_end: f64, options: SolverOptions) -> Result<RunEnd, SolveError> {
    let corners = match model.drive() {
        PoleDrive::Profile(p) => p.corners(),
        _ => Vec::new(),
    };
    let rate_at_end = model.prescribed_rate(t_end).0;
    Ok(match (model.has_free_pole(), model.has_dry_friction()) {
        (true, dry) => {
            let system = WithPole(model.clone());
            let y0 = system.initial(&start);
            let (y, all_stuck) = if dry {
                let mut run = StickSlip::new(system, 0.0, y0, t_end, options, &[])?;
                (run.advance_to(t_end)?, run.contact().all_stuck())
            } else {
                (Solver::new(system, 0.0, y0, t_end, options)?.advance_to(t_end)?, false)
            };
            RunEnd { state: WithPole::state(&y), pole_rate: y[5], all_stuck }
        }
        (false, true) => {
            let mut run = StickSlip::new(model.clone(), 0.0, start.to_array(), t_end, options, &corners)?;
            let y = run.advance_to(t_end)?;
            RunEnd { state: State::from_array(&y), pole_rate: rate_at_end, all_stuck: run.contact().all_stuck() }
        }
        (false, false) => {
            let y = Solver::new(model, 0.0, start.to_array(), t_end, options)?.advance_to(t_end)?;
            RunEnd { state: State::from_array(&y), pole_rate: rate_at_end, all_stuck: false }
        }
    })
}

/// How exactly a flip's time is located, s.
pub const FLIP_TIME_TOLERANCE: f64 = 1e-10;

/// The first time either link passes over the top (θᵢ crosses an odd multiple of π, where
/// cos(θᵢ/2) changes sign), located by the event locator to [`FLIP_TIME_TOLERANCE`]; `None` if
/// neither does before `t_end`.
pub fn first_flip(model: &Model, start: State, t_end: f64, options: SolverOptions) -> Result<Option<f64>, SolveError> {
    if model.has_free_pole() {
        let system = WithPole(model.clone());
        let y0 = system.initial(&start);
        flip_of(system, y0, t_end, options)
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
