//! Ensemble throughput: `cargo bench --bench ensemble`.
//!
//! Preset 3 (Ω = π, no friction) over 20 s at rtol = atol = 1e-8 (`auto`, which runs Vern9 there)
//! from starts at rest over the whole torus (a 16 × 16 grid of θ1, θ2 in [−π, π)), on one thread:
//! the scalar solver trajectory by trajectory, then `solve_ensemble` on SIMD lanes (and each lane
//! width by name), `ode_solvers`' DOP853 trajectory by trajectory at the same tolerance as
//! the peer, and our own DOP853 trajectory by trajectory (the baseline the lanes were built
//! against; the shared machine's speed varies from hour to hour, so the ratio to it says more
//! than the rate: see docs/performance.md, Measurement notes). Each of the three comparisons
//! alternates the lanes' runs with the other's, so that a ratio is of the same minutes. Then what
//! a user types: `rotpend sweep` over a 64 × 64 grid of the same starts, `auto` against `dop853`,
//! the process's wall time. Prints `NAME: VALUE UNIT` lines; the lanes' results are checked to be
//! bit for bit the scalar solver's first.
//!
//! Last, `objdump -dC` of this bench and of the `rotpend` binary: SIMD intrinsics or closures
//! called out of line from code on lanes, and calls of the runtime library's `fma` from code
//! compiled with FMA (LLVM did not inline them, so they run without the instruction set's
//! features, at a fraction of the speed; ARCHITECTURE.md, "Code on SIMD lanes"). Each binary
//! should show none; the bench fails if one does.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeSet;
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use rotpend_core::model::{Model, ModelParams};
use rotpend_core::ode::ensemble::{Trajectory, lane_width, lane_widths, solve_ensemble, solve_ensemble_with};
use rotpend_core::ode::{DispatchedRhs, Method, SolveError, Solver, SolverOptions};

const T_END: f64 = 20.0;
const TOL: f64 = 1e-8;
/// Starts per axis of the torus grid.
const SIDE: usize = 16;
/// Timed repetitions of each figure (the best is printed: the machine is shared, and other
/// work only ever slows a run down).
const SAMPLES: usize = 5;

type Results = Vec<Result<[f64; 4], SolveError>>;

fn preset3() -> Model {
    ModelParams { pole_rate: PI, ..ModelParams::default() }.validate().unwrap()
}

fn options() -> SolverOptions {
    SolverOptions { method: Method::Auto, rtol: TOL, atol: TOL, ..SolverOptions::default() }
}

fn torus() -> Vec<Trajectory<4>> {
    let angle = |i: usize| -PI + 2.0 * PI * i as f64 / SIDE as f64;
    (0..SIDE * SIDE)
        .map(|i| Trajectory { t0: 0.0, y0: [angle(i % SIDE), angle(i / SIDE), 0.0, 0.0], t_end: T_END })
        .collect()
}

/// Our right-hand side for the peer, compiled with FMA as our solver's (`DispatchedRhs`).
struct Peer<'a>(DispatchedRhs<&'a Model>);
impl ode_solvers::System<f64, ode_solvers::Vector4<f64>> for Peer<'_> {
    fn system(&self, t: f64, y: &ode_solvers::Vector4<f64>, dy: &mut ode_solvers::Vector4<f64>) {
        let f = self.0.rhs(t, &[y[0], y[1], y[2], y[3]]);
        *dy = ode_solvers::Vector4::new(f[0], f[1], f[2], f[3]);
    }
}

/// `ode_solvers`' DOP853 (Hairer's constants) at the same tolerance, final states only.
fn peer(model: &Model, trs: &[Trajectory<4>]) -> Results {
    trs.iter()
        .map(|tr| {
            let y0 = ode_solvers::Vector4::new(tr.y0[0], tr.y0[1], tr.y0[2], tr.y0[3]);
            let span = tr.t_end - tr.t0;
            let mut s = ode_solvers::Dop853::from_param(
                Peer(DispatchedRhs::new(model)),
                tr.t0,
                tr.t_end,
                span,
                y0,
                TOL,
                TOL,
                0.9,
                0.0,
                0.333,
                6.0,
                span,
                0.0,
                10_000_000,
                1000,
                ode_solvers::OutputType::Sparse,
            );
            s.integrate().unwrap();
            let y = s.y_out().last().unwrap();
            Ok([y[0], y[1], y[2], y[3]])
        })
        .collect()
}

