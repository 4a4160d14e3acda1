//! Speed of the analysis commands: `cargo bench --bench analysis`.
//!
//! Targets on a 2-core machine: a 512 × 512 basin map of preset 4 (20 s per run) in under 60 s
//! (measured here on a 128 × 128 grid, 1/16 of the work, and scaled), and the Lyapunov spectrum
//! over 1000 s of preset 3 in under 2 s; a sweep's own cost per grid point (runs of 1 µs, one
//! thread, CSV and heat map included) at most 3 µs.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::Instant;

use std::ops::ControlFlow;

use clap::Parser;
use rotpend_app::cli::Cli;
use rotpend_core::analysis::lyapunov::{LyapunovOptions, spectrum};
use rotpend_core::model::{Model, ModelParams, State};
use rotpend_core::ode::{Jacobian, OdeSystem, SolverOptions};

/// The model with the central-difference Jacobian rotpend used before its exact one: the peer
/// of the exact Jacobian in the same run.
#[derive(Clone)]
struct FiniteDifferences(Model);

impl OdeSystem<4> for FiniteDifferences {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        self.0.rhs(t, y)
    }
}

impl Jacobian<4> for FiniteDifferences {
    fn jacobian(&self, _t: f64, y: &[f64; 4]) -> [[f64; 4]; 4] {
        let mut j = [[0.0; 4]; 4];
        j[0][2] = 1.0;
        j[1][3] = 1.0;
        for k in 0..4 {
            let h = 1e-6 * y[k].abs().max(1.0);
            let (mut plus, mut minus) = (*y, *y);
            plus[k] += h;
            minus[k] -= h;
            let (ap, am) =
                (self.0.accelerations(&State::from_array(&plus)), self.0.accelerations(&State::from_array(&minus)));
            j[2][k] = (ap[0] - am[0]) / (plus[k] - minus[k]);
            j[3][k] = (ap[1] - am[1]) / (plus[k] - minus[k]);
        }
        j
    }
}

/// Best wall time of the preset-3 spectrum over 1000 s for a system with a Jacobian.
fn spectrum_secs<S: Jacobian<4> + Clone>(system: S) -> f64 {
    let opts = LyapunovOptions { t_end: 1000.0, renormalize_every: 0.5, solver: SolverOptions::default() };
    let start = State { theta1: std::f64::consts::FRAC_PI_3, theta2: std::f64::consts::FRAC_PI_2, ..State::default() };
    (0..3)
        .map(|_| {
            let t = Instant::now();
            spectrum::<_, 4, 20>(system.clone(), start.to_array(), &opts, |_| ControlFlow::Continue(()), |_, _| {})
                .unwrap();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn run(args: &[&str]) -> f64 {
    let mut all = vec!["rotpend"];
    all.extend_from_slice(args);
    let cli = Cli::parse_from(all);
    let t = Instant::now();
    rotpend_app::run(cli).unwrap();
    t.elapsed().as_secs_f64()
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let basin = out("basin");
    let secs = run(&[
        "sweep",
        "--preset",
        "4",
        "--grid",
        "initial.theta1=-pi:pi:128",
        "--grid",
        "initial.theta2=-pi:pi:128",
        "--metric",
        "final-state",
        "--quiet",
        "--out",
        &basin,
    ]);
    println!(
        "basin map of preset 4, 128 × 128 runs of 20 s: {secs:.2} s → 512 × 512 ≈ {:.1} s (target < 60 s)",
        16.0 * secs
    );
    let overhead = out("overhead");
    let side = 512;
    let axis1 = format!("initial.theta1=-pi:pi:{side}");
    let axis2 = format!("initial.theta2=-pi:pi:{side}");
    let secs = run(&[
        "sweep",
        "--preset",
        "3",
        "--grid",
        &axis1,
        "--grid",
        &axis2,
        "--metric",
        "jacobi-drift",
        "--t-end",
        "1e-6",
        "--set",
        "simulate.dt_out=1e-6",
        "--threads",
        "1",
        "--quiet",
        "--out",
        &overhead,
    ]);
    println!("sweep_overhead_per_point: {:.2} us (target <= 3 us)", 1e6 * secs / (side * side) as f64);
    let model = ModelParams { pole_rate: std::f64::consts::PI, ..ModelParams::default() }.validate().unwrap();
    let (exact, fd) = (spectrum_secs(&model), spectrum_secs(FiniteDifferences(model.clone())));
    println!("lyapunov_1000s_exact_jacobian: {exact:.3} s");
    println!("lyapunov_1000s_central_differences: {fd:.3} s");
    println!("lyapunov_exact_over_central_differences: {:.2} x", exact / fd);
    let lyap = out("lyapunov");
    let secs = run(&["lyapunov", "--preset", "3", "--t-end", "1000", "--quiet", "--out", &lyap]);
    println!("Lyapunov spectrum of preset 3 over 1000 s: {secs:.3} s (target < 2 s)");
    let bif = out("bifurcation");
    let secs =
        run(&["bifurcation", "--preset", "1", "--pole-rate", "0:12", "--steps", "400", "--quiet", "--out", &bif]);
    println!("bifurcation diagram, Ω from 0 to 12 in 400 steps: {secs:.3} s");
}
