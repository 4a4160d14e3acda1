//! Speed of the analysis commands: `cargo bench --bench analysis`.
//!
//! Targets on a 2-core machine: a 512 × 512 basin map of preset 4 (20 s per run) in under 60 s
//! (measured here on a 128 × 128 grid, 1/16 of the work, and scaled), and the Lyapunov spectrum
//! over 1000 s of preset 3 in under 2 s; a sweep's own cost per grid point (runs of 1 µs, one
//! thread, CSV and heat map included) at most 3 µs.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::Instant;

use clap::Parser;
use rotpend_app::cli::Cli;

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
    let lyap = out("lyapunov");
    let secs = run(&["lyapunov", "--preset", "3", "--t-end", "1000", "--quiet", "--out", &lyap]);
    println!("Lyapunov spectrum of preset 3 over 1000 s: {secs:.3} s (target < 2 s)");
    let bif = out("bifurcation");
    let secs =
        run(&["bifurcation", "--preset", "1", "--pole-rate", "0:12", "--steps", "400", "--quiet", "--out", &bif]);
    println!("bifurcation diagram, Ω from 0 to 12 in 400 steps: {secs:.3} s");
}