fn scalar(model: &Model, trs: &[Trajectory<4>]) -> Results {
    scalar_with(model, trs, options())
}

fn scalar_with(model: &Model, trs: &[Trajectory<4>], options: SolverOptions) -> Results {
    trs.iter().map(|tr| Solver::new(model, tr.t0, tr.y0, tr.t_end, options)?.advance_to(tr.t_end)).collect()
}

/// Trajectories per second (best of [`SAMPLES`] runs) and the last run's results.
fn throughput(run: impl Fn() -> Results, count: usize) -> (f64, Results) {
    let mut rates = Vec::new();
    let mut last = Vec::new();
    for _ in 0..SAMPLES {
        let t = Instant::now();
        last = black_box(run());
        rates.push(count as f64 / t.elapsed().as_secs_f64());
    }
    (rates.into_iter().fold(0.0, f64::max), last)
}

/// [`throughput`] of `a` and of `b`, their runs alternating (so that both see the same minutes
/// of a shared machine): the best rate of each.
fn throughputs_alternating(a: impl Fn() -> Results, b: impl Fn() -> Results, count: usize) -> (f64, f64) {
    let rate = |run: &dyn Fn() -> Results| {
        let t = Instant::now();
        black_box(run());
        count as f64 / t.elapsed().as_secs_f64()
    };
    (0..SAMPLES).map(|_| (rate(&a), rate(&b))).fold((0.0, 0.0), |(ba, bb), (ra, rb)| (ba.max(ra), bb.max(rb)))
}

fn bits(r: &Results) -> Vec<Option<[u64; 4]>> {
    r.iter().map(|y| y.as_ref().ok().map(|y| y.map(f64::to_bits))).collect()
}

fn main() {
    let (model, trs) = (preset3(), torus());
    let n = trs.len();
    let name = "ensemble_preset3_20s_1e-8";
    println!("# preset 3, 20 s, rtol = atol = 1e-8 ({}), {n} starts at rest over the torus, one thread", {
        Method::Auto.resolve(TOL).name()
    });
    let want = scalar(&model, &trs);
    let lanes = || solve_ensemble(&model, &trs, options());
    assert_eq!(bits(&lanes()), bits(&want), "the lanes must give the scalar solver's bits");
    assert!(want.iter().all(|r| r.is_ok()));
    let peer_results = peer(&model, &trs);
    assert!(peer_results.iter().all(|r| r.as_ref().is_ok_and(|y| y.iter().all(|v| v.is_finite()))));
    // Each comparison alternates the lanes' runs with the other's, so that its ratio is of the
    // same minutes.
    let (lanes_rate, scalar_rate) = throughputs_alternating(lanes, || scalar(&model, &trs), n);
    println!("{name}_scalar: {scalar_rate:.0} traj/s/core");
    println!("{name}_lanes: {lanes_rate:.0} traj/s/core");
    println!("{name}_lanes_over_scalar: {:.2} x", lanes_rate / scalar_rate);
    // At the same tolerance, not at equal error (DOP853's error there is larger than Vern9's).
    let (lanes_rate, peer_rate) = throughputs_alternating(lanes, || peer(&model, &trs), n);
    println!("{name}_ode_solvers_dop853: {peer_rate:.0} traj/s/core");
    println!("{name}_lanes_over_ode_solvers: {:.2} x", lanes_rate / peer_rate);
    // The baseline the lanes' target was set against: a sweep with our DOP853 (what the presets
    // name), trajectory by trajectory (see docs/performance.md, Measurement notes).
    let dop853 = SolverOptions { method: Method::Dop853, ..options() };
    let (lanes_rate, dop_rate) = throughputs_alternating(lanes, || scalar_with(&model, &trs, dop853), n);
    println!("{name}_scalar_dop853: {dop_rate:.0} traj/s/core");
    println!("{name}_lanes_over_scalar_dop853: {:.2} x", lanes_rate / dop_rate);
    println!("ensemble_lane_width: {} lanes", lane_width());
    for lanes in lane_widths() {
        let (rate, got) = throughput(|| solve_ensemble_with(&model, &trs, options(), lanes).unwrap(), n);
        assert_eq!(bits(&got), bits(&want));
        println!("{name}_lanes{lanes}: {rate:.0} traj/s/core");
    }
    cli_sweeps();
    let cli = Path::new(env!("CARGO_BIN_EXE_rotpend"));
    let this = std::env::current_exe().expect("the bench's own path");
    let mut clean = true;
    for (label, binary) in [("bench", this.as_path()), ("cli", cli)] {
        match out_of_line_simd_calls(binary) {
            Some(calls) => {
                println!("ensemble_simd_calls_out_of_line_{label}: {} calls", calls.len());
                for call in &calls {
                    eprintln!("  out of line in {}: {call}", binary.display());
                }
                clean &= calls.is_empty();
            }
            None => println!("# objdump not found: the out-of-line SIMD calls of {label} not counted"),
        }
    }
    assert!(clean, "SIMD code called out of line (listed above): see ARCHITECTURE.md, \"Code on SIMD lanes\"");
}

