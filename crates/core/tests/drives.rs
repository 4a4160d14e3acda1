//! The generalised rig through `simulate` (docs/physics.md §10): the energy balance for every drive, what
//! a free pole conserves, limits that must reproduce the constant-rate rig, the pole angle of the
//! ramps, and the exact Jacobian of the six-state system.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::PI;
use std::sync::Arc;

use common::{Rng, random_harmonic, random_offset_params, random_state, report_start, torque_law};
use rotpend_core::model::{
    Damping, Model, ModelParams, PoleDrive, RampShape, RateCurve, RateFunction, RateProfile, State, TorqueLaw, WithPole,
};
use rotpend_core::ode::{Jacobian, OdeSystem, Solver, SolverOptions};
use rotpend_core::simulate::{RunReport, RunSpec, Sample, simulate};

/// Energy-balance residual allowed at the default tolerances (rtol = atol = 1e-10), J: the
/// required bound (issue 9); the runs below stay one to three orders under it.
const ENERGY_BALANCE: f64 = 1e-7;
/// Relative drift of E and L_z allowed for a torque-free, frictionless free pole at
/// rtol = atol = 1e-12 over 20 s.
const CONSERVED_RELATIVE_DRIFT: f64 = 1e-8;
/// A free pole of inertia 1e12 kg·m² against the constant-rate rig, rad: Ω changes by about
/// |Ω İzz|·t/Ip ≈ 3·1·5/1e12 ≈ 2e-11 rad/s over the 5 s run, which moves θ by about as much;
/// the two integrations (eight and six states, so different error norms and steps) differ by
/// their tolerance (1e-12) times the growth of errors over 5 s of damped motion. Measured
/// 1.2e-11; 1e-9 leaves two orders of margin and still fails if Ip entered Ω̇ wrongly.
const HEAVY_POLE_AGREEMENT: f64 = 1e-9;
/// φ and Ω from `simulate` against the hand-written closed forms of the ramps: the closed forms
/// are evaluated to rounding, rad (or rad/s).
const RAMP_ANGLE_AGREEMENT: f64 = 1e-10;
/// The same ramp as a `RateFunction` (φ by adaptive quadrature, 1e-13 per interval) against its
/// closed form, rad.
const QUADRATURE_AGREEMENT: f64 = 1e-9;
/// `WithPole` (six states, constant drive, no offset) against the four-state model over 5 s at
/// rtol = atol = 1e-12, rad: different error norms give different steps, so the two agree to
/// the tolerance times the (chaotic) growth of errors over the run. Measured 3.9e-11.
const SIX_VS_FOUR_AGREEMENT: f64 = 1e-8;
/// Central differences with step 1e-6 against the exact Jacobian, relative to max(|J|, 1).
const FD_AGREEMENT: f64 = 1e-6;

/// The report's rods with a 0.25 m hub offset at Ω = π.
fn offset_rig(drive: PoleDrive, damping: Damping) -> ModelParams {
    ModelParams { pole_rate: PI, hub_offset: 0.25, drive, damping, ..ModelParams::default() }
}

fn run(model: &Model, start: State, spec: &RunSpec) -> (RunReport, Vec<Sample>) {
    let mut samples = Vec::new();
    let report = simulate(model, start, spec, |s| {
        samples.push(*s);
        Ok::<_, ()>(())
    })
    .unwrap();
    (report, samples)
}

fn tight(t_end: f64) -> RunSpec {
    RunSpec { t_end, dt_out: 0.01, solver: SolverOptions { rtol: 1e-12, atol: 1e-12, ..Default::default() } }
}

/// `Ω(t) = 3 + 0.8 sin(1.3 t) + 0.1 t` written as code (a [`RateProfile::Function`]).
struct Wobble;
impl RateCurve for Wobble {
    fn rate(&self, t: f64) -> (f64, f64) {
        (3.0 + 0.8 * (1.3 * t).sin() + 0.1 * t, 0.8 * 1.3 * (1.3 * t).cos() + 0.1)
    }
    fn describe(&self) -> &str {
        "3 + 0.8*sin(1.3*t) + 0.1*t"
    }
}

/// The two ramps, 0.5 → 2π rad/s over [1 s, 6 s].
fn ramps() -> Vec<PoleDrive> {
    [RampShape::Linear, RampShape::Smooth]
        .map(|shape| PoleDrive::Profile(RateProfile::Ramp { from: 0.5, to: 2.0 * PI, start: 1.0, end: 6.0, shape }))
        .to_vec()
}

