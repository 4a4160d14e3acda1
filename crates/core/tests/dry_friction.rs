//! Dry friction with true stick and slip (docs/physics.md §11): exact rest, finite-time stopping, the
//! rigid swing's energy law, the stick band on a spinning pole, the energy balance, chattering.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::PI;

use rotpend_core::model::{
    Damping, DryFriction, Model, ModelParams, PoleDrive, RampShape, RateProfile, State, TorqueLaw,
};
use rotpend_core::ode::SolverOptions;
use rotpend_core::simulate::{RunReport, RunSpec, Sample, simulate};

fn rig(mu1: f64, mu2: f64, pole_rate: f64) -> ModelParams {
    ModelParams { pole_rate, dry_friction: DryFriction { hinge1: mu1, hinge2: mu2 }, ..ModelParams::default() }
}

fn run(params: &ModelParams, start: State, spec: &RunSpec) -> (RunReport, Vec<Sample>) {
    let model = params.validate().unwrap();
    let mut samples = Vec::new();
    let report = simulate(&model, start, spec, |s| {
        samples.push(*s);
        Ok::<_, ()>(())
    })
    .unwrap();
    (report, samples)
}

fn tight(t_end: f64) -> RunSpec {
    RunSpec { t_end, solver: SolverOptions { rtol: 1e-12, atol: 1e-12, ..Default::default() }, ..RunSpec::default() }
}

#[test]
fn at_rest_off_equilibrium_with_enough_friction_it_stays_exactly_there() {
    // Gravity needs about 2·9.81·0.5 ≈ 10 N·m to hold the links at these angles; 20 N·m is enough.
    for pole_rate in [0.0, PI] {
        let start = State { theta1: 0.6, theta2: -0.4, theta1_dot: 0.0, theta2_dot: 0.0 };
        let (report, samples) = run(&rig(20.0, 20.0, pole_rate), start, &RunSpec::default());
        for s in &samples {
            assert_eq!(s.state, start, "Ω = {pole_rate}, t = {}: it moved", s.t);
            assert_eq!(s.stuck, [true, true]);
        }
        assert_eq!(report.at_rest_from, Some(0.0));
        assert!(report.stats.steps < 100, "{} steps to hold still", report.stats.steps);
    }
}

#[test]
fn a_swing_with_dry_friction_only_stops_in_finite_time_and_stays_stopped() {
    let start = State { theta1: 1.2, theta2: 0.4, theta1_dot: 0.0, theta2_dot: 0.0 };
    let (report, samples) = run(&rig(1.5, 0.8, 0.0), start, &RunSpec { t_end: 30.0, ..RunSpec::default() });
    let rest = report.at_rest_from.expect("comes to rest");
    assert!(rest > 0.5 && rest < 30.0, "at rest from {rest} s");
    let stopped: Vec<&Sample> = samples.iter().filter(|s| s.t >= rest).collect();
    assert!(stopped.len() > 10);
    for s in &stopped {
        assert_eq!((s.state.theta1_dot, s.state.theta2_dot), (0.0, 0.0), "t = {}: rates exactly 0", s.t);
        assert_eq!((s.state.theta1, s.state.theta2), (stopped[0].state.theta1, stopped[0].state.theta2));
        assert_eq!(s.stuck, [true, true]);
    }
    // Before then it moved, and friction took the energy.
    assert!(samples.iter().any(|s| s.t < rest && s.state.theta1_dot != 0.0));
    assert!(report.last.dissipated_work > 1.0);
    assert!(report.energy_balance_residual < 1e-7, "{}", report.energy_balance_residual);
}

