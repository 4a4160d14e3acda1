//! `summary.json`: the resolved scenario, the integrator, the statistics and the diagnostics.

use rotpend_core::analysis::end_state::{Motion, classify_end_at};
use rotpend_core::analysis::equilibria::EquilibriumKind;
use rotpend_core::analysis::linear_stability::EquilibriumStart;
use rotpend_core::model::{Energies, Model, State};
use rotpend_core::ode::Method;
use rotpend_core::simulate::{RunReport, Sample};
use serde::{Deserialize, Serialize};

use rotpend_render::video::AnimationInfo;
use rotpend_scenario::Scenario;
use rotpend_scenario::file::ScenarioFile;

/// The whole summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    pub program: Program,
    pub scenario: ScenarioFile,
    pub integrator: Integrator,
    pub statistics: Statistics,
    pub initial: SampleSummary,
    pub r#final: SampleSummary,
    /// How the pole turns: `constant`, `ramp`, `harmonic`, `expression` or `free`.
    #[serde(default)]
    pub drive: String,
    /// Which of h, E and L_z this run should conserve, and how far each drifted.
    #[serde(default)]
    pub conserved: Option<ConservedSummary>,
    /// max |h(t) − h(0)|, J; null when Ω varies (h is then not defined).
    pub max_jacobi_drift: Option<f64>,
    /// max |E(t) − E(0) − W_motor(t) + W_diss(t)|, J.
    pub energy_balance_residual: f64,
    /// [min, max] of E over the run, J.
    pub energy_range: [f64; 2],
    /// [min, max] of h over the run, J; null when Ω varies.
    pub jacobi_range: Option<[f64; 2]>,
    /// The relative equilibrium the run is at rest on or settling onto at t_end, if any
    /// (`None`: still moving).
    pub final_equilibrium: Option<FinalEquilibrium>,
    /// Present when the run starts at rest on a relative equilibrium.
    pub equilibrium_start: Option<EquilibriumSummary>,
    /// With dry friction: when each hinge stuck, and when the pendulum came to rest for good.
    #[serde(default)]
    pub dry_friction: Option<DryFrictionSummary>,
    /// The animation written, if any.
    #[serde(default)]
    pub animation: Option<AnimationInfo>,
    /// Warnings about the run's accuracy (empty when there are none): a run that ended but whose
    /// numbers should not be trusted at the tolerance it used.
    #[serde(default)]
    pub warnings: Vec<String>,
    pub wall_time_secs: f64,
}

/// Most stuck intervals listed per hinge in `summary.json` (the CSV has every row's flags).
pub const MAX_INTERVALS: usize = 1000;

/// Stick–slip in a run with dry friction (docs/physics.md §11).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DryFrictionSummary {
    /// Changes of contact mode after the start.
    pub switches: usize,
    /// `[from, to]` intervals (s) in which each hinge stuck, hinge 1 then hinge 2 (the first
    /// [`MAX_INTERVALS`] of each).
    pub stuck_intervals: [Vec<[f64; 2]>; 2],
    /// When both hinges stuck for good, rates exactly 0 (turning rigidly with the pole), s.
    pub at_rest_from: Option<f64>,
    /// Where it came to rest, rad: stuck at (θ1, θ2), in general not an equilibrium of U.
    pub stuck_at: Option<[f64; 2]>,
}

impl DryFrictionSummary {
    fn of(report: &RunReport) -> Self {
        let mut intervals: [Vec<[f64; 2]>; 2] = [Vec::new(), Vec::new()];
        let t_end = report.last.t;
        for k in 0..2 {
            let mut from: Option<f64> = None;
            for sw in &report.switches {
                match (from, sw.contact.is_stuck(k)) {
                    (None, true) => from = Some(sw.t),
                    (Some(f), false) => {
                        intervals[k].push([f, sw.t]);
                        from = None;
                    }
                    _ => {}
                }
            }
            if let Some(f) = from {
                intervals[k].push([f, t_end]);
            }
            intervals[k].truncate(MAX_INTERVALS);
        }
        let stuck_at = report.at_rest_from.map(|_| [report.last.state.theta1, report.last.state.theta2]);
        Self {
            switches: report.switches.len().saturating_sub(1),
            stuck_intervals: intervals,
            at_rest_from: report.at_rest_from,
            stuck_at,
        }
    }
}

/// Whether a quantity should stay constant in this run (by its drive and friction), and how far
/// it moved over the samples.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct Quantity {
    pub applies: bool,
    /// max |q(t) − q(0)| over the samples (J, or kg·m²/s for L_z).
    pub max_drift: f64,
}

