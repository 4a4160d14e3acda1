//! Speed of the physics core: `cargo bench`.
//!
//! Before divan's timings, one run prints, on one machine, every figure of docs/performance.md's
//! integrator table as a `NAME: VALUE UNIT` line: preset 3 (Ω = π, no friction, start
//! (π/3, π/2) at rest) over 20 s, final state only, for each method and tolerance 1e-6 … 1e-12,
//! the time and the final error against a tight reference; the `ode_solvers` crate's DOP853 on
//! the same problem; scipy's `solve_ivp` DOP853 with a numpy right-hand side
//! (`benches/scipy_peer.py`) when `python3` with scipy is on the PATH; and the step-size
//! controller study (β of the PI controller) on presets 3 and 7. Errors are the largest
//! absolute difference over the four state components (rad and rad/s).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;
use std::hint::black_box;
use std::process::Command;
use std::time::Instant;

use divan::Bencher;
use rotpend_core::model::{Model, ModelParams, State};
use rotpend_core::ode::controller::StepController;
use rotpend_core::ode::{DispatchedRhs, Method, Solver, SolverOptions, SolverStats};
use rotpend_core::simulate::{RunSpec, simulate};

const T_END: f64 = 20.0;
const TOL: f64 = 1e-10;
/// The tolerances of the table (rtol = atol).
const TOLS: [f64; 4] = [1e-6, 1e-8, 1e-10, 1e-12];
/// The methods of the table.
const METHODS: [Method; 5] = [Method::Dopri5, Method::Dop853, Method::Vern7, Method::Vern9, Method::Auto];
/// The reference: Vern9 at this tolerance (its distance to DOP853 at the same tolerance is
/// printed as `reference_spread`, the floor below which errors mean nothing).
const REFERENCE_TOL: f64 = 1e-15;
/// Timed runs per figure (the median is printed).
const SAMPLES: usize = 31;
/// The finer grid of tolerances, 1e-3 … 1e-13 in half decades, on which the comparisons at
/// equal error look for the fastest of our runs (and `auto`'s rule is checked).
const GRID: [f64; 21] = [
    1e-3, 3.16e-4, 1e-4, 3.16e-5, 1e-5, 3.16e-6, 1e-6, 3.16e-7, 1e-7, 3.16e-8, 1e-8, 3.16e-9, 1e-9, 3.16e-10, 1e-10,
    3.16e-11, 1e-11, 3.16e-12, 1e-12, 3.16e-13, 1e-13,
];
/// Quarter decades from 1e-4 to 1e-13 for Vern7 and Vern9 (those between [`GRID`]'s half
/// decades), added to its runs where the comparisons at equal error look for our fastest run:
/// the loosest tolerance whose error is at most the peer's is what a user who wants that error
/// would choose.
const FINE_GRID_DECADES: (i32, i32) = (4, 13);
/// How many of our runs at equal error (one per method, ranked by grid time) are timed again
/// beside the peer; the fastest of them is the figure. The grid's single timings are noisy
/// enough that its first pick is often not the fastest.
const CANDIDATES: usize = 3;
/// The adaptive methods on the grid.
const GRID_METHODS: [Method; 4] = [Method::Dopri5, Method::Dop853, Method::Vern7, Method::Vern9];

fn model(pole_rate: f64) -> Model {
    ModelParams { pole_rate, ..ModelParams::default() }.validate().unwrap()
}

fn preset3() -> Model {
    model(PI)
}

fn start() -> [f64; 4] {
    State { theta1: PI / 3.0, theta2: PI / 2.0, theta1_dot: 0.0, theta2_dot: 0.0 }.to_array()
}

fn solve(model: &Model, method: Method, tol: f64, controller: Option<StepController>) -> ([f64; 4], SolverStats) {
    let opts = SolverOptions { method, rtol: tol, atol: tol, controller, ..Default::default() };
    let mut s = Solver::new(model, 0.0, start(), T_END, opts).unwrap();
    let y = s.advance_to(T_END).unwrap();
    (y, s.stats())
}

fn ours(tol: f64) -> ([f64; 4], SolverStats) {
    solve(&preset3(), Method::Dop853, tol, None)
}