#[test]
fn with_hinge_two_held_the_rods_swing_as_one_body_by_the_energy_law() {
    // θ1 = θ2 and hinge 2 held: one rigid body with its centre of mass d = 1 m below hinge 1
    // (the rods' centres at 0.5 m and 1.5 m). Between turning points θa and −θb, energy says
    // m g d (cos θb − cos θa) = μ1 (θa + θb).
    let (mu1, m_tot, d, g) = (0.9, 2.0, 1.0, 9.81);
    let params = rig(mu1, 1e6, 0.0);
    let model = params.validate().unwrap();
    let start = State { theta1: 1.3, theta2: 1.3, theta1_dot: 0.0, theta2_dot: 0.0 };
    let mut driver = rotpend_core::model::StickSlip::new(
        model.clone(),
        0.0,
        start.to_array(),
        40.0,
        SolverOptions { rtol: 1e-12, atol: 1e-12, ..Default::default() },
        &[],
    )
    .unwrap();
    driver.advance_to(40.0).unwrap();
    let turns: Vec<f64> = driver.switches().iter().map(|s| s.state.theta1).collect();
    assert!(turns.len() >= 5, "{} turning points", turns.len());
    for s in driver.switches() {
        assert!(s.contact.is_stuck(1) && s.state.theta2 == s.state.theta1, "hinge 2 held: {s:?}");
    }
    // Signed: from θa to θb the body turns through |θa − θb| (= |θa| + |θb| when they lie on
    // opposite sides, as all but the last do).
    let opposite = turns.windows(2).filter(|p| p[0].signum() != p[1].signum()).count();
    assert!(opposite + 1 >= turns.len() - 1, "turns alternate sides: {turns:?}");
    for pair in turns.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let lost = m_tot * g * d * (b.cos() - a.cos());
        assert!((lost - mu1 * (a - b).abs()).abs() < 1e-9, "{a} → {b}: {lost} vs {}", mu1 * (a - b).abs());
    }
    // The last turning point is a rest inside the stick band |m g d sin θ| ≤ μ1.
    let last = *turns.last().unwrap();
    assert!(driver.contact().all_stuck() && (m_tot * g * d * last.sin()).abs() <= mu1 * (1.0 + 1e-9));
}

/// The hinges' torques −∂U/∂(hinge angle) at rest, from the effective potential alone: hinge 1's
/// angle is θ1, hinge 2's θ2 − θ1, so ∂U/∂ψ1 = ∂U/∂θ1 + ∂U/∂θ2 and ∂U/∂ψ2 = ∂U/∂θ2.
fn hinge_gradients(model: &Model, s: &State) -> [f64; 2] {
    let [g1, g2] = model.effective_potential_gradient(s.theta1, s.theta2);
    [g1 + g2, g2]
}

#[test]
fn on_a_spinning_pole_the_rest_positions_fill_the_stick_band() {
    let params = ModelParams { damping: Damping::Joint { c1: 0.3, c2: 0.3 }, ..rig(0.6, 0.4, PI) };
    let model = params.validate().unwrap();
    let mut rests = Vec::new();
    for k in 0..8 {
        let start = State { theta1: 0.3 + 0.15 * k as f64, theta2: 0.5, theta1_dot: 0.0, theta2_dot: 1.0 };
        let (report, _) = run(&params, start, &RunSpec { t_end: 60.0, ..RunSpec::default() });
        assert!(report.at_rest_from.is_some(), "start {k} comes to rest");
        let s = report.last.state;
        let [u1, u2] = hinge_gradients(&model, &s);
        assert!(
            u1.abs() <= 0.6 * (1.0 + 1e-9) && u2.abs() <= 0.4 * (1.0 + 1e-9),
            "start {k}: ∇U ({u1}, {u2}) off the band"
        );
        rests.push((s.theta1, s.theta2));
    }
    // A band, not a point: the rests differ by far more than the integration error, and none is
    // the equilibrium of U itself (where ∇U = 0).
    let spread = rests.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max)
        - rests.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    assert!(spread > 1e-3, "rest positions {rests:?}");
}

