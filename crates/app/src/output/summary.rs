//! `summary.json`: the resolved scenario, the integrator, the statistics and the diagnostics.

use rotpend_core::analysis::equilibria::{nearest, settled_on};
use rotpend_core::analysis::linear_stability::EquilibriumStart;
use rotpend_core::model::{Energies, Model, State};
use rotpend_core::ode::Method;
use rotpend_core::simulate::{RunReport, Sample};
use serde::{Deserialize, Serialize};

use crate::render::video::AnimationInfo;
use crate::scenario::Scenario;
use crate::scenario::file::ScenarioFile;

/// The whole summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    pub program: Program,
    pub scenario: ScenarioFile,
    pub integrator: Integrator,
    pub statistics: Statistics,
    pub initial: SampleSummary,
    pub r#final: SampleSummary,
    /// max |h(t) − h(0)|, J.
    pub max_jacobi_drift: f64,
    /// max |E(t) − E(0) − W_motor(t) + W_diss(t)|, J.
    pub energy_balance_residual: f64,
    /// [min, max] of E over the run, J.
    pub energy_range: [f64; 2],
    /// [min, max] of h over the run, J.
    pub jacobi_range: [f64; 2],
    /// The relative equilibrium the run has come to rest on at t_end, if any.
    pub final_equilibrium: Option<FinalEquilibrium>,
    /// Present when the run starts at rest on a relative equilibrium.
    pub equilibrium_start: Option<EquilibriumSummary>,
    /// The animation written, if any.
    #[serde(default)]
    pub animation: Option<AnimationInfo>,
    pub wall_time_secs: f64,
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
    pub jacobi: f64,
    pub motor_work: f64,
    pub dissipated_work: f64,
}

impl From<&Sample> for SampleSummary {
    fn from(s: &Sample) -> Self {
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
            jacobi,
            motor_work: s.motor_work,
            dissipated_work: s.dissipated_work,
        }
    }
}

/// Largest distance (rad) and rate (rad/s) at which a run still counts as settling onto an
/// equilibrium rather than moving freely.
pub const SETTLING_DISTANCE: f64 = 0.05;
pub const SETTLING_RATE: f64 = 0.05;

/// The equilibrium a run ends on or near.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FinalEquilibrium {
    /// `true`: at rest on it (rates < 1e-4 rad/s, within 1e-4 rad); `false`: still settling
    /// onto it (within 0.05 rad and 0.05 rad/s).
    pub at_rest: bool,
    /// Distance of the final angles from it, rad.
    pub distance: f64,
    /// Largest final rate, rad/s.
    pub max_rate: f64,
    /// θ₁*, rad, in (−π, π].
    pub theta1: f64,
    /// θ₂*, rad, in (−π, π].
    pub theta2: f64,
    /// `stable`, `saddle`, `maximum` or `degenerate`.
    pub kind: String,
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

fn final_equilibrium(model: &Model, s: &State) -> Option<FinalEquilibrium> {
    let max_rate = s.theta1_dot.abs().max(s.theta2_dot.abs());
    let (eq, turns, distance) = nearest(model, s)?;
    (distance <= SETTLING_DISTANCE && max_rate <= SETTLING_RATE).then(|| FinalEquilibrium {
        at_rest: settled_on(model, s).is_some(),
        distance,
        max_rate,
        theta1: eq.theta1,
        theta2: eq.theta2,
        kind: eq.kind.name().into(),
        turns,
    })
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
        Self {
            program: Program { name: env!("CARGO_PKG_NAME").into(), version: env!("CARGO_PKG_VERSION").into() },
            scenario: scenario.to_file(),
            integrator: Integrator { method: solver.method.name().into(), rtol, atol, dt },
            statistics: Statistics {
                steps: report.stats.steps,
                rejected_steps: report.stats.rejected,
                rhs_evaluations: report.stats.rhs_evals,
                samples: report.samples,
            },
            initial: (&report.initial).into(),
            r#final: (&report.last).into(),
            max_jacobi_drift: report.max_jacobi_drift,
            energy_balance_residual: report.energy_balance_residual,
            energy_range: report.energy_range,
            jacobi_range: report.jacobi_range,
            final_equilibrium: final_equilibrium(model, &report.last.state),
            equilibrium_start: equilibrium.map(EquilibriumSummary::new),
            animation,
            wall_time_secs,
        }
    }
}