/// Every drive whose right-hand side is smooth in time: constant, harmonic, code, and a free pole
/// under each torque law.
fn smooth_drives() -> Vec<PoleDrive> {
    let mut drives = vec![
        PoleDrive::Constant,
        PoleDrive::Profile(RateProfile::Harmonic { mean: PI, amplitude: 1.5, frequency: 0.3, phase: 0.4 }),
        PoleDrive::Profile(RateProfile::Function(RateFunction(Arc::new(Wobble)))),
    ];
    let mut rng = Rng::new(5);
    for k in 0..4 {
        drives.push(PoleDrive::Free { inertia: 0.5, torque: torque_law(&mut rng, k) });
    }
    drives
}

/// Checks the energy-balance residual of `drives` on the offset rig, with and without friction.
fn check_energy_balance(drives: &[PoleDrive], spec: &RunSpec, bound: f64) {
    for drive in drives {
        for damping in [Damping::default(), Damping::Joint { c1: 0.4, c2: 0.2 }] {
            let model = offset_rig(drive.clone(), damping).validate().unwrap();
            let (report, samples) = run(&model, report_start(), spec);
            let last = samples.last().unwrap();
            eprintln!(
                "{:>10} {:>8} rtol {:.0e}: residual {:.1e} J (W_motor {:+.3} J, W_diss {:.3} J)",
                drive.kind(),
                damping.kind(),
                spec.solver.rtol,
                report.energy_balance_residual,
                last.motor_work,
                last.dissipated_work
            );
            assert!(
                report.energy_balance_residual < bound,
                "{drive:?}, {damping:?}: residual {}",
                report.energy_balance_residual
            );
            // The balance is not trivially closed: energy does flow, except where it is conserved.
            let flow = last.motor_work.abs() + last.dissipated_work;
            assert!(report.conserved.energy || flow > 0.5, "{drive:?}, {damping:?}: only {flow} J flow");
        }
    }
}

#[test]
fn energy_balance_closes_for_every_drive() {
    check_energy_balance(&smooth_drives(), &RunSpec { t_end: 10.0, ..RunSpec::default() }, ENERGY_BALANCE);
}

/// At a ramp's corners Ω̇ (linear) or Ω̈ (smooth) jumps; `simulate` stops and restarts the solver
/// there. Stepping across instead left 4.1e-7 J (linear ramp, joint damping, rtol 1e-10).
#[test]
fn energy_balance_closes_across_ramp_corners_at_default_tolerances() {
    check_energy_balance(&ramps(), &RunSpec { t_end: 10.0, ..RunSpec::default() }, ENERGY_BALANCE);
    check_energy_balance(&ramps(), &tight(10.0), ENERGY_BALANCE);
}

#[test]
fn a_torque_free_frictionless_pole_conserves_energy_and_angular_momentum() {
    // From hanging nearly straight at Ω = π (above the first critical spin) the links swing out,
    // Izz grows and the pole slows: the figure-skater effect.
    let params = ModelParams {
        pole_rate: PI,
        drive: PoleDrive::Free { inertia: 0.3, torque: TorqueLaw::None },
        ..ModelParams::default()
    };
    let model = params.validate().unwrap();
    let start = State { theta1: 0.05, theta2: 0.05, ..State::default() };
    let (report, samples) = run(&model, start, &tight(20.0));
    assert!(report.conserved.energy && report.conserved.angular_momentum && !report.conserved.jacobi);
    let (e0, l0) = (report.initial.energies.energy.abs(), report.initial.angular_momentum.abs());
    eprintln!(
        "free pole: |ΔE|/|E| {:.1e}, |ΔL_z|/|L_z| {:.1e}",
        report.max_energy_drift / e0,
        report.max_angular_momentum_drift / l0
    );
    assert!(report.max_energy_drift < CONSERVED_RELATIVE_DRIFT * e0, "E drift {}", report.max_energy_drift);
    assert!(
        report.max_angular_momentum_drift < CONSERVED_RELATIVE_DRIFT * l0,
        "L_z drift {}",
        report.max_angular_momentum_drift
    );
    let izz = |s: &Sample| model.izz(s.state.theta1, s.state.theta2);
    let widest = samples.iter().max_by(|a, b| izz(a).total_cmp(&izz(b))).unwrap();
    let slowest = samples.iter().min_by(|a, b| a.pole_rate.total_cmp(&b.pole_rate)).unwrap();
    eprintln!("Izz {:.3} → {:.3} kg·m², Ω {:.3} → {:.3} rad/s", izz(&samples[0]), izz(widest), PI, slowest.pole_rate);
    assert!(izz(widest) > 10.0 * izz(&samples[0]), "the links swing out");
    assert!(slowest.pole_rate < 0.8 * PI, "the pole slows: Ω_min = {}", slowest.pole_rate);
    // The slowest moment is the widest one (L_z = (Ip + Izz) Ω with L_z fixed).
    assert!((izz(slowest) - izz(widest)).abs() < 1e-3 * izz(widest));
    // And a constant-rate drive would not have slowed: E is not conserved there.
    let driven = ModelParams { drive: PoleDrive::Constant, ..params }.validate().unwrap();
    let (driven_report, _) = run(&driven, start, &tight(20.0));
    assert!(driven_report.max_energy_drift > 1.0, "the motor works on a constant-rate pole");
}