/// `rotpend sweep --preset 3` over a 64 × 64 grid of starts at rest on the torus (final states,
/// rtol = atol = 1e-8, one thread) with `auto` (the lanes) and with `dop853`, their runs
/// alternating: trajectories per second of the process's wall time, the best of each.
fn cli_sweeps() {
    let side = 64;
    let dir = std::env::temp_dir().join(format!("rotpend-ensemble-bench-{}", std::process::id()));
    let sweep = |integrator: &str| {
        let t = Instant::now();
        let status = Command::new(env!("CARGO_BIN_EXE_rotpend"))
            .args(["sweep", "--preset", "3", "--metric", "final-state", "--threads", "1"])
            .args([
                "--grid",
                &format!("initial.theta1=-pi:pi:{side}"),
                "--grid",
                &format!("initial.theta2=-pi:pi:{side}"),
            ])
            .args(["--set", "simulate.rtol=1e-8", "--set", "simulate.atol=1e-8"])
            .args(["--set", &format!("simulate.integrator=\"{integrator}\"")])
            .arg("--out")
            .arg(dir.join(integrator))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .expect("rotpend runs");
        assert!(status.success(), "rotpend sweep --set simulate.integrator={integrator} failed");
        (side * side) as f64 / t.elapsed().as_secs_f64()
    };
    let (mut auto, mut dop853) = (0.0f64, 0.0f64);
    for _ in 0..SAMPLES {
        auto = auto.max(sweep("auto"));
        dop853 = dop853.max(sweep("dop853"));
    }
    assert!(["auto", "dop853"].iter().all(|m| dir.join(m).join("sweep.csv").is_file()), "both sweeps wrote sweep.csv");
    std::fs::remove_dir_all(&dir).ok();
    let name = "ensemble_cli_sweep_preset3_64x64_1e-8";
    println!("{name}_auto: {auto:.0} traj/s/core");
    println!("{name}_dop853: {dop853:.0} traj/s/core");
    println!("{name}_auto_over_dop853: {:.2} x", auto / dop853);
}

/// The out-of-line calls in `binary` that code on lanes should never make, as `caller -> callee`
/// (see the module's documentation): calls of `core::core_arch` functions (the CPU-feature
/// probes aside), and calls of closures from pulp's dispatched functions. `None` where objdump
/// cannot be run.
fn out_of_line_simd_calls(binary: &Path) -> Option<Vec<String>> {
    let out = Command::new("objdump").args(["-dC", "--no-show-raw-insn"]).arg(binary).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut calls = BTreeSet::new();
    let mut function = "";
    for line in text.lines() {
        if let Some(name) = line.strip_suffix(">:").and_then(|l| l.split_once(" <")).map(|(_, name)| name) {
            function = name;
            continue;
        }
        let Some((_, callee)) = line.split_once("call").and_then(|(_, rest)| rest.split_once('<')) else { continue };
        let callee = callee.trim_end_matches('>');
        let intrinsic = callee.contains("core::core_arch") && !callee.contains("xgetbv") && !callee.contains("cpuid");
        let closure = callee.contains("closure") && function.contains("vectorize");
        // A fused multiply–add left to the runtime library's `fma` in code compiled with FMA.
        let fma = function.contains("vectorize") && (callee == "fma" || callee.starts_with("fma@"));
        if intrinsic || closure || fma {
            calls.insert(format!("{function} -> {callee}"));
        }
    }
    Some(calls.into_iter().collect())
}
