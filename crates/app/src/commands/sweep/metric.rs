//! What a sweep records for each grid point, and how each metric is computed.

use std::ops::ControlFlow;

use anyhow::{Result, anyhow};
use rotpend_core::analysis::end_state::classify_end_at;
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::{Model, State, StickSlip, WithPole};
use rotpend_core::ode::ensemble::{LaneSystem, Trajectory, lane_width, solve_ensemble};
use rotpend_core::ode::events::{EventFn, first_crossing};
use rotpend_core::ode::{Method, OdeSystem, SolveError, Solver};
use rotpend_scenario::Scenario;
use serde::{Deserialize, Serialize};

/// Time tolerance of a located flip, s.
const FLIP_TIME_TOLERANCE: f64 = 1e-10;

/// A sweep's metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// Which equilibrium the run ends on (basins of attraction; mirror images and 2π windings
    /// told apart), or "moving".
    FinalState,
    /// First time a link passes over the top, s (empty if never).
    FlipTime,
    /// Largest Lyapunov exponent over the run, 1/s.
    Lyapunov,
    /// max |h − h(0)| over the run's steps, J.
    JacobiDrift,
}

/// Grid points integrated together on SIMD lanes (a lane that finishes takes the next point of
/// the batch); rayon spreads the batches over the threads. The values do not depend on it.
const LANE_BATCH: usize = 256;