#[test]
fn a_very_heavy_free_pole_turns_at_a_constant_rate() {
    let base = offset_rig(PoleDrive::Constant, Damping::Absolute { c1: 0.5, c2: 0.5, c12: 0.0 });
    let heavy = ModelParams { drive: PoleDrive::Free { inertia: 1e12, torque: TorqueLaw::None }, ..base.clone() };
    let (_, constant) = run(&base.validate().unwrap(), report_start(), &tight(5.0));
    let (_, free) = run(&heavy.validate().unwrap(), report_start(), &tight(5.0));
    let mut worst = 0.0f64;
    for (a, b) in constant.iter().zip(&free) {
        let d = (a.state.theta1 - b.state.theta1).abs().max((a.state.theta2 - b.state.theta2).abs());
        worst = worst.max(d);
        assert!((b.pole_rate - PI).abs() < 1e-8, "t = {}: Ω = {}", b.t, b.pole_rate);
        assert!((b.pole_angle - PI * b.t).abs() < 1e-8, "t = {}: φ = {}", b.t, b.pole_angle);
    }
    eprintln!("heavy pole vs constant rate: max |Δθ| {worst:.1e} rad");
    assert!(worst < HEAVY_POLE_AGREEMENT, "max |Δθ| = {worst}");
}

/// φ(t) and Ω(t) of a ramp from `a` to `b` over `[t0, t1]`, written out by hand.
fn ramp_by_hand(shape: RampShape, a: f64, b: f64, t0: f64, t1: f64, t: f64) -> (f64, f64) {
    let span = t1 - t0;
    // ∫ from t0 to t of the ramp's weight w(s(τ)) dτ, s = (τ − t0)/span.
    let area = |s: f64| match shape {
        RampShape::Linear => span * s * s / 2.0,
        RampShape::Smooth => span * (s / 2.0 - (PI * s).sin() / (2.0 * PI)),
    };
    let weight = |s: f64| match shape {
        RampShape::Linear => s,
        RampShape::Smooth => (1.0 - (PI * s).cos()) / 2.0,
    };
    if t <= t0 {
        (a * t, a)
    } else if t < t1 {
        let s = (t - t0) / span;
        (a * t + (b - a) * area(s), a + (b - a) * weight(s))
    } else {
        (a * t + (b - a) * (area(1.0) + (t - t1)), b)
    }
}

/// A ramp given as code, so that `simulate` must integrate its angle numerically.
struct CodedRamp(RateProfile);
impl RateCurve for CodedRamp {
    fn rate(&self, t: f64) -> (f64, f64) {
        self.0.rate(t)
    }
    fn describe(&self) -> &str {
        "the ramp as code"
    }
}

