//! One run of the model: integrate, sample on a uniform grid by dense output, and keep the
//! diagnostics (Jacobi drift, energy balance) that tell whether the run can be trusted.

use thiserror::Error;

use crate::model::{
    Contact, Energies, ExtendedState, Model, PoleDrive, State, StickSlip, Switch, WithPoleAndWork, WithWork,
};
use crate::ode::{SolveError, Solver, SolverOptions, SolverStats};

use self::pole_angle::AngleIntegral;

mod pole_angle;

/// Most output rows one run may produce (so a typo in `dt_out` cannot fill a disk).
pub const MAX_SAMPLES: u64 = 100_000_000;

/// Relative slack with which `t_end` counts as a whole multiple of `dt_out`.
const GRID_SLACK: f64 = 1e-9;

/// What to integrate and how to sample it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// End time, s (> 0). The run starts at t = 0.
    pub t_end: f64,
    /// Output interval, s (0 < dt_out ≤ t_end): samples at 0, dt_out, 2 dt_out, …, t_end.
    pub dt_out: f64,
    /// Integrator and tolerances.
    pub solver: SolverOptions,
}

impl Default for RunSpec {
    /// 20 s sampled every 10 ms with DOP853 at rtol = atol = 1e-10.
    fn default() -> Self {
        Self { t_end: 20.0, dt_out: 0.01, solver: SolverOptions::default() }
    }
}

impl RunSpec {
    /// Checks the sampling fields, naming the one at fault.
    pub fn validate(&self) -> Result<(), SpecError> {
        let bad = |field, value, reason: String| Err(SpecError { field, value, reason });
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return bad("t_end", Some(self.t_end), "must be a finite number > 0 s".into());
        }
        if !(self.dt_out.is_finite() && self.dt_out > 0.0) {
            return bad("dt_out", Some(self.dt_out), "must be a finite number > 0 s".into());
        }
        if self.dt_out > self.t_end {
            return bad("dt_out", Some(self.dt_out), format!("must not exceed t_end = {} s", self.t_end));
        }
        // Counted in floating point where the integer count would saturate (2⁶⁴ intervals).
        let intervals = self.t_end / self.dt_out;
        let rows = if intervals < 1e18 { self.sample_count().to_string() } else { format!("{intervals:.1e}") };
        if intervals >= 1e18 || self.sample_count() > MAX_SAMPLES {
            return bad(
                "dt_out",
                None,
                format!("would give {rows} samples, more than {MAX_SAMPLES}; use a larger dt_out"),
            );
        }
        self.solver.validate().or_else(|e| match e {
            SolveError::InvalidOptions { field, value, reason } => bad(field, value, reason),
            other => bad("solver", None, other.to_string()),
        })
    }

    /// Number of whole output intervals `K`, so samples are `k dt_out` for `k = 0 … K`, then
    /// `t_end` itself if it is not on the grid.
    fn intervals(&self) -> u64 {
        let n = self.t_end / self.dt_out;
        if (n - n.round()).abs() <= GRID_SLACK * n.max(1.0) { n.round() as u64 } else { n.floor() as u64 }
    }

    /// Number of samples the run will produce, the start and the end included.
    pub fn sample_count(&self) -> u64 {
        let k = self.intervals();
        let on_grid = (k as f64 * self.dt_out - self.t_end).abs() <= GRID_SLACK * self.dt_out;
        k + 1 + u64::from(!on_grid)
    }

    /// Time of sample `i` (`i < sample_count()`); the last is exactly `t_end`.
    pub fn sample_time(&self, i: u64) -> f64 {
        if i + 1 >= self.sample_count() { self.t_end } else { i as f64 * self.dt_out }
    }
}

/// A sampling field out of its domain.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}{}", crate::ode::got(.value))]
pub struct SpecError {
    /// The field (`t_end`, `dt_out`, `rtol`, …).
    pub field: &'static str,
    /// The offending value, when one number is at fault.
    pub value: Option<f64>,
    /// Why (the domain it must lie in).
    pub reason: String,
}