/// Our right-hand side for the peer, compiled with FMA as our solver's (`DispatchedRhs`).
struct Peer(DispatchedRhs<Model>);
impl ode_solvers::System<f64, ode_solvers::Vector4<f64>> for Peer {
    fn system(&self, t: f64, y: &ode_solvers::Vector4<f64>, dy: &mut ode_solvers::Vector4<f64>) {
        let f = self.0.rhs(t, &[y[0], y[1], y[2], y[3]]);
        *dy = ode_solvers::Vector4::new(f[0], f[1], f[2], f[3]);
    }
}

/// `ode_solvers`' DOP853 with Hairer's constants (safety 0.9, β = 0, ratio in [0.333, 6]).
fn peer(tol: f64) -> ([f64; 4], ode_solvers::dop_shared::Stats) {
    let y0 = start();
    let mut s = ode_solvers::Dop853::from_param(
        Peer(DispatchedRhs::new(preset3())),
        0.0,
        T_END,
        0.0,
        ode_solvers::Vector4::new(y0[0], y0[1], y0[2], y0[3]),
        tol,
        tol,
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

/// Median wall time of one call, s.
fn median_time(f: impl FnMut()) -> f64 {
    median_time_of(SAMPLES, f)
}

fn median_time_of(samples: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut times: Vec<f64> = (0..samples)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[samples / 2]
}

fn max_abs_diff(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// One timed configuration.
struct Figure {
    label: String,
    method: Method,
    tol: f64,
    time_s: f64,
    error: f64,
}

/// Median wall times of two calls timed alternately, s: a ratio of the two stays fair when the
/// machine's load changes during the run.
fn median_times_interleaved(mut a: impl FnMut(), mut b: impl FnMut()) -> (f64, f64) {
    a();
    b();
    let time = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let (mut ta, mut tb): (Vec<f64>, Vec<f64>) = (0..SAMPLES).map(|_| (time(&mut a), time(&mut b))).unzip();
    ta.sort_by(f64::total_cmp);
    tb.sort_by(f64::total_cmp);
    (ta[SAMPLES / 2], tb[SAMPLES / 2])
}

fn print_run(prefix: &str, time_s: f64, error: f64, stats: Option<SolverStats>) {
    println!("{prefix}_time: {:.1} us", time_s * 1e6);
    println!("{prefix}_error: {error:.2e} state_maxabs");
    if let Some(st) = stats {
        println!("{prefix}_rhs_evals: {} evals", st.rhs_evals);
        println!("{prefix}_rejected: {} of {} steps", st.rejected, st.steps + st.rejected);
    }
}

/// Each method's run at its loosest tolerance whose final error is at most `error` (what a user
/// who wants that error would choose, and that method's cheapest such run), the [`CANDIDATES`]
/// fastest of them by grid time, fastest first. The runs are chosen by tolerance and only then
/// ranked by time: ranking all runs by their single grid timings let one slow minute drop the
/// right run (see docs/performance.md, Measurement notes).
fn fastest_within(ours: &[Figure], error: f64) -> Vec<&Figure> {
    let mut picks: Vec<&Figure> = GRID_METHODS
        .iter()
        .filter_map(|&method| {
            ours.iter().filter(|f| f.method == method && f.error <= error).max_by(|a, b| a.tol.total_cmp(&b.tol))
        })
        .collect();
    picks.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    picks.truncate(CANDIDATES);
    picks
}

/// Vern7 and Vern9 on [`FINE_GRID_DECADES`]' quarter decades (median of 11 runs each).
fn fine_grid(m: &Model, reference: &[f64; 4]) -> Vec<Figure> {
    let (from, to) = FINE_GRID_DECADES;
    let mut ours = Vec::new();
    for method in [Method::Vern7, Method::Vern9] {
        // The odd quarters: the even ones are `GRID`'s half decades, already run.
        for quarter in (4 * from..=4 * to).filter(|q| q % 2 == 1) {
            let tol = 10f64.powf(-quarter as f64 / 4.0);
            let (y, _) = solve(m, method, tol, None);
            let time_s = median_time_of(11, || {
                black_box(solve(m, method, tol, None));
            });
            let error = max_abs_diff(&y, reference);
            ours.push(Figure { label: format!("{} at {tol:.2e}", method.name()), method, tol, time_s, error });
        }
    }
    ours
}

fn compare() {
    let m3 = preset3();
    let (reference, _) = solve(&m3, Method::Vern9, REFERENCE_TOL, None);
    let (dop_ref, _) = solve(&m3, Method::Dop853, REFERENCE_TOL, None);
    println!("# preset 3 (Ω = π), 20 s, final state; reference Vern9 at rtol = atol = {REFERENCE_TOL:e}");
    println!("reference_spread: {:.2e} state_maxabs", max_abs_diff(&reference, &dop_ref));

    let mut figures = Vec::new();
    for method in METHODS {
        for tol in TOLS {
            let (y, st) = solve(&m3, method, tol, None);
            let time_s = median_time(|| {
                black_box(solve(&m3, method, tol, None));
            });
            let error = max_abs_diff(&y, &reference);
            let resolved = method.resolve(tol).name();
            let name = if method == Method::Auto { format!("auto({resolved})") } else { resolved.to_string() };
            print_run(&format!("preset3_20s_{}_{tol:.0e}", method.name()), time_s, error, Some(st));
            figures.push((name, tol, time_s, error, st));
        }
    }
    let mut ours = grid(&m3, &reference);
    ours.extend(fine_grid(&m3, &reference));

    println!("# ode_solvers 0.6 DOP853 on the same problem");
    let mut peer_rows = Vec::new();
    for tol in TOLS {
        let (y, sp) = peer(tol);
        let run_peer = || {
            black_box(peer(tol));
        };
        let (t_ours, time_s) = median_times_interleaved(
            || {
                black_box(solve(&m3, Method::Dop853, tol, None));
            },
            run_peer,
        );
        let error = max_abs_diff(&y, &reference);
        print_run(&format!("preset3_20s_ode_solvers_dop853_{tol:.0e}"), time_s, error, None);
        println!("preset3_20s_ode_solvers_dop853_{tol:.0e}_rhs_evals: {} evals", sp.num_eval);
        println!("preset3_20s_dop853_over_ode_solvers_{tol:.0e}_ratio: {:.2} x", t_ours / time_s);
        // Each candidate timed again, alternating with the peer; the fastest is timed once more
        // (so that picking the least of noisy ratios does not flatter the figure), and that
        // ratio is the figure.
        let against_peer = |best: &Figure| {
            let (method, best_tol) = (best.method, best.tol);
            median_times_interleaved(
                || {
                    black_box(solve(&m3, method, best_tol, None));
                },
                run_peer,
            )
        };
        let timed = fastest_within(&ours, error).into_iter().map(|best| {
            let (t_best, t_peer) = against_peer(best);
            (best, t_best / t_peer)
        });
        if let Some((best, _)) = timed.min_by(|a, b| a.1.total_cmp(&b.1)) {
            let (t_best, t_peer) = against_peer(best);
            println!("preset3_20s_best_over_ode_solvers_{tol:.0e}_ratio: {:.2} x", t_best / t_peer);
            println!(
                "# ode_solvers at {tol:.0e}: error {error:.2e}; fastest of ours with error ≤ that: {} ({:.2e})",
                best.label, best.error
            );
            peer_rows.push((tol, t_peer, error, best.label.clone(), t_best / t_peer));
        }
    }

    let scipy = scipy_compare(&m3, &ours);
    print_table(&figures, &peer_rows, &scipy);
    controller_study();
}

/// Every adaptive method at every tolerance of [`GRID`] (median of 11 runs each), and, for each
/// tolerance, which method run at that tolerance is fastest among those whose final error is at
/// most DOP853's there: the measurement behind `Method::Auto`'s rule.
fn grid(m: &Model, reference: &[f64; 4]) -> Vec<Figure> {
    let mut ours = Vec::new();
    for method in GRID_METHODS {
        for tol in GRID {
            let (y, _) = solve(m, method, tol, None);
            let time_s = median_time_of(11, || {
                black_box(solve(m, method, tol, None));
            });
            let error = max_abs_diff(&y, reference);
            ours.push(Figure { label: format!("{} at {tol:.1e}", method.name()), method, tol, time_s, error });
        }
    }
    println!("# grid: at each tolerance, the fastest method whose final error is at most DOP853's there");
    println!("# (auto's rule: {})", auto_rule());
    let n = GRID.len();
    for (i, tol) in GRID.iter().enumerate() {
        let at_tol: Vec<&Figure> = (0..GRID_METHODS.len()).map(|m| &ours[m * n + i]).collect();
        let target = ours[n + i].error;
        let best = at_tol.iter().filter(|f| f.error <= target).min_by(|a, b| a.time_s.total_cmp(&b.time_s)).unwrap();
        let row: Vec<String> =
            at_tol.iter().map(|f| format!("{} {:.0} µs {:.1e}", f.label, f.time_s * 1e6, f.error)).collect();
        println!(
            "# {tol:.1e}: fastest {}; auto runs {}; [{}]",
            best.label,
            Method::Auto.resolve(*tol).name(),
            row.join(", ")
        );
    }
    ours
}

fn auto_rule() -> String {
    use rotpend_core::ode::{AUTO_VERN7_MAX_RTOL, AUTO_VERN9_MAX_RTOL};
    format!("vern9 up to rtol {AUTO_VERN9_MAX_RTOL:e}, vern7 up to {AUTO_VERN7_MAX_RTOL:e}, dop853 above")
}

/// How many times each tolerance alternates one scipy run with a median of our runs.
const SCIPY_ALTERNATIONS: usize = 7;

/// Our runs in each of those medians.
const SCIPY_OURS_SAMPLES: usize = 11;

/// scipy's DOP853 at one tolerance against the fastest of ours at equal or better final error.
struct ScipyRow {
    tol: f64,
    /// Median of scipy's [`SCIPY_ALTERNATIONS`] timed runs, s.
    secs: f64,
    error: f64,
    /// The fastest of ours at ≤ `error` and scipy's time over its time (both medians of the
    /// same alternating runs), if any of ours reaches that error.
    best: Option<(String, f64)>,
}

/// `benches/scipy_peer.py --serve`: one scipy run per tolerance written to its stdin.
struct ScipyPeer {
    child: std::process::Child,
    input: std::process::ChildStdin,
    output: std::io::BufReader<std::process::ChildStdout>,
}

impl ScipyPeer {
    /// `(seconds, evaluations, final state)` of one `solve_ivp` run at `tol`.
    fn run(&mut self, tol: f64) -> Result<(f64, u64, [f64; 4]), String> {
        use std::io::{BufRead, Write};
        writeln!(self.input, "{tol:e}").map_err(|e| e.to_string())?;
        let mut line = String::new();
        self.output.read_line(&mut line).map_err(|e| e.to_string())?;
        let v: Vec<f64> = line.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        if v.len() != 7 {
            return Err(format!("unexpected answer {line:?}"));
        }
        Ok((v[1], v[2] as u64, [v[3], v[4], v[5], v[6]]))
    }
}

impl Drop for ScipyPeer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `benches/scipy_peer.py` on preset 3, or `None` (with a line saying why) when python3
/// with scipy is not available.
fn start_scipy(m: &Model) -> Option<ScipyPeer> {
    use std::process::Stdio;
    let has_scipy = Command::new("python3").args(["-c", "import scipy"]).output().is_ok_and(|o| o.status.success());
    if !has_scipy {
        println!("scipy_dop853: skipped (python3 with scipy not found)");
        return None;
    }
    let p = m.params();
    let (l1, l2) = (p.link1, p.link2);
    // The model's constants (docs/physics.md §4), as `Model::from_valid` computes them.
    let constants = [
        l1.m * l1.a * l1.a + l2.m * l1.l * l1.l + l1.j,
        l2.m * l2.a * l2.a + l2.j,
        l2.m * l1.l * l2.a,
        (l1.m * l1.a + l2.m * l1.l) * p.g,
        l2.m * l2.a * p.g,
        l1.axial,
        l2.axial,
        p.pole_rate * p.pole_rate,
    ];
    let mut cmd = Command::new("python3");
    cmd.arg(concat!(env!("CARGO_MANIFEST_DIR"), "/benches/scipy_peer.py")).arg("--constants");
    cmd.args(constants.iter().map(|c| format!("{c:e}")));
    cmd.arg("--y0").args(start().iter().map(|v| format!("{v:e}")));
    cmd.args(["--t-end", &T_END.to_string(), "--serve"]);
    cmd.stdin(Stdio::piped()).stdout(Stdio::piped());
    let mut child = match cmd.spawn() {
        Ok(child) => child,
        Err(e) => {
            println!("scipy_dop853: failed ({e})");
            return None;
        }
    };
    let (input, output) = (child.stdin.take()?, child.stdout.take()?);
    Some(ScipyPeer { child, input, output: std::io::BufReader::new(output) })
}

/// scipy's DOP853 at each of [`TOLS`] against the fastest of `ours` at equal or better final
/// error: after one untimed run (its error picks our candidates, the fastest of which by a
/// median of our runs is the one compared), [`SCIPY_ALTERNATIONS`] times one scipy run then a
/// median of [`SCIPY_OURS_SAMPLES`] of ours, so that both are timed in the same minutes of a
/// shared machine; the figure is the ratio of the two medians.
fn scipy_compare(m: &Model, ours: &[Figure]) -> Option<Vec<ScipyRow>> {
    let mut scipy = start_scipy(m)?;
    println!(
        "# scipy solve_ivp DOP853, numpy right-hand side: median of {SCIPY_ALTERNATIONS} runs, \
         each followed by a median of {SCIPY_OURS_SAMPLES} of ours"
    );
    scipy_rows(m, ours, &mut scipy).map_err(|e| println!("scipy_dop853: failed ({e})")).ok()
}

/// The rows of [`scipy_compare`], printing each figure as it comes.
fn scipy_rows(m: &Model, ours: &[Figure], scipy: &mut ScipyPeer) -> Result<Vec<ScipyRow>, String> {
    let (reference, _) = solve(m, Method::Vern9, REFERENCE_TOL, None);
    let time_ours = |best: &Figure| {
        median_time_of(SCIPY_OURS_SAMPLES, || {
            black_box(solve(m, best.method, best.tol, None));
        })
    };
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut rows = Vec::new();
    for tol in TOLS {
        let (_, nfev, y) = scipy.run(tol)?;
        let error = max_abs_diff(&y, &reference);
        let best = fastest_within(ours, error)
            .into_iter()
            .map(|f| (f, time_ours(f)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(f, _)| f);
        let mut scipy_times = Vec::new();
        let mut our_times = Vec::new();
        for _ in 0..SCIPY_ALTERNATIONS {
            scipy_times.push(scipy.run(tol)?.0);
            our_times.extend(best.map(time_ours));
        }
        let secs = median(scipy_times);
        print_run(&format!("scipy_dop853_{tol:.0e}"), secs, error, None);
        println!("scipy_dop853_{tol:.0e}_rhs_evals: {nfev} evals");
        let best = best.map(|f| {
            let speedup = secs / median(our_times);
            println!("scipy_dop853_{tol:.0e}_over_best_speedup: {speedup:.0} x");
            (f.label.clone(), speedup)
        });
        rows.push(ScipyRow { tol, secs, error, best });
    }
    Ok(rows)
}

fn print_table(
    figures: &[(String, f64, f64, f64, SolverStats)],
    peer_rows: &[(f64, f64, f64, String, f64)],
    scipy: &Option<Vec<ScipyRow>>,
) {
    println!("# table (markdown)");
    println!("# | method | tol | time (µs) | final error | RHS evals | rejected/all steps |");
    println!("# |---|---|---|---|---|---|");
    for (name, tol, time_s, error, st) in figures {
        println!(
            "# | {name} | {tol:.0e} | {:.0} | {error:.1e} | {} | {}/{} |",
            time_s * 1e6,
            st.rhs_evals,
            st.rejected,
            st.steps + st.rejected
        );
    }
    for (tol, time_s, error, best, ratio) in peer_rows {
        println!(
            "# | ode_solvers dop853 | {tol:.0e} | {:.0} | {error:.1e} | fastest of ours at ≤ that error: {best}, {ratio:.2}× the time | |",
            time_s * 1e6
        );
    }
    for row in scipy.iter().flatten() {
        let line = match &row.best {
            Some((label, speedup)) => format!("fastest of ours at ≤ that error: {label}, {speedup:.0}× faster"),
            None => "none of ours reaches that error".to_string(),
        };
        println!(
            "# | scipy DOP853 (numpy RHS) | {:.0e} | {:.0} | {:.1e} | {line} | |",
            row.tol,
            row.secs * 1e6,
            row.error
        );
    }
}

/// Accepted and rejected steps, time and error of the I controller (β = 0) against the PI
/// controller (Gustafsson 1991; Söderlind 2002) on the chaotic presets 3 (Ω = π) and 7 (Ω = 2π)
/// at rtol = atol = 1e-8 and 1e-10. In `StepController`'s (Hairer's) form the exponent of the
/// error is `α − 0.75 β` and that of the previous error `β`; Gustafsson's gains
/// `k_I = 0.3/k, k_P = 0.4/k` (k = estimator order + 1 = 1/α) are β = 0.4 α. β must stay below
/// α/1.75, or a run of tiny errors shrinks the step. Since the errors differ, each run's time is
/// also given at the error of the β = 0 run, scaled by `(error/error₀)^(1/order)` (the work of a
/// method of order p grows as error^(−1/p)).
fn controller_study() {
    println!("# step-size controller: β of the PI controller (0 = I controller)");
    let methods = [
        (Method::Dopri5, StepController::DOPRI5),
        (Method::Dop853, StepController::DOP853),
        (Method::Vern7, StepController::VERN7),
        (Method::Vern9, StepController::VERN9),
    ];
    for (preset, pole_rate) in [(3, PI), (7, 2.0 * PI)] {
        let m = model(pole_rate);
        let (reference, _) = solve(&m, Method::Vern9, REFERENCE_TOL, None);
        for (method, default) in methods {
            for tol in [1e-8, 1e-10] {
                let mut base = None;
                for beta in [0.0, 0.04, 0.4 * default.alpha] {
                    let c = Some(StepController { beta, ..default });
                    let (y, st) = solve(&m, method, tol, c);
                    let time_s = median_time(|| {
                        black_box(solve(&m, method, tol, c));
                    });
                    let error = max_abs_diff(&y, &reference);
                    let tag = if (beta - default.beta).abs() < 1e-12 { "_default" } else { "" };
                    let prefix = format!("controller_preset{preset}_{}_{tol:.0e}_beta{beta:.3}{tag}", method.name());
                    print_run(&prefix, time_s, error, Some(st));
                    let (t0, e0) = *base.get_or_insert((time_s, error));
                    let at_equal = time_s * (error / e0).powf(1.0 / method.order() as f64);
                    println!("{prefix}_time_at_beta0_error: {:.1} us ({:.2} x beta0)", at_equal * 1e6, at_equal / t0);
                }
            }
        }
    }
}

fn main() {
    compare();
    divan::main();
}

/// One evaluation of the right-hand side (4-state model), compiled with FMA as the solver's
/// (`DispatchedRhs`; the call into it included).
#[divan::bench]
fn rhs(bencher: Bencher) {
    let model = DispatchedRhs::new(preset3());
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

/// Preset 3 over 20 s with Vern9 at 1e-10, final state only.
#[divan::bench]
fn vern9_preset3_20s() -> [f64; 4] {
    solve(&preset3(), Method::Vern9, TOL, None).0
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

/// Both angles' sine and cosine with rotpend's kernel, compiled with FMA as in the solver
/// (`sin_cos2_dispatched`, the call into it included; inlined there, it is not a call).
#[divan::bench]
fn sin_cos_inline(bencher: Bencher) {
    let y = start();
    bencher.bench_local(|| {
        let y = black_box(&y);
        rotpend_core::trig::sin_cos2_dispatched(y[0], y[1])
    });
}