/// The conserved quantities of docs/physics.md §6 and §10: the Jacobi integral h (constant Ω, no
/// friction), the energy E (no friction, no power into the pole) and L_z (a free pole without
/// torque).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct ConservedSummary {
    pub jacobi: Option<Quantity>,
    pub energy: Quantity,
    pub angular_momentum: Quantity,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Program {
    pub name: String,
    pub version: String,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Integrator {
    pub method: String,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// RK4 step, s.
    pub dt: Option<f64>,
}

impl Integrator {
    /// `rtol 1e-10, atol 1e-10` or `step 0.001 s`: the settings that apply, for people.
    pub fn settings(&self) -> String {
        let mut parts = Vec::new();
        if let Some(r) = self.rtol {
            parts.push(format!("rtol {r:e}"));
        }
        if let Some(a) = self.atol {
            parts.push(format!("atol {a:e}"));
        }
        if let Some(dt) = self.dt {
            parts.push(format!("step {dt} s"));
        }
        parts.join(", ")
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Statistics {
    pub steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub samples: u64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SampleSummary {
    /// s.
    pub t: f64,
    pub theta1: f64,
    pub theta2: f64,
    pub theta1_dot: f64,
    pub theta2_dot: f64,
    pub kinetic: f64,
    pub potential: f64,
    pub energy: f64,
    /// J; null when Ω varies.
    pub jacobi: Option<f64>,
    pub motor_work: f64,
    pub dissipated_work: f64,
    /// φ, rad.
    #[serde(default)]
    pub pole_angle: f64,
    /// Ω, rad/s.
    #[serde(default)]
    pub pole_rate: f64,
    /// L_z, kg·m²/s.
    #[serde(default)]
    pub angular_momentum: f64,
    /// The drive's torque on the pole, N·m.
    #[serde(default)]
    pub motor_torque: f64,
    /// Whether each hinge sticks (dry friction).
    #[serde(default)]
    pub stuck: [bool; 2],
}

impl SampleSummary {
    /// The summary of a sample; `constant_rate` says whether h is defined.
    pub fn of(s: &Sample, constant_rate: bool) -> Self {
        let State { theta1, theta2, theta1_dot, theta2_dot } = s.state;
        let Energies { kinetic, potential, energy, jacobi, .. } = s.energies;
        Self {
            t: s.t,
            theta1,
            theta2,
            theta1_dot,
            theta2_dot,
            kinetic,
            potential,
            energy,
            jacobi: constant_rate.then_some(jacobi),
            motor_work: s.motor_work,
            dissipated_work: s.dissipated_work,
            pole_angle: s.pole_angle,
            pole_rate: s.pole_rate,
            angular_momentum: s.angular_momentum,
            motor_torque: s.motor_torque,
            stuck: s.stuck,
        }
    }
}

/// The equilibrium a run ends on or near.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FinalEquilibrium {
    /// `at-rest` on it or `settling` onto it, by the core's end-state classifier
    /// (`rotpend_core::analysis::end_state`, whose thresholds are named and documented there).
    pub motion: Motion,
    /// Distance of the final angles from it, rad.
    pub distance: f64,
    /// Largest final rate, rad/s.
    pub max_rate: f64,
    /// θ₁*, rad, in (−π, π].
    pub theta1: f64,
    /// θ₂*, rad, in (−π, π].
    pub theta2: f64,
    /// `stable`, `saddle`, `maximum` or `degenerate`.
    pub kind: EquilibriumKind,
    /// Whole turns between the final angles and (θ₁*, θ₂*).
    pub turns: [i64; 2],
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EquilibriumSummary {
    pub unstable: bool,
    /// Fastest growth rate, 1/s.
    pub growth_rate: f64,
    /// 1 / growth_rate, s; null when stable.
    pub e_folding_time: Option<f64>,
    /// Eigenvalues of the damped linearization, [re, im] in 1/s.
    pub eigenvalues: Vec<[f64; 2]>,
    pub note: String,
}

impl EquilibriumSummary {
    pub fn new(start: &EquilibriumStart) -> Self {
        let note = match start.e_folding_time() {
            Some(tau) => format!(
                "the run starts at rest on an unstable equilibrium: when and which way it leaves is set by round-off (fastest e-folding time {tau:.4} s)"
            ),
            None => "the run starts at rest on a stable equilibrium and stays there".to_string(),
        };
        Self {
            unstable: start.is_unstable(),
            growth_rate: start.growth_rate,
            e_folding_time: start.e_folding_time(),
            eigenvalues: start.eigenvalues.iter().map(|e| [e.re, e.im]).collect(),
            note,
        }
    }
}

impl FinalEquilibrium {
    /// Whether the run is at rest on it (rather than settling onto it).
    pub fn at_rest(&self) -> bool {
        self.motion == Motion::AtRest
    }
}

/// The relative equilibrium at the end; with a varying Ω, those of the pole's final rate.
fn final_equilibrium(model: &Model, s: &State, final_rate: f64) -> Option<FinalEquilibrium> {
    let end = classify_end_at(model, s, final_rate);
    let near = end.near?;
    Some(FinalEquilibrium {
        motion: end.motion,
        distance: near.distance,
        max_rate: end.max_rate,
        theta1: near.equilibrium.theta1,
        theta2: near.equilibrium.theta2,
        kind: near.equilibrium.kind,
        turns: near.turns,
    })
}

/// How many times the tolerance (relative to the run's energy scale) the energy balance may
/// miss before a run is warned about. The report's presets stay below 25× at 1e-10; errors grow
/// with the number of steps, so a much longer run may need a tighter tolerance.
pub const RESIDUAL_WARN_FACTOR: f64 = 100.0;
/// For the fixed-step RK4, which has no tolerance: the largest relative residual without a warning.
pub const RK4_RESIDUAL_WARN: f64 = 1e-6;

/// The run's energy scale, J: the largest |E|, |h| (when defined) or work that occurred.
fn energy_scale(report: &RunReport, constant_rate: bool) -> f64 {
    let [e0, e1] = report.energy_range;
    let [h0, h1] = if constant_rate { report.jacobi_range } else { [0.0, 0.0] };
    [e0, e1, h0, h1, report.last.motor_work, report.last.dissipated_work]
        .iter()
        .fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()))
}

/// A warning when the energy balance E − E(0) = W_motor − W_diss closes much worse than the
/// tolerance promises, naming the setting to tighten.
pub fn accuracy_warning(scenario: &Scenario, report: &RunReport) -> Option<String> {
    let scale = energy_scale(report, matches!(scenario.params.drive, rotpend_core::model::PoleDrive::Constant));
    let relative = report.energy_balance_residual / scale;
    let residual = format!(
        "the energy balance closes only to {:.1e} J, {relative:.1e} of the run's energy scale ({scale:.2e} J)",
        report.energy_balance_residual
    );
    let solver = &scenario.spec.solver;
    match solver.method {
        Method::Rk4 { dt } => (relative > RK4_RESIDUAL_WARN).then(|| {
            format!("{residual}: the RK4 step is too coarse; make simulate.dt smaller than {dt} s (--dt)")
        }),
        _ if solver.rtol <= rotpend_core::ode::MIN_RTOL => (relative > RESIDUAL_WARN_FACTOR * solver.rtol).then(|| {
            format!(
                "{residual}, {:.0}× the tolerance, which cannot be tightened further (simulate.rtol = {:e}, the floor is {:e}): round-off sets this residual",
                relative / solver.rtol,
                solver.rtol,
                rotpend_core::ode::MIN_RTOL
            )
        }),
        _ => (relative > RESIDUAL_WARN_FACTOR * solver.rtol).then(|| {
            format!(
                "{residual}, {:.0}× the tolerance: tighten simulate.rtol and simulate.atol (now {:e} and {:e}; e.g. --rtol {:e} --atol {:e})",
                relative / solver.rtol,
                solver.rtol,
                solver.atol,
                (solver.rtol * 1e-2).max(rotpend_core::ode::MIN_RTOL),
                solver.atol * 1e-2
            )
        }),
    }
}

impl Summary {
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        report: &RunReport,
        equilibrium: Option<&EquilibriumStart>,
        animation: Option<AnimationInfo>,
        wall_time_secs: f64,
    ) -> Self {
        let solver = &scenario.spec.solver;
        let (rtol, atol, dt) = match solver.method {
            Method::Rk4 { dt } => (None, None, Some(dt)),
            _ => (Some(solver.rtol), Some(solver.atol), None),
        };
        let constant = model.has_constant_rate();
        Self {
            program: Program { name: env!("CARGO_PKG_NAME").into(), version: env!("CARGO_PKG_VERSION").into() },
            scenario: scenario.to_file(),
            integrator: Integrator {
                // `auto` says which method it ran.
                method: match solver.method {
                    Method::Auto => format!("auto ({})", solver.method.resolve(solver.rtol).name()),
                    m => m.name().into(),
                },
                rtol,
                atol,
                dt,
            },
            statistics: Statistics {
                steps: report.stats.steps,
                rejected_steps: report.stats.rejected,
                rhs_evaluations: report.stats.rhs_evals,
                samples: report.samples,
            },
            initial: SampleSummary::of(&report.initial, constant),
            r#final: SampleSummary::of(&report.last, constant),
            drive: model.drive().kind().to_string(),
            conserved: Some(ConservedSummary {
                jacobi: constant
                    .then_some(Quantity { applies: report.conserved.jacobi, max_drift: report.max_jacobi_drift }),
                energy: Quantity { applies: report.conserved.energy, max_drift: report.max_energy_drift },
                angular_momentum: Quantity {
                    applies: report.conserved.angular_momentum,
                    max_drift: report.max_angular_momentum_drift,
                },
            }),
            max_jacobi_drift: constant.then_some(report.max_jacobi_drift),
            energy_balance_residual: report.energy_balance_residual,
            energy_range: report.energy_range,
            jacobi_range: constant.then_some(report.jacobi_range),
            // Stuck at rest by dry friction is not an equilibrium of U (`dry_friction.stuck_at`).
            final_equilibrium: if report.at_rest_from.is_some() {
                None
            } else {
                final_equilibrium(model, &report.last.state, report.last.pole_rate)
            },
            equilibrium_start: equilibrium.map(EquilibriumSummary::new),
            dry_friction: model.has_dry_friction().then(|| DryFrictionSummary::of(report)),
            animation,
            warnings: accuracy_warning(scenario, report).into_iter().collect(),
            wall_time_secs,
        }
    }
}