/// Everything known at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The state.
    pub state: State,
    /// `[θ̈1, θ̈2]`, rad/s².
    pub accelerations: [f64; 2],
    /// Energies, J (with a free pole's ½ Ip Ω²).
    pub energies: Energies,
    /// Pole angle φ(t) = ∫₀ᵗ Ω dt, rad.
    pub pole_angle: f64,
    /// Pole rate Ω(t), rad/s.
    pub pole_rate: f64,
    /// Angular momentum about the pole axis, `L_z = (Ip + Izz) Ω`, kg·m²/s.
    pub angular_momentum: f64,
    /// The drive's torque on the pole, N·m: what a prescribed drive needs, or a free pole's
    /// torque law.
    pub motor_torque: f64,
    /// Motor power `τ Ω`, W.
    pub motor_power: f64,
    /// Motor work since t = 0, J.
    pub motor_work: f64,
    /// Dissipated work since t = 0 (viscous and dry friction), J.
    pub dissipated_work: f64,
    /// Whether each hinge sticks (dry friction, PHYSICS §11).
    pub stuck: [bool; 2],
}

impl Sample {
    /// The sample at time `t` with the pole at angle `pole_angle` turning at `pole_rate`.
    fn at(model: &Model, t: f64, x: &ExtendedState, pole_angle: f64, pole_rate: f64) -> Self {
        let s = &x.state;
        let stuck = [model.contact().is_stuck(0), model.contact().is_stuck(1)];
        if model.has_constant_rate() && !model.has_dry_friction() {
            // The report's rig, computed exactly as it always was.
            return Self {
                t,
                state: *s,
                accelerations: model.accelerations(s),
                energies: model.energies(s),
                pole_angle,
                pole_rate,
                angular_momentum: model.axial_angular_momentum(s),
                motor_torque: model.motor_torque(s),
                motor_power: model.motor_power(s),
                motor_work: x.motor_work,
                dissipated_work: x.dissipated_work,
                stuck,
            };
        }
        let motor_torque = model.drive_torque(t, s, pole_rate);
        Self {
            t,
            state: *s,
            accelerations: model.accelerations_at(s, pole_rate),
            energies: model.energies_at(s, pole_rate),
            pole_angle,
            pole_rate,
            angular_momentum: model.angular_momentum(s, pole_rate),
            motor_torque,
            motor_power: motor_torque * pole_rate,
            motor_work: x.motor_work,
            dissipated_work: x.dissipated_work,
            stuck,
        }
    }
}

/// Which quantities a run should conserve, by its drive and friction (PHYSICS §6, §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Conserved {
    /// The Jacobi integral h: constant Ω and no friction.
    pub jacobi: bool,
    /// The energy E: no friction and no power into the pole (Ω = 0, or a free pole without
    /// torque).
    pub energy: bool,
    /// L_z about the pole axis: a free pole without torque (the hinges' friction acts about
    /// horizontal axes and cannot change it).
    pub angular_momentum: bool,
}

impl Conserved {
    /// What `model` conserves.
    pub fn of(model: &Model) -> Self {
        let frictionless = model.damping_matrix().iter().flatten().all(|&d| d == 0.0) && !model.has_dry_friction();
        let torque_free = matches!(model.drive(), PoleDrive::Free { torque: crate::model::TorqueLaw::None, .. });
        Self {
            jacobi: model.has_constant_rate() && frictionless,
            energy: frictionless && (torque_free || (model.has_constant_rate() && model.pole_rate() == 0.0)),
            angular_momentum: torque_free,
        }
    }
}

/// The diagnostics of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Integrator work.
    pub stats: SolverStats,
    /// Samples produced.
    pub samples: u64,
    /// The first sample.
    pub initial: Sample,
    /// The last sample (at `t_end`).
    pub last: Sample,
    /// `max |h(t) − h(0)|` over the samples, J.
    pub max_jacobi_drift: f64,
    /// Largest increase of `h` between consecutive samples, J (≤ round-off when friction acts).
    pub max_jacobi_increase: f64,
    /// Energy-balance residual `max |E(t) − E(0) − W_motor(t) + W_diss(t)|`, J.
    pub energy_balance_residual: f64,
    /// Smallest and largest mechanical energy E over the samples, J.
    pub energy_range: [f64; 2],
    /// Smallest and largest Jacobi integral h over the samples, J.
    pub jacobi_range: [f64; 2],
    /// What this run should conserve.
    pub conserved: Conserved,
    /// `max |E(t) − E(0)|` over the samples, J.
    pub max_energy_drift: f64,
    /// `max |L_z(t) − L_z(0)|` over the samples, kg·m²/s.
    pub max_angular_momentum_drift: f64,
    /// The hinges' contact modes with dry friction: the start and every switch (empty without).
    pub switches: Vec<Switch>,
    /// When the pendulum came to rest for good: both hinges stuck from then to the end, rates
    /// exactly 0 (turning rigidly with the pole), s; `None` if it did not.
    pub at_rest_from: Option<f64>,
}

