//! The one place that chooses how a run is integrated: the system (the links with their work
//! integrals for a prescribed drive, six states; with the pole's angle and rate too for a free
//! pole, eight), and the plain solver or, with dry friction, the event-driven stick–slip
//! integration. The batch runs, the animations, the viewer and the sweeps all integrate through
//! [`Integration`], so that they show the same trajectory.

use super::pole_angle::AngleIntegral;
use super::sample::Sample;
use crate::model::{
    Contact, ExtendedState, Model, PoleDrive, RateProfile, State, StickSlip, Switch, WithPoleAndWork, WithWork,
};
use crate::ode::{SolveError, Solver, SolverOptions, SolverStats};

/// Where a run starts: its time, the links' state and the pole's angle and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Time, s.
    pub t: f64,
    /// The links.
    pub state: State,
    /// φ, rad.
    pub pole_angle: f64,
    /// Ω, rad/s: a free pole's rate; a prescribed drive turns at its own Ω(t) whatever this says.
    pub pole_rate: f64,
}

impl Start {
    /// A run from `state` at t = 0, with φ = 0 and the drive's initial rate.
    pub fn at_zero(model: &Model, state: State) -> Self {
        Self { t: 0.0, state, pole_angle: 0.0, pole_rate: model.prescribed_rate(0.0).0 }
    }

    /// `[θ1, θ2, θ̇1, θ̇2, φ, Ω, W_motor, W_diss]` at the start ([`WithPoleAndWork`]'s state, the
    /// works from 0).
    pub(crate) fn with_pole_and_work(&self) -> [f64; 8] {
        let [a, b, c, d] = self.state.to_array();
        [a, b, c, d, self.pole_angle, self.pole_rate, 0.0, 0.0]
    }

    /// The start of a sample: where a run that changes its parameters goes on from.
    pub fn of(sample: &Sample) -> Self {
        Self { t: sample.t, state: sample.state, pole_angle: sample.pole_angle, pole_rate: sample.pole_rate }
    }
}

/// The solver behind a run, by drive and friction.
enum Run {
    /// A prescribed drive (constant or Ω(t)): the solver, bounded by the next corner of the
    /// profile, the corners still ahead (in order) and the run's bound.
    Prescribed { solver: Box<Solver<WithWork, 6>>, corners: Vec<f64>, t_bound: f64 },
    /// A free pole.
    Free(Box<Solver<WithPoleAndWork, 8>>),
    /// A prescribed drive with dry friction (which restarts at the profile's corners itself).
    PrescribedStickSlip(Box<StickSlip<WithWork, 6>>),
    /// A free pole with dry friction.
    FreeStickSlip(Box<StickSlip<WithPoleAndWork, 8>>),
}

/// A run's integration, sampled at increasing times by [`Integration::sample_at`].
pub struct Integration {
    /// The model in the run's current contact mode (what a sample's `stuck` reads).
    model: Model,
    run: Run,
    /// φ(t) of a prescribed drive.
    angle: AngleIntegral,
    start: Start,
}

/// The corners of a prescribed profile strictly between `t0` and `t_bound`, in order: where the
/// right-hand side bends, so that no step may cross one.
fn corners_between(drive: &PoleDrive, t0: f64, t_bound: f64) -> Vec<f64> {
    let mut corners = match drive {
        PoleDrive::Profile(p) => p.corners(),
        _ => Vec::new(),
    };
    corners.retain(|&c| c > t0 && c < t_bound);
    corners.sort_by(f64::total_cmp);
    corners
}