#[test]
fn ramps_turn_the_pole_by_their_closed_form_angle() {
    let (a, b, t0, t1) = (0.5, 2.0 * PI, 1.0, 6.0);
    for shape in [RampShape::Linear, RampShape::Smooth] {
        let profile = RateProfile::Ramp { from: a, to: b, start: t0, end: t1, shape };
        let spec = RunSpec { t_end: 9.0, dt_out: 0.05, ..RunSpec::default() };
        let model = offset_rig(PoleDrive::Profile(profile.clone()), Damping::default()).validate().unwrap();
        let (_, samples) = run(&model, report_start(), &spec);
        let coded = PoleDrive::Profile(RateProfile::Function(RateFunction(Arc::new(CodedRamp(profile)))));
        let (_, coded_samples) = run(&offset_rig(coded, Damping::default()).validate().unwrap(), report_start(), &spec);
        for (s, c) in samples.iter().zip(&coded_samples) {
            let (phi, omega) = ramp_by_hand(shape, a, b, t0, t1, s.t);
            assert!(
                (s.pole_angle - phi).abs() < RAMP_ANGLE_AGREEMENT,
                "{shape:?} t = {}: φ {} vs {phi}",
                s.t,
                s.pole_angle
            );
            assert!(
                (s.pole_rate - omega).abs() < RAMP_ANGLE_AGREEMENT,
                "{shape:?} t = {}: Ω {} vs {omega}",
                s.t,
                s.pole_rate
            );
            assert!(
                (c.pole_angle - phi).abs() < QUADRATURE_AGREEMENT,
                "{shape:?} t = {}: coded φ {} vs {phi}",
                c.t,
                c.pole_angle
            );
            // The same drive, so the same motion to the tolerance: the closed-form ramp stops at
            // its corners, the coded one (no known corners) steps across them.
            let gap =
                (c.state.to_array().iter().zip(s.state.to_array())).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            assert!(gap < 1e-7, "t = {}: states differ by {gap}", s.t);
        }
    }
}

#[test]
fn the_six_state_system_reproduces_the_four_state_model() {
    // A constant drive without offset: WithPole must add φ = Ω t and Ω = const to the report's rig.
    let model = common::report_model(PI, 0.0);
    let opts = SolverOptions { rtol: 1e-12, atol: 1e-12, ..Default::default() };
    let pole = WithPole(model.clone());
    let mut six = Solver::new(&pole, 0.0, pole.initial(&report_start()), 5.0, opts).unwrap();
    let mut four = Solver::new(&model, 0.0, report_start().to_array(), 5.0, opts).unwrap();
    let mut worst = 0.0f64;
    for k in 1..=50 {
        let t = 0.1 * k as f64;
        let (y6, y4) = (six.advance_to(t).unwrap(), four.advance_to(t).unwrap());
        for i in 0..4 {
            worst = worst.max((y6[i] - y4[i]).abs());
        }
        assert_eq!(y6[5], PI, "Ω stays");
        assert!((y6[4] - PI * t).abs() < 1e-11 * (1.0 + PI * t), "φ = Ω t at {t}: {}", y6[4]);
    }
    eprintln!("six vs four states: max difference {worst:.1e}");
    assert!(worst < SIX_VS_FOUR_AGREEMENT, "{worst}");
}

/// Central differences of `WithPole::rhs`, column by column.
fn fd_jacobian(system: &WithPole, t: f64, y: &[f64; 6]) -> [[f64; 6]; 6] {
    let mut out = [[0.0; 6]; 6];
    for k in 0..6 {
        let h = 1e-6 * y[k].abs().max(1.0);
        let (mut p, mut q) = (*y, *y);
        p[k] += h;
        q[k] -= h;
        let (fp, fq) = (system.rhs(t, &p), system.rhs(t, &q));
        for i in 0..6 {
            out[i][k] = (fp[i] - fq[i]) / (p[k] - q[k]);
        }
    }
    out
}

#[test]
fn the_six_state_jacobian_matches_central_differences() {
    let mut rng = Rng::new(66);
    for case in 0..120 {
        let base = random_offset_params(&mut rng);
        let drive = match case % 3 {
            0 => PoleDrive::Free { inertia: rng.uniform(0.05, 5.0), torque: torque_law(&mut rng, case / 3) },
            1 => PoleDrive::Profile(random_harmonic(&mut rng)),
            _ => PoleDrive::Constant,
        };
        let system = WithPole(ModelParams { drive, ..base }.validate().unwrap());
        let s = random_state(&mut rng);
        let y = [s.theta1, s.theta2, s.theta1_dot, s.theta2_dot, rng.uniform(-10.0, 10.0), rng.uniform(-7.0, 7.0)];
        let t = rng.uniform(0.0, 10.0);
        let exact = system.jacobian(t, &y);
        let fd = fd_jacobian(&system, t, &y);
        for i in 0..6 {
            for j in 0..6 {
                assert!(
                    (exact[i][j] - fd[i][j]).abs() < FD_AGREEMENT * exact[i][j].abs().max(1.0),
                    "case {case} ({}), ∂f{i}/∂y{j}: {} vs {}",
                    system.0.drive().kind(),
                    exact[i][j],
                    fd[i][j]
                );
            }
        }
    }
}