/// Why a run stopped.
#[derive(Debug, Error)]
pub enum RunError<E> {
    /// The sampling or solver options are invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The integrator could not proceed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The sample consumer failed (an I/O error, say).
    #[error("{0}")]
    Sink(E),
}

/// The integration behind a run: the four-state system with its work integrals for a prescribed
/// drive, the six-state one (with φ and Ω) for a free pole.
enum Integration<'m> {
    /// The solver (bounded by the next corner), φ(t), the profile's corners still ahead (in
    /// order) and the run's end.
    Prescribed(Box<Solver<WithWork, 6>>, AngleIntegral<'m>, Vec<f64>, f64),
    Free(Box<Solver<WithPoleAndWork, 8>>),
    /// With dry friction: the event-driven stick–slip integration (which restarts at the
    /// profile's corners itself).
    PrescribedStickSlip(Box<StickSlip<WithWork, 6>>, AngleIntegral<'m>),
    FreeStickSlip(Box<StickSlip<WithPoleAndWork, 8>>),
}

impl Integration<'_> {
    /// `(state with works, φ, Ω)` at `t` (≥ the previous call's).
    fn advance_to(&mut self, model: &Model, t: f64) -> Result<(ExtendedState, f64, f64), SolveError> {
        match self {
            Integration::Prescribed(solver, angle, corners, t_end) => {
                // Stop exactly at each corner of the profile and restart there: stepping across a
                // jump in Ω̇ would spoil the motor power's integral unseen by the error estimate.
                // The solver's bound is the next corner, so no step ever crosses one.
                while let Some(&corner) = corners.first()
                    && corner <= t
                {
                    let y = solver.advance_to(corner)?;
                    corners.remove(0);
                    solver.restart(corner, y);
                    solver.set_t_bound(corners.first().copied().unwrap_or(*t_end));
                }
                let x = ExtendedState::from_array(&solver.advance_to(t)?);
                Ok((x, angle.at(t), model.prescribed_rate(t).0))
            }
            Integration::Free(solver) => {
                let y = solver.advance_to(t)?;
                let x = ExtendedState::from_array(&[y[0], y[1], y[2], y[3], y[6], y[7]]);
                Ok((x, y[4], y[5]))
            }
            Integration::PrescribedStickSlip(driver, angle) => {
                let x = ExtendedState::from_array(&driver.advance_to(t)?);
                Ok((x, angle.at(t), model.prescribed_rate(t).0))
            }
            Integration::FreeStickSlip(driver) => {
                let y = driver.advance_to(t)?;
                let x = ExtendedState::from_array(&[y[0], y[1], y[2], y[3], y[6], y[7]]);
                Ok((x, y[4], y[5]))
            }
        }
    }

    fn stats(&self) -> SolverStats {
        match self {
            Integration::Prescribed(solver, ..) => solver.stats(),
            Integration::Free(solver) => solver.stats(),
            Integration::PrescribedStickSlip(driver, _) => driver.stats(),
            Integration::FreeStickSlip(driver) => driver.stats(),
        }
    }

    /// The hinges' contact mode now (both slipping without dry friction).
    fn contact(&self) -> Contact {
        match self {
            Integration::PrescribedStickSlip(driver, _) => driver.contact(),
            Integration::FreeStickSlip(driver) => driver.contact(),
            Integration::Prescribed(..) | Integration::Free(_) => Contact::default(),
        }
    }

    fn switches(&self) -> Vec<Switch> {
        match self {
            Integration::PrescribedStickSlip(driver, _) => driver.switches().to_vec(),
            Integration::FreeStickSlip(driver) => driver.switches().to_vec(),
            Integration::Prescribed(..) | Integration::Free(_) => Vec::new(),
        }
    }
}