impl Metric {
    /// The name on the command line and in `sweep.json`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::FinalState => "final-state",
            Metric::FlipTime => "flip-time",
            Metric::Lyapunov => "lyapunov",
            Metric::JacobiDrift => "jacobi-drift",
        }
    }

    /// The CSV columns it writes.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            Metric::FinalState => &[
                "final_theta1",
                "final_theta2",
                "final_theta1_dot",
                "final_theta2_dot",
                "eq_theta1",
                "eq_theta2",
                "kind",
                "turns1",
                "turns2",
                "motion",
                "outcome",
            ],
            Metric::FlipTime => &["flip_time"],
            Metric::Lyapunov => &["lambda_max"],
            Metric::JacobiDrift => &["jacobi_drift"],
        }
    }

    /// The column the heat map shows (the last).
    pub fn value_column(self) -> &'static str {
        self.columns().last().copied().unwrap_or("value")
    }

    /// The unit of [`Metric::value_column`], for the heat map; `None` for the categories.
    pub fn value_unit(self) -> Option<&'static str> {
        match self {
            Metric::FinalState => None,
            Metric::FlipTime => Some("s"),
            Metric::Lyapunov => Some("1/s"),
            Metric::JacobiDrift => Some("J"),
        }
    }

    /// What a grid point without a value means, for the heat map's grey swatch.
    pub fn missing_label(self) -> &'static str {
        match self {
            Metric::FlipTime => "no flip within t_end",
            Metric::FinalState | Metric::Lyapunov | Metric::JacobiDrift => "no value",
        }
    }

    /// Whether the heat map shows categories (labels) rather than numbers.
    pub fn is_categorical(self) -> bool {
        self == Metric::FinalState
    }

    /// Whether this metric means something for the scenario's drive: the Jacobi integral only
    /// exists for a constant Ω.
    pub fn check_applies(self, s: &Scenario) -> Result<()> {
        let dry = s.params.dry_friction != rotpend_core::model::DryFriction::default();
        if dry && self != Metric::FinalState {
            return Err(anyhow!(
                "--metric {}: not available with dry friction (model.dry_friction), whose stick–slip makes the flow non-smooth; use final-state, whose outcome says where the pendulum stuck",
                self.name()
            ));
        }
        if self == Metric::JacobiDrift && !matches!(s.params.drive, rotpend_core::model::PoleDrive::Constant) {
            return Err(anyhow!(
                "--metric jacobi-drift: the Jacobi integral is only conserved with a constant pole rate; this scenario's pole is {} (use final-state, flip-time or lyapunov)",
                s.params.drive.kind()
            ));
        }
        Ok(())
    }

    /// The model a grid point's run can be integrated with on SIMD lanes
    /// ([`rotpend_core::ode::ensemble`]) by [`Metric::evaluate_batch`]: final-state runs of the
    /// four-state model with a constant drive and no dry friction. The lanes give every run's end
    /// state bit for bit, so the columns are [`Metric::evaluate`]'s.
    pub fn lanes_model(self, s: &Scenario) -> Option<Model> {
        // The metric first: validating the parameters is a tenth of a small run's cost, and
        // the other metrics ask for every point.
        if self != Metric::FinalState {
            return None;
        }
        let model = s.params.validate().ok()?;
        (!model.has_free_pole() && model.has_lanes()).then_some(model)
    }

    /// The final-state columns of a run of `model` (one of [`Metric::lanes_model`]'s) ending in `y`
    /// at `t_end`.
    fn final_state_columns(model: &Model, y: &[f64; 4], t_end: f64) -> String {
        final_state(model, &State::from_array(y), model.prescribed_rate(t_end).0)
    }

    /// A one-line note (a sentence, without the "note: ") for a sweep over `base` along `axes`
    /// whose points would run on SIMD lanes but for the integrator it names (the report's
    /// presets name `dop853`): what `auto`, set as `how` says (`` `--set
    /// simulate.integrator=auto` `` on the command line), would do. `None` where the lanes run
    /// already, where `auto` would not run them either (a tolerance above 1e-6: not Vern9), or
    /// where the points leave the lanes anyway (an axis over the model or the solver).
    pub fn lanes_hint(self, base: &Scenario, axes: &[String], how: &str) -> Option<String> {
        self.lanes_model(base)?;
        let solver = base.spec.solver;
        let runs = solver.method.resolve(solver.rtol);
        let starts_only = axes.iter().all(|key| key.starts_with("initial.") || key == "simulate.t_end");
        (runs != Method::Vern9 && Method::Auto.resolve(solver.rtol) == Method::Vern9 && starts_only).then(|| {
            format!(
                "{} integrates with {}, point by point; with {how} this sweep would run on SIMD lanes \
                 ({} at a time, Vern9 at rtol {:e}: several times faster, Vern9's results instead of {}'s)",
                base.name,
                runs.name(),
                lane_width(),
                solver.rtol,
                runs.name()
            )
        })
    }

    /// How many grid points of a sweep over `base` to hand [`Metric::evaluate_batch`] at once:
    /// 256 where they run on SIMD lanes, one otherwise.
    pub fn batch_size(self, base: &Scenario) -> usize {
        if self.lanes_model(base).is_some() { LANE_BATCH } else { 1 }
    }

    /// The columns of every scenario of `batch` (grid points of one sweep over `base`), each
    /// exactly as [`Metric::evaluate`] gives it: where the metric and `base` allow
    /// ([`Metric::lanes_model`]), the points that run `base`'s model with its solver options are
    /// integrated together on SIMD lanes, the others one by one.
    pub fn evaluate_batch(self, base: &Scenario, batch: &[Scenario]) -> Vec<Result<String>> {
        let Some(model) = self.lanes_model(base) else {
            return batch.iter().map(|s| self.evaluate(s)).collect();
        };
        let on_lanes = |s: &Scenario| s.params == base.params && s.spec.solver == base.spec.solver;
        let trajectories: Vec<Trajectory<4>> = batch
            .iter()
            .filter(|s| on_lanes(s))
            .map(|s| Trajectory { t0: 0.0, y0: s.initial.to_array(), t_end: s.spec.t_end })
            .collect();
        let mut ends = solve_ensemble(&model, &trajectories, base.spec.solver).into_iter();
        batch
            .iter()
            .map(|s| match on_lanes(s).then(|| ends.next()).flatten() {
                Some(end) => end.map(|y| Self::final_state_columns(&model, &y, s.spec.t_end)).map_err(|e| anyhow!(e)),
                None => self.evaluate(s),
            })
            .collect()
    }

    /// Runs the scenario and formats its columns (comma-separated, empty where there is none).
    pub fn evaluate(self, s: &Scenario) -> Result<String> {
        let model = s.params.validate().map_err(|e| anyhow!("model.{e}"))?;
        let t_end = s.spec.t_end;
        let free = model.has_free_pole();
        Ok(match self {
            Metric::FinalState if model.has_dry_friction() => {
                self.check_applies(s)?;
                let (end, omega, stuck) = if free {
                    let system = WithPole(model.clone());
                    let y0 = system.initial(&s.initial);
                    let mut run = StickSlip::new(system, 0.0, y0, t_end, s.spec.solver, &[])?;
                    let y = run.advance_to(t_end)?;
                    (WithPole::state(&y), y[5], run.contact().all_stuck())
                } else {
                    let corners = match model.drive() {
                        rotpend_core::model::PoleDrive::Profile(p) => p.corners(),
                        _ => Vec::new(),
                    };
                    let mut run =
                        StickSlip::new(model.clone(), 0.0, s.initial.to_array(), t_end, s.spec.solver, &corners)?;
                    let y = run.advance_to(t_end)?;
                    (State::from_array(&y), model.prescribed_rate(t_end).0, run.contact().all_stuck())
                };
                if stuck { stuck_state(&end) } else { final_state(&model, &end, omega) }
            }
            Metric::FinalState => {
                let (end, omega) = if free {
                    let system = WithPole(model.clone());
                    let y0 = system.initial(&s.initial);
                    let y = Solver::new(system, 0.0, y0, t_end, s.spec.solver)?.advance_to(t_end)?;
                    (WithPole::state(&y), y[5])
                } else {
                    let y = Solver::new(&model, 0.0, s.initial.to_array(), t_end, s.spec.solver)?.advance_to(t_end)?;
                    (State::from_array(&y), model.prescribed_rate(t_end).0)
                };
                // The end is classified against the relative equilibria at the pole's final rate.
                final_state(&model, &end, omega)
            }
            Metric::FlipTime => {
                let found = if free {
                    let system = WithPole(model.clone());
                    let y0 = system.initial(&s.initial);
                    flip_time(system, y0, s)?
                } else {
                    flip_time(&model, s.initial.to_array(), s)?
                };
                found.map_or(String::new(), |t| t.to_string())
            }
            Metric::Lyapunov => {
                let opts = LyapunovOptions { t_end, renormalize_every: 0.5_f64.min(t_end), solver: s.spec.solver };
                let largest = if free {
                    let system = WithPole(model.clone());
                    let y0 = system.initial(&s.initial);
                    spectrum::<_, 6, 42>(system, y0, &opts, |_| ControlFlow::Continue(()), |_, _| {})?.exponents[0]
                } else {
                    spectrum::<_, 4, 20>(&model, s.initial.to_array(), &opts, |_| ControlFlow::Continue(()), |_, _| {})?
                        .exponents[0]
                };
                largest.to_string()
            }
            Metric::JacobiDrift => {
                self.check_applies(s)?;
                let h0 = model.energies(&s.initial).jacobi;
                let mut solver = Solver::new(&model, 0.0, s.initial.to_array(), t_end, s.spec.solver)?;
                let mut drift: f64 = 0.0;
                while solver.t() < t_end {
                    solver.step()?;
                    drift = drift.max((model.energies(&State::from_array(solver.y())).jacobi - h0).abs());
                }
                drift.to_string()
            }
        })
    }
}

