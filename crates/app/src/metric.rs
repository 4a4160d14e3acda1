//! What a sweep records for each grid point, and how each metric is computed: `rotpend sweep
//! --metric` (`cli.rs` names it, `commands/sweep/` runs it) and the Python package's sweep.

use std::ops::ControlFlow;

use anyhow::{Result, anyhow};
use rotpend_core::analysis::end_state::classify_end_at;
use rotpend_core::analysis::lyapunov::LyapunovOptions;
use rotpend_core::analysis::rig_spectrum::rig_spectrum;
use rotpend_core::analysis::run_measures::{end_of_run, first_flip, max_jacobi_drift};
use rotpend_core::model::{Model, State};
use rotpend_core::ode::Method;
use rotpend_core::ode::ensemble::{LaneSystem, Trajectory, lane_width};
use rotpend_scenario::Scenario;
use serde::{Deserialize, Serialize};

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
        // The metric first: validating the parameters is a noticeable part of a small run's
        // cost, and the other metrics ask for every point.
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
        let mut ends = model.solve_on_lanes(&trajectories, base.spec.solver).into_iter();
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
        let (t_end, options) = (s.spec.t_end, s.spec.solver);
        Ok(match self {
            Metric::FinalState => {
                self.check_applies(s)?;
                let end = end_of_run(&model, s.initial, t_end, options)?;
                // The end is classified against the relative equilibria at the pole's final rate.
                if end.all_stuck { stuck_state(&end.state) } else { final_state(&model, &end.state, end.pole_rate) }
            }
            Metric::FlipTime => first_flip(&model, s.initial, t_end, options)?.map_or(String::new(), |t| t.to_string()),
            Metric::Lyapunov => {
                let opts = LyapunovOptions { t_end, renormalize_every: 0.5_f64.min(t_end), solver: options };
                rig_spectrum(&model, s.initial, &opts, &mut || ControlFlow::Continue(()))?.exponents[0].to_string()
            }
            Metric::JacobiDrift => {
                self.check_applies(s)?;
                max_jacobi_drift(&model, s.initial, t_end, options)?.to_string()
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