/// Runs `model` from `start` at t = 0 to `spec.t_end`, handing every sample to `on_sample` as it
/// is produced (so memory does not grow with the run's length).
pub fn simulate<E>(
    model: &Model,
    start: State,
    spec: &RunSpec,
    mut on_sample: impl FnMut(&Sample) -> Result<(), E>,
) -> Result<RunReport, RunError<E>> {
    spec.validate()?;
    let y0 = ExtendedState { state: start, motor_work: 0.0, dissipated_work: 0.0 };
    let omega0 = model.prescribed_rate(0.0).0;
    let dry = model.has_dry_friction();
    let mut run = match model.drive() {
        PoleDrive::Free { .. } => {
            let [a, b, c, d] = start.to_array();
            let y = [a, b, c, d, 0.0, omega0, 0.0, 0.0];
            let system = WithPoleAndWork(model.clone());
            if dry {
                Integration::FreeStickSlip(Box::new(StickSlip::new(system, 0.0, y, spec.t_end, spec.solver, &[])?))
            } else {
                Integration::Free(Box::new(Solver::new(system, 0.0, y, spec.t_end, spec.solver)?))
            }
        }
        drive => {
            let profile = match drive {
                PoleDrive::Profile(p) => Some(p),
                _ => None,
            };
            let mut corners: Vec<f64> = profile.map_or_else(Vec::new, |p| p.corners());
            corners.retain(|&c| c > 0.0 && c < spec.t_end);
            corners.sort_by(f64::total_cmp);
            let angle = AngleIntegral::new(model.pole_rate(), profile);
            let system = WithWork(model.clone());
            if dry {
                let driver = StickSlip::new(system, 0.0, y0.to_array(), spec.t_end, spec.solver, &corners)?;
                Integration::PrescribedStickSlip(Box::new(driver), angle)
            } else {
                let bound = corners.first().copied().unwrap_or(spec.t_end);
                let solver = Solver::new(system, 0.0, y0.to_array(), bound, spec.solver)?;
                Integration::Prescribed(Box::new(solver), angle, corners, spec.t_end)
            }
        }
    };
    // The sample's contact flags come from the integration's current mode.
    let mut in_mode = model.clone();
    in_mode.set_contact(run.contact());
    let y0 = if dry {
        // The start as the integration took it (a stuck hinge's relative rate exactly 0).
        let (x, _, _) = run.advance_to(model, 0.0)?;
        x
    } else {
        y0
    };
    let initial = Sample::at(&in_mode, 0.0, &y0, 0.0, omega0);
    let (mut drift, mut increase, mut residual) = (0.0f64, 0.0f64, 0.0f64);
    let (mut energy_drift, mut momentum_drift) = (0.0f64, 0.0f64);
    let mut energy_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut jacobi_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut previous = initial;
    let count = spec.sample_count();
    for i in 0..count {
        let t = spec.sample_time(i);
        let sample = if i == 0 {
            initial
        } else {
            let (x, angle, rate) = run.advance_to(model, t)?;
            in_mode.set_contact(run.contact());
            Sample::at(&in_mode, t, &x, angle, rate)
        };
        let e = &sample.energies;
        drift = drift.max((e.jacobi - initial.energies.jacobi).abs());
        increase = increase.max(e.jacobi - previous.energies.jacobi);
        residual =
            residual.max((e.energy - initial.energies.energy - sample.motor_work + sample.dissipated_work).abs());
        energy_drift = energy_drift.max((e.energy - initial.energies.energy).abs());
        momentum_drift = momentum_drift.max((sample.angular_momentum - initial.angular_momentum).abs());
        energy_range = [energy_range[0].min(e.energy), energy_range[1].max(e.energy)];
        jacobi_range = [jacobi_range[0].min(e.jacobi), jacobi_range[1].max(e.jacobi)];
        on_sample(&sample).map_err(RunError::Sink)?;
        previous = sample;
    }
    let switches = run.switches();
    let at_rest_from = switches.last().filter(|s| s.contact.all_stuck()).map(|s| s.t);
    Ok(RunReport {
        stats: run.stats(),
        samples: count,
        initial,
        last: previous,
        max_jacobi_drift: drift,
        max_jacobi_increase: increase,
        energy_balance_residual: residual,
        energy_range,
        jacobi_range,
        conserved: Conserved::of(model),
        max_energy_drift: energy_drift,
        max_angular_momentum_drift: momentum_drift,
        switches,
        at_rest_from,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Too many samples is an error at every size, also where the count no longer fits an
    /// integer (it once saturated and wrapped to an empty run).
    #[test]
    fn a_sample_count_beyond_the_limit_is_refused_at_any_size() {
        for t_end in [2e6, 1e17, 1e20, 1e300, f64::MAX] {
            let spec = RunSpec { t_end, ..RunSpec::default() };
            let err = spec.validate().expect_err("too many samples").to_string();
            assert!(err.starts_with("dt_out: would give ") && err.contains("more than 100000000"), "{t_end:e}: {err}");
        }
        assert!(RunSpec { t_end: 999_999.98, ..RunSpec::default() }.validate().is_ok(), "just below the limit");
        let err = RunSpec { t_end: 1e20, ..RunSpec::default() }.validate().unwrap_err().to_string();
        assert!(err.contains("would give 1.0e22 samples"), "{err}");
    }
}
