//! The integrator behind [`crate::simulation::LiveSim`]: the links alone (4 states) when the pole
//! turns at a constant rate, as the report's rig has always been run, and the links with the
//! pole's angle and rate ([`WithPole`], 6 states) for any other drive (PHYSICS §10).

use rotpend_core::model::{Model, State, WithPole};
use rotpend_core::ode::{SolveError, Solver, SolverOptions};
use rotpend_render::video::Pose;

/// One of the two solvers, with what it needs to report the pole's angle.
pub enum LiveSolver {
    /// A constant rate: φ = `phi0` + Ω (t − `t0`), so that φ stays continuous across a change of
    /// drive at `t0`.
    Constant {
        /// The links, `[θ1, θ2, θ̇1, θ̇2]`.
        solver: Box<Solver<Model, 4>>,
        /// Ω, rad/s.
        omega: f64,
        /// Time the solver started, s.
        t0: f64,
        /// φ at `t0`, rad.
        phi0: f64,
    },
    /// Any other drive: `[θ1, θ2, θ̇1, θ̇2, φ, Ω]`.
    Driven(Box<Solver<WithPole, 6>>),
}

impl LiveSolver {
    /// A solver for `model` at `pose` (its `t`, links, φ and, for a free pole, Ω; a prescribed
    /// drive's Ω is its own Ω(t)).
    pub fn new(model: &Model, pose: &Pose, options: SolverOptions) -> Result<Self, SolveError> {
        let t = pose.t;
        let [a, b, c, d] = pose.state.to_array();
        Ok(if model.has_constant_rate() {
            let solver = Solver::new(model.clone(), t, [a, b, c, d], f64::INFINITY, options)?;
            LiveSolver::Constant { solver: Box::new(solver), omega: model.pole_rate(), t0: t, phi0: pose.pole_angle }
        } else {
            let omega = if model.has_free_pole() { pose.pole_rate } else { model.prescribed_rate(t).0 };
            let y = [a, b, c, d, pose.pole_angle, omega];
            LiveSolver::Driven(Box::new(Solver::new(WithPole(model.clone()), t, y, f64::INFINITY, options)?))
        })
    }

    /// The start of a run at t = 0: φ = 0 and Ω the drive's initial rate.
    pub fn start_pose(model: &Model, start: State) -> Pose {
        Pose { t: 0.0, state: start, pole_angle: 0.0, pole_rate: model.prescribed_rate(0.0).0 }
    }

    /// Time the solver has reached, s.
    pub fn t(&self) -> f64 {
        match self {
            LiveSolver::Constant { solver, .. } => solver.t(),
            LiveSolver::Driven(solver) => solver.t(),
        }
    }

    /// Start of the last accepted step, s.
    pub fn t_prev(&self) -> f64 {
        match self {
            LiveSolver::Constant { solver, .. } => solver.t_prev(),
            LiveSolver::Driven(solver) => solver.t_prev(),
        }
    }

    /// One accepted step.
    pub fn step(&mut self) -> Result<(), SolveError> {
        match self {
            LiveSolver::Constant { solver, .. } => solver.step(),
            LiveSolver::Driven(solver) => solver.step(),
        }
    }

    /// The pose at `t` inside the last accepted step.
    pub fn interpolate(&mut self, t: f64) -> Result<Pose, SolveError> {
        Ok(match self {
            LiveSolver::Constant { solver, omega, t0, phi0 } => {
                let state = State::from_array(&solver.interpolate(t)?);
                Pose { t, state, pole_angle: *phi0 + *omega * (t - *t0), pole_rate: *omega }
            }
            LiveSolver::Driven(solver) => {
                let y = solver.interpolate(t)?;
                let model = &solver.system().0;
                // A prescribed drive's Ω is exact; the state's copy only follows it.
                let pole_rate = if model.has_free_pole() { y[5] } else { model.prescribed_rate(t).0 };
                Pose { t, state: WithPole::state(&y), pole_angle: y[4], pole_rate }
            }
        })
    }

    /// Steps to `t` and returns the pose there.
    pub fn advance_to(&mut self, t: f64) -> Result<Pose, SolveError> {
        while self.t() < t {
            self.step()?;
        }
        self.interpolate(t)
    }

    /// The links' state where the solver is now.
    pub fn links(&self) -> State {
        match self {
            LiveSolver::Constant { solver, .. } => State::from_array(solver.y()),
            LiveSolver::Driven(solver) => WithPole::state(solver.y()),
        }
    }
}