#[test]
fn the_energy_balance_closes_with_dry_and_viscous_friction_and_a_varying_drive() {
    let start = State { theta1: 1.0, theta2: 1.5, theta1_dot: 0.0, theta2_dot: 0.0 };
    let drives = [
        (
            0.0,
            PoleDrive::Profile(RateProfile::Ramp {
                from: 0.0,
                to: 2.0 * PI,
                start: 0.0,
                end: 5.0,
                shape: RampShape::Smooth,
            }),
        ),
        (0.0, PoleDrive::Profile(RateProfile::Harmonic { mean: PI, amplitude: 1.0, frequency: 0.3, phase: 0.0 })),
        (0.0, PoleDrive::Free { inertia: 0.5, torque: TorqueLaw::DcMotor { stall_torque: 4.0, free_speed: 2.0 * PI } }),
        (PI, PoleDrive::Constant),
    ];
    for (pole_rate, drive) in drives {
        let params = ModelParams {
            pole_rate,
            drive: drive.clone(),
            hub_offset: 0.2,
            damping: Damping::Absolute { c1: 0.2, c2: 0.1, c12: 0.0 },
            dry_friction: DryFriction { hinge1: 0.8, hinge2: 0.5 },
            ..ModelParams::default()
        };
        let (report, samples) = run(&params, start, &RunSpec { t_end: 15.0, ..RunSpec::default() });
        assert!(report.energy_balance_residual < 1e-7, "{drive:?}: residual {}", report.energy_balance_residual);
        assert!(samples.iter().any(|s| s.stuck[0] || s.stuck[1]), "{drive:?}: a hinge sticks sometime");
        assert!(report.switches.len() > 2, "{drive:?}: {} switches", report.switches.len());
    }
}

#[test]
fn a_holding_torque_at_its_limit_does_not_chatter() {
    // Straight links at θ0 with hinge 2 held and μ1 exactly the gravity torque: the hinge is
    // exactly at the edge of sticking, and stays stuck without taking many steps.
    let theta0 = 0.7;
    let mu1 = 2.0 * 9.81 * 1.0 * f64::sin(theta0);
    let start = State { theta1: theta0, theta2: theta0, theta1_dot: 0.0, theta2_dot: 0.0 };
    let (report, _) = run(&rig(mu1, 1e6, 0.0), start, &RunSpec::default());
    assert!(report.stats.steps < 200, "{} steps", report.stats.steps);
    // A drive that moves the holding torque back and forth across ±μ switches often, each switch
    // resolved in a few steps.
    let params = ModelParams {
        drive: PoleDrive::Profile(RateProfile::Harmonic { mean: 2.5, amplitude: 1.5, frequency: 0.5, phase: 0.0 }),
        ..rig(0.9, 0.6, 0.0)
    };
    let (report, _) = run(&params, start, &RunSpec { t_end: 20.0, ..RunSpec::default() });
    let switches = report.switches.len() as u64;
    assert!(switches > 5, "{switches} switches");
    assert!(report.stats.steps < 200 * switches + 20_000, "{} steps for {switches} switches", report.stats.steps);
}

#[test]
fn a_step_budget_spent_on_stick_slip_names_the_last_switch() {
    let start = State { theta1: 1.2, theta2: 0.4, theta1_dot: 0.0, theta2_dot: 0.0 };
    let model = rig(1.5, 0.8, 0.0).validate().unwrap();
    let spec =
        RunSpec { t_end: 30.0, solver: SolverOptions { max_steps: 40, ..Default::default() }, ..RunSpec::default() };
    let err = simulate(&model, start, &spec, |_| Ok::<_, String>(())).unwrap_err().to_string();
    assert!(err.contains("step budget of 40") && err.contains("stick–slip switches, the last to hinge"), "{err}");
}

#[test]
fn without_dry_friction_nothing_changes() {
    let params = ModelParams { pole_rate: PI, ..ModelParams::default() };
    let start = common::report_start();
    let (a, _) = run(&params, start, &tight(5.0));
    let (b, _) = run(&rig(0.0, 0.0, PI), start, &tight(5.0));
    assert_eq!(a.last, b.last);
    assert!(a.switches.is_empty() && a.at_rest_from.is_none());
}
