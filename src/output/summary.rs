//! `summary.json`: the resolved scenario, the integrator, the statistics and the diagnostics.

use rotpend_core::analysis::linear_stability::EquilibriumStart;
use rotpend_core::model::{Energies, State};
use rotpend_core::ode::Method;
use rotpend_core::simulate::{RunReport, Sample};
use serde::Serialize;

use crate::scenario::Scenario;
use crate::scenario::file::ScenarioFile;

/// The whole summary.
#[derive(Debug, Serialize)]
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
    /// Present when the run starts at rest on a relative equilibrium.
    pub equilibrium_start: Option<EquilibriumSummary>,
    pub wall_time_secs: f64,
}

#[derive(Debug, Serialize)]
pub struct Program {
    pub name: &'static str,
    pub version: &'static str,
}

#[derive(Debug, Serialize)]
pub struct Integrator {
    pub method: &'static str,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// RK4 step, s.
    pub dt: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct Statistics {
    pub steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub samples: u64,
}

#[derive(Debug, Serialize)]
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

#[derive(Debug, Serialize)]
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

impl Summary {
    pub fn new(
        scenario: &Scenario,
        report: &RunReport,
        equilibrium: Option<&EquilibriumStart>,
        wall_time_secs: f64,
    ) -> Self {
        let solver = &scenario.spec.solver;
        let (rtol, atol, dt) = match solver.method {
            Method::Rk4 { dt } => (None, None, Some(dt)),
            _ => (Some(solver.rtol), Some(solver.atol), None),
        };
        Self {
            program: Program { name: env!("CARGO_PKG_NAME"), version: env!("CARGO_PKG_VERSION") },
            scenario: scenario.to_file(),
            integrator: Integrator { method: solver.method.name(), rtol, atol, dt },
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
            equilibrium_start: equilibrium.map(EquilibriumSummary::new),
            wall_time_secs,
        }
    }
}
