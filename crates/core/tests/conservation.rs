//! What is conserved and where the energy goes (docs/physics.md §6), over the report's scenarios.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{report_model, report_start};
use rotpend_core::ode::{Method, SolverOptions};
use rotpend_core::simulate::{RunSpec, simulate};
use std::f64::consts::PI;

/// Jacobi integral drift allowed over 20 s at rtol = atol = 1e-12, relative to |h(0)|.
const JACOBI_RELATIVE_DRIFT: f64 = 1e-9;
/// Energy-balance residual allowed at rtol = atol = 1e-12, J.
const ENERGY_BALANCE: f64 = 1e-8;
/// Round-off allowance for "h never increases" between samples, J.
const JACOBI_ROUND_OFF: f64 = 1e-9;

fn tight_spec() -> RunSpec {
    RunSpec {
        t_end: 20.0,
        dt_out: 0.01,
        solver: SolverOptions { method: Method::Dop853, rtol: 1e-12, atol: 1e-12, ..Default::default() },
    }
}

#[test]
fn jacobi_integral_is_conserved_without_friction_while_energy_is_not() {
    for pole_rate in [0.0, PI, 2.0 * PI] {
        let model = report_model(pole_rate, 0.0);
        let mut energy = (f64::INFINITY, f64::NEG_INFINITY);
        let report = simulate(&model, report_start(), &tight_spec(), |s| {
            energy = (energy.0.min(s.energies.energy), energy.1.max(s.energies.energy));
            Ok::<_, ()>(())
        })
        .unwrap();
        let h0 = report.initial.energies.jacobi.abs();
        assert!(
            report.max_jacobi_drift < JACOBI_RELATIVE_DRIFT * h0,
            "Ω = {pole_rate}: drift {}",
            report.max_jacobi_drift
        );
        assert!(
            report.energy_balance_residual < ENERGY_BALANCE,
            "Ω = {pole_rate}: residual {}",
            report.energy_balance_residual
        );
        let spread = energy.1 - energy.0;
        if pole_rate == 0.0 {
            assert!(spread < JACOBI_RELATIVE_DRIFT * h0, "at Ω = 0, E = h is conserved");
        } else {
            assert!(spread > 1.0, "Ω = {pole_rate}: E should vary by joules (the motor works), varied {spread}");
        }
    }
}

#[test]
fn with_friction_the_jacobi_integral_never_increases() {
    for pole_rate in [0.0, PI, 2.0 * PI] {
        let model = report_model(pole_rate, 2.0);
        let report = simulate(&model, report_start(), &tight_spec(), |_| Ok::<_, ()>(())).unwrap();
        assert!(
            report.max_jacobi_increase < JACOBI_ROUND_OFF,
            "Ω = {pole_rate}: h rose by {}",
            report.max_jacobi_increase
        );
        assert!(report.last.energies.jacobi < report.initial.energies.jacobi - 1.0, "friction removes energy");
        assert!(
            report.energy_balance_residual < ENERGY_BALANCE,
            "Ω = {pole_rate}: residual {}",
            report.energy_balance_residual
        );
        assert!(report.last.dissipated_work > 0.0);
    }
}

#[test]
fn jacobi_rate_equals_minus_dissipated_power() {
    // dh/dt = −θ̇ᵀ D θ̇: h(t) − h(0) = −W_diss(t) at every sample.
    let model = report_model(PI, 2.0);
    let mut worst: f64 = 0.0;
    simulate(&model, report_start(), &tight_spec(), |s| {
        let h0 = model.energies(&report_start()).jacobi;
        worst = worst.max((s.energies.jacobi - h0 + s.dissipated_work).abs());
        Ok::<_, ()>(())
    })
    .unwrap();
    assert!(worst < ENERGY_BALANCE, "h − h0 + W_diss = {worst}");
}
