//! The integrator behind [`crate::simulation::LiveSim`]: the links alone (4 states) when the pole
//! turns at a constant rate, as the report's rig has always been run, and the links with the
//! pole's angle and rate ([`WithPole`], 6 states) for any other drive (PHYSICS §10). A model with
//! dry friction in its hinges runs either system through the event-driven stick–slip integration
//! ([`StickSlip`], PHYSICS §11): a plain solver would keep one contact mode forever.

use rotpend_core::model::{Contact, Model, PoleDrive, State, StickSlip, WithPole};
use rotpend_core::ode::{SolveError, Solver, SolverOptions};
use rotpend_render::video::Pose;

/// φ of a constant rate: φ = `phi0` + Ω (t − `t0`), so that φ stays continuous across a change
/// of drive at `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantPole {
    /// Ω, rad/s.
    pub omega: f64,
    /// Time the solver started, s.
    pub t0: f64,
    /// φ at `t0`, rad.
    pub phi0: f64,
}

impl ConstantPole {
    fn pose(&self, t: f64, y: &[f64; 4]) -> Pose {
        Pose {
            t,
            state: State::from_array(y),
            pole_angle: self.phi0 + self.omega * (t - self.t0),
            pole_rate: self.omega,
        }
    }
}

/// The pose of a six-state `y` at `t` of `model`.
fn driven_pose(model: &Model, t: f64, y: &[f64; 6]) -> Pose {
    // A prescribed drive's Ω is exact; the state's copy only follows it.
    let pole_rate = if model.has_free_pole() { y[5] } else { model.prescribed_rate(t).0 };
    Pose { t, state: WithPole::state(y), pole_angle: y[4], pole_rate }
}

/// One of the solvers, with what it needs to report the pole's angle.
pub enum LiveSolver {
    /// A constant rate, no dry friction: the links, `[θ1, θ2, θ̇1, θ̇2]`.
    Constant(Box<Solver<Model, 4>>, ConstantPole),
    /// Any other drive, no dry friction: `[θ1, θ2, θ̇1, θ̇2, φ, Ω]`.
    Driven(Box<Solver<WithPole, 6>>),
    /// A constant rate with dry friction: the links through the stick–slip integration.
    StickSlipConstant(Box<StickSlip<Model, 4>>, ConstantPole),
    /// Any other drive with dry friction: links and pole through the stick–slip integration.
    StickSlipDriven(Box<StickSlip<WithPole, 6>>),
}

impl LiveSolver {
    /// A solver for `model` at `pose` (its `t`, links, φ and, for a free pole, Ω; a prescribed
    /// drive's Ω is its own Ω(t)). With dry friction the run starts in the contact mode the
    /// pose is consistent with (a hinge at relative rest sticks if friction can hold it).
    pub fn new(model: &Model, pose: &Pose, options: SolverOptions) -> Result<Self, SolveError> {
        let t = pose.t;
        let links = pose.state.to_array();
        let [a, b, c, d] = links;
        let pole = ConstantPole { omega: model.pole_rate(), t0: t, phi0: pose.pole_angle };
        let omega = if model.has_free_pole() { pose.pole_rate } else { model.prescribed_rate(t).0 };
        let y6 = [a, b, c, d, pose.pole_angle, omega];
        let inf = f64::INFINITY;
        Ok(match (model.has_dry_friction(), model.has_constant_rate()) {
            (false, true) => LiveSolver::Constant(Box::new(Solver::new(model.clone(), t, links, inf, options)?), pole),
            (false, false) => LiveSolver::Driven(Box::new(Solver::new(WithPole(model.clone()), t, y6, inf, options)?)),
            (true, true) => LiveSolver::StickSlipConstant(
                Box::new(StickSlip::new(model.clone(), t, links, inf, options, &[])?),
                pole,
            ),
            (true, false) => {
                // A ramp's corners, where the right-hand side bends: the stick–slip run restarts
                // there (those before `t` are dropped by `StickSlip::new`).
                let corners = match model.drive() {
                    PoleDrive::Profile(p) => p.corners(),
                    _ => Vec::new(),
                };
                let run = StickSlip::new(WithPole(model.clone()), t, y6, inf, options, &corners)?;
                LiveSolver::StickSlipDriven(Box::new(run))
            }
        })
    }

    /// The start of a run at t = 0: φ = 0 and Ω the drive's initial rate.
    pub fn start_pose(model: &Model, start: State) -> Pose {
        Pose { t: 0.0, state: start, pole_angle: 0.0, pole_rate: model.prescribed_rate(0.0).0 }
    }

    /// Steps to `t` (not before the last time asked for) and returns the pose there, read from
    /// the dense output; the integrator keeps its own step sizes.
    pub fn advance_to(&mut self, t: f64) -> Result<Pose, SolveError> {
        Ok(match self {
            LiveSolver::Constant(solver, pole) => {
                while solver.t() < t {
                    solver.step()?;
                }
                pole.pose(t, &solver.interpolate(t)?)
            }
            LiveSolver::Driven(solver) => {
                while solver.t() < t {
                    solver.step()?;
                }
                let y = solver.interpolate(t)?;
                driven_pose(&solver.system().0, t, &y)
            }
            LiveSolver::StickSlipConstant(run, pole) => pole.pose(t, &run.advance_to(t)?),
            LiveSolver::StickSlipDriven(run) => {
                let y = run.advance_to(t)?;
                driven_pose(&run.solver().system().0, t, &y)
            }
        })
    }

    /// The contact mode of the hinges at the last time asked for; `None` without dry friction.
    pub fn contact(&self) -> Option<Contact> {
        match self {
            LiveSolver::Constant(..) | LiveSolver::Driven(_) => None,
            LiveSolver::StickSlipConstant(run, _) => Some(run.contact()),
            LiveSolver::StickSlipDriven(run) => Some(run.contact()),
        }
    }

    /// When the current contact mode began, s, if the run has switched modes since it started;
    /// `None` while it is still in the mode it started in (or has no dry friction).
    pub fn switched_at(&self) -> Option<f64> {
        let switches = match self {
            LiveSolver::Constant(..) | LiveSolver::Driven(_) => return None,
            LiveSolver::StickSlipConstant(run, _) => run.switches(),
            LiveSolver::StickSlipDriven(run) => run.switches(),
        };
        // The first entry is the start itself.
        switches.get(1..).and_then(|s| s.last()).map(|s| s.t)
    }
}