/// The final-state columns of a pendulum stuck at rest by dry friction: not on an equilibrium of
/// U, so no equilibrium columns; kind and motion `stuck`, outcome `stuck(θ1;θ2)`.
fn stuck_state(f: &State) -> String {
    format!(
        "{},{},{},{},,,stuck,,,stuck,stuck({:+.6};{:+.6})",
        f.theta1, f.theta2, f.theta1_dot, f.theta2_dot, f.theta1, f.theta2
    )
}

/// The final-state columns: the state, then the equilibrium it is at rest on or settling onto
/// (the core's end-state classifier), or empty columns and `moving`.
fn final_state(model: &Model, f: &State, final_rate: f64) -> String {
    let end = classify_end_at(model, f, final_rate);
    let state = format!("{},{},{},{}", f.theta1, f.theta2, f.theta1_dot, f.theta2_dot);
    match end.near {
        Some(near) => {
            let eq = near.equilibrium;
            let [n1, n2] = near.turns;
            let kind = eq.kind.name();
            format!(
                "{state},{},{},{kind},{n1},{n2},{},{kind}({:+.6};{:+.6})[{n1};{n2}]",
                eq.theta1,
                eq.theta2,
                end.motion.name(),
                eq.theta1,
                eq.theta2
            )
        }
        None => format!("{state},,,,,,{},moving", end.motion.name()),
    }
}

/// First time a link passes over the top (θᵢ crosses an odd multiple of π, where cos(θᵢ/2)
/// changes sign), located by the core's event locator; `None` if neither does before `t_end`.
fn flip_time<S: OdeSystem<N>, const N: usize>(
    system: S,
    y0: [f64; N],
    s: &Scenario,
) -> Result<Option<f64>, SolveError> {
    let mut solver = Solver::new(system, 0.0, y0, s.spec.t_end, s.spec.solver)?;
    let over_the_top: [EventFn<N>; 2] = [&|y| (y[0] / 2.0).cos(), &|y| (y[1] / 2.0).cos()];
    Ok(first_crossing(&mut solver, &over_the_top, FLIP_TIME_TOLERANCE)?.map(|c| c.t))
}
