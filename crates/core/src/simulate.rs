//! One run of the model: integrate, sample on a uniform grid by dense output, and keep the
//! diagnostics (Jacobi drift, energy balance) that tell whether the run can be trusted.

use thiserror::Error;

use crate::model::{Model, PoleDrive, State, Switch};
use crate::ode::{SolveError, SolverOptions, SolverStats};

pub use self::integration::{Integration, Start};
pub use self::sample::Sample;

mod integration;
mod pole_angle;
mod sample;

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

/// Which quantities a run should conserve, by its drive and friction (docs/physics.md §6, §10).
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

/// Runs `model` from `start` at t = 0 to `spec.t_end`, handing every sample to `on_sample` as it
/// is produced (so memory does not grow with the run's length).
pub fn simulate<E>(
    model: &Model,
    start: State,
    spec: &RunSpec,
    mut on_sample: impl FnMut(&Sample) -> Result<(), E>,
) -> Result<RunReport, RunError<E>> {
    spec.validate()?;
    let mut run = Integration::new(model, &Start::at_zero(model, start), spec.t_end, spec.solver)?;
    let mut diagnostics = Diagnostics::new(run.sample_at(0.0)?);
    let count = spec.sample_count();
    for i in 0..count {
        let sample = if i == 0 { diagnostics.initial } else { run.sample_at(spec.sample_time(i))? };
        diagnostics.add(&sample);
        on_sample(&sample).map_err(RunError::Sink)?;
    }
    Ok(diagnostics.report(&run, model, count))
}

/// What a run keeps of its samples to tell whether it can be trusted.
struct Diagnostics {
    initial: Sample,
    previous: Sample,
    drift: f64,
    increase: f64,
    residual: f64,
    energy_drift: f64,
    momentum_drift: f64,
    energy_range: [f64; 2],
    jacobi_range: [f64; 2],
}

impl Diagnostics {
    fn new(initial: Sample) -> Self {
        Self {
            initial,
            previous: initial,
            drift: 0.0,
            increase: 0.0,
            residual: 0.0,
            energy_drift: 0.0,
            momentum_drift: 0.0,
            energy_range: [f64::INFINITY, f64::NEG_INFINITY],
            jacobi_range: [f64::INFINITY, f64::NEG_INFINITY],
        }
    }

    fn add(&mut self, sample: &Sample) {
        let (e, e0) = (&sample.energies, &self.initial.energies);
        self.drift = self.drift.max((e.jacobi - e0.jacobi).abs());
        self.increase = self.increase.max(e.jacobi - self.previous.energies.jacobi);
        self.residual = self.residual.max((e.energy - e0.energy - sample.motor_work + sample.dissipated_work).abs());
        self.energy_drift = self.energy_drift.max((e.energy - e0.energy).abs());
        self.momentum_drift = self.momentum_drift.max((sample.angular_momentum - self.initial.angular_momentum).abs());
        self.energy_range = [self.energy_range[0].min(e.energy), self.energy_range[1].max(e.energy)];
        self.jacobi_range = [self.jacobi_range[0].min(e.jacobi), self.jacobi_range[1].max(e.jacobi)];
        self.previous = *sample;
    }

    fn report(self, run: &Integration, model: &Model, samples: u64) -> RunReport {
        let switches = run.switches().to_vec();
        let at_rest_from = switches.last().filter(|s| s.contact.all_stuck()).map(|s| s.t);
        RunReport {
            stats: run.stats(),
            samples,
            initial: self.initial,
            last: self.previous,
            max_jacobi_drift: self.drift,
            max_jacobi_increase: self.increase,
            energy_balance_residual: self.residual,
            energy_range: self.energy_range,
            jacobi_range: self.jacobi_range,
            conserved: Conserved::of(model),
            max_energy_drift: self.energy_drift,
            max_angular_momentum_drift: self.momentum_drift,
            switches,
            at_rest_from,
        }
    }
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