impl Integration {
    /// An integration of `model` from `start` that will not step past `t_bound` (which may be
    /// infinite). With dry friction it starts in the contact mode the start is consistent with
    /// (a hinge at relative rest sticks if friction can hold it).
    pub fn new(model: &Model, start: &Start, t_bound: f64, options: SolverOptions) -> Result<Self, SolveError> {
        let t0 = start.t;
        let dry = model.has_dry_friction();
        let [a, b, c, d] = start.state.to_array();
        let run = if model.has_free_pole() {
            let y = start.with_pole_and_work();
            let system = WithPoleAndWork(model.clone());
            if dry {
                Run::FreeStickSlip(Box::new(StickSlip::new(system, t0, y, t_bound, options, &[])?))
            } else {
                Run::Free(Box::new(Solver::new(system, t0, y, t_bound, options)?))
            }
        } else {
            let y = [a, b, c, d, 0.0, 0.0];
            let corners = corners_between(model.drive(), t0, t_bound);
            let system = WithWork(model.clone());
            if dry {
                Run::PrescribedStickSlip(Box::new(StickSlip::new(system, t0, y, t_bound, options, &corners)?))
            } else {
                let bound = corners.first().copied().unwrap_or(t_bound);
                let solver = Box::new(Solver::new(system, t0, y, bound, options)?);
                Run::Prescribed { solver, corners, t_bound }
            }
        };
        let profile: Option<RateProfile> = match model.drive() {
            PoleDrive::Profile(p) => Some(p.clone()),
            _ => None,
        };
        let angle = AngleIntegral::new(model.pole_rate(), profile, t0, start.pole_angle);
        let mut integration = Self { model: model.clone(), run, angle, start: *start };
        integration.model.set_contact(integration.contact());
        Ok(integration)
    }

    /// The state with its work integrals, φ and Ω at `t` (≥ the previous call's).
    fn advance_to(&mut self, t: f64) -> Result<(ExtendedState, f64, f64), SolveError> {
        let links_and_work = |y: &[f64; 8]| ExtendedState::from_array(&[y[0], y[1], y[2], y[3], y[6], y[7]]);
        match &mut self.run {
            Run::Prescribed { solver, corners, t_bound } => {
                // Stop exactly at each corner of the profile and restart there: stepping across a
                // jump in Ω̇ would spoil the motor power's integral unseen by the error estimate.
                // The solver's bound is the next corner, so no step ever crosses one.
                while let Some(&corner) = corners.first()
                    && corner <= t
                {
                    let y = solver.advance_to(corner)?;
                    corners.remove(0);
                    solver.restart(corner, y);
                    solver.set_t_bound(corners.first().copied().unwrap_or(*t_bound));
                }
                let x = ExtendedState::from_array(&solver.advance_to(t)?);
                Ok((x, self.angle.at(t), self.model.prescribed_rate(t).0))
            }
            Run::Free(solver) => {
                let y = solver.advance_to(t)?;
                Ok((links_and_work(&y), y[4], y[5]))
            }
            Run::PrescribedStickSlip(run) => {
                let x = ExtendedState::from_array(&run.advance_to(t)?);
                Ok((x, self.angle.at(t), self.model.prescribed_rate(t).0))
            }
            Run::FreeStickSlip(run) => {
                let y = run.advance_to(t)?;
                Ok((links_and_work(&y), y[4], y[5]))
            }
        }
    }

    /// Everything at `t` (not before the last time asked for), read from the dense output: the
    /// integrator keeps its own step sizes. At the start's time the pole's angle is the start's.
    pub fn sample_at(&mut self, t: f64) -> Result<Sample, SolveError> {
        let (x, angle, rate) = self.advance_to(t)?;
        let angle = if t == self.start.t { self.start.pole_angle } else { angle };
        self.model.set_contact(self.contact());
        Ok(Sample::at(&self.model, t, &x, angle, rate))
    }

    /// The model being integrated, in its current contact mode.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Where the run started.
    pub fn start(&self) -> &Start {
        &self.start
    }

    /// Integrator work so far.
    pub fn stats(&self) -> SolverStats {
        match &self.run {
            Run::Prescribed { solver, .. } => solver.stats(),
            Run::Free(solver) => solver.stats(),
            Run::PrescribedStickSlip(run) => run.stats(),
            Run::FreeStickSlip(run) => run.stats(),
        }
    }

    /// The hinges' contact mode now (both slipping without dry friction).
    pub fn contact(&self) -> Contact {
        match &self.run {
            Run::PrescribedStickSlip(run) => run.contact(),
            Run::FreeStickSlip(run) => run.contact(),
            Run::Prescribed { .. } | Run::Free(_) => Contact::default(),
        }
    }

    /// With dry friction, the start's contact mode and every switch since; empty without.
    pub fn switches(&self) -> &[Switch] {
        match &self.run {
            Run::PrescribedStickSlip(run) => run.switches(),
            Run::FreeStickSlip(run) => run.switches(),
            Run::Prescribed { .. } | Run::Free(_) => &[],
        }
    }
}
