//! Speed of the physics core: `cargo bench`.
//!
//! Before divan's timings, a comparison against the `ode_solvers` crate's DOP853 (the most used
//! Rust ODE crate) on the same problem: preset 3 (Ω = π, no friction) over 20 s at
//! rtol = atol = 1e-10, step output, with both final states checked against a tight reference.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use divan::Bencher;
use rotpend_core::model::{Model, ModelParams, State};
use rotpend_core::ode::{Method, OdeSystem, Solver, SolverOptions};
use rotpend_core::simulate::{RunSpec, simulate};

const T_END: f64 = 20.0;
const TOL: f64 = 1e-10;

fn preset3() -> Model {
    ModelParams { pole_rate: PI, ..ModelParams::default() }.validate().unwrap()
}

fn start() -> [f64; 4] {
    State { theta1: PI / 3.0, theta2: PI / 2.0, theta1_dot: 0.0, theta2_dot: 0.0 }.to_array()
}

fn ours(tol: f64) -> ([f64; 4], rotpend_core::ode::SolverStats) {
    let opts = SolverOptions { method: Method::Dop853, rtol: tol, atol: tol, ..Default::default() };
    let mut s = Solver::new(preset3(), 0.0, start(), T_END, opts).unwrap();
    let y = s.advance_to(T_END).unwrap();
    (y, s.stats())
}

struct Peer(Model);
impl ode_solvers::System<f64, ode_solvers::Vector4<f64>> for Peer {
    fn system(&self, t: f64, y: &ode_solvers::Vector4<f64>, dy: &mut ode_solvers::Vector4<f64>) {
        let f = self.0.rhs(t, &[y[0], y[1], y[2], y[3]]);
        *dy = ode_solvers::Vector4::new(f[0], f[1], f[2], f[3]);
    }
}

fn peer() -> ([f64; 4], ode_solvers::dop_shared::Stats) {
    let y0 = start();
    let mut s = ode_solvers::Dop853::from_param(
        Peer(preset3()),
        0.0,
        T_END,
        0.0,
        ode_solvers::Vector4::new(y0[0], y0[1], y0[2], y0[3]),
        TOL,
        TOL,
        0.9,
        0.0,
        0.333,
        6.0,
        T_END,
        0.0,
        10_000_000,
        1000,
        ode_solvers::OutputType::Sparse,
    );
    let stats = s.integrate().unwrap();
    let y = s.y_out().last().unwrap();
    ([y[0], y[1], y[2], y[3]], stats)
}

fn time_per_run(mut f: impl FnMut()) -> f64 {
    let runs = 200;
    f();
    let t = Instant::now();
    for _ in 0..runs {
        f();
    }
    t.elapsed().as_secs_f64() / runs as f64
}

fn compare_with_peer() {
    let (reference, _) = ours(1e-14);
    let err = |y: &[f64; 4]| y.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let (y_ours, st) = ours(TOL);
    let (y_peer, sp) = peer();
    let t_ours = time_per_run(|| {
        black_box(ours(TOL));
    });
    let t_peer = time_per_run(|| {
        black_box(peer());
    });
    println!("preset 3, 20 s, DOP853 at rtol = atol = {TOL:e} (final state vs a 1e-14 reference):");
    println!(
        "  rotpend      {:8.3} ms  {:6} RHS evals  {:5} steps {:4} rejected  error {:.2e}",
        t_ours * 1e3,
        st.rhs_evals,
        st.steps,
        st.rejected,
        err(&y_ours)
    );
    println!(
        "  ode_solvers  {:8.3} ms  {:6} RHS evals  {:5} steps {:4} rejected  error {:.2e}",
        t_peer * 1e3,
        sp.num_eval,
        sp.accepted_steps,
        sp.rejected_steps,
        err(&y_peer)
    );
    println!("  time ratio rotpend / ode_solvers = {:.2}\n", t_ours / t_peer);
}

fn main() {
    compare_with_peer();
    divan::main();
}

/// One evaluation of the right-hand side (4-state model).
#[divan::bench]
fn rhs(bencher: Bencher) {
    let model = preset3();
    let y = start();
    bencher.bench_local(|| black_box(&model).rhs(0.0, black_box(&y)));
}

/// One classical RK4 step of 1 ms.
#[divan::bench]
fn rk4_step(bencher: Bencher) {
    let opts = SolverOptions { method: Method::Rk4 { dt: 1e-3 }, ..Default::default() };
    let mut s = Solver::new(preset3(), 0.0, start(), f64::INFINITY, opts).unwrap();
    bencher.bench_local(|| s.step().unwrap());
}

/// Preset 3 over 20 s with DOP853 at 1e-10, final state only.
#[divan::bench]
fn dop853_preset3_20s() -> [f64; 4] {
    ours(TOL).0
}

/// The same run with the motor/dissipation integrals and 2001 dense samples with every
/// derived quantity (what `rotpend run` computes, without the file output).
#[divan::bench]
fn simulate_preset3_20s_sampled() -> f64 {
    let s = State::from_array(&start());
    let report = simulate(&preset3(), s, &RunSpec::default(), |_| Ok::<_, ()>(())).unwrap();
    report.max_jacobi_drift
}

/// An ensemble: 64 starts spread over θ1, 2 s each, DOP853 at 1e-10.
#[divan::bench]
fn ensemble_64_starts_2s() -> f64 {
    let model = preset3();
    let opts = SolverOptions { rtol: TOL, atol: TOL, ..Default::default() };
    (0..64)
        .map(|i| {
            let y0 = [-PI + 2.0 * PI * i as f64 / 64.0, 0.5, 0.0, 0.0];
            Solver::new(&model, 0.0, y0, 2.0, opts).unwrap().advance_to(2.0).unwrap()[0]
        })
        .sum()
}

/// Both angles' sine and cosine with the standard library (glibc `sincos`).
#[divan::bench]
fn sin_cos_std(bencher: Bencher) {
    let y = start();
    bencher.bench_local(|| {
        let y = black_box(&y);
        (y[0].sin_cos(), y[1].sin_cos())
    });
}

/// Both angles' sine and cosine with rotpend's inlined kernel.
#[divan::bench]
fn sin_cos_inline(bencher: Bencher) {
    let y = start();
    bencher.bench_local(|| {
        let y = black_box(&y);
        rotpend_core::trig::sin_cos2(y[0], y[1])
    });
}
