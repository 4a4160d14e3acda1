//! Vern9 on lanes: the scalar solver's adaptive step (`solver.rs`, `step_adaptive`), stage loop
//! (`stages.rs`) and error norm, written once more for [`Lanes`], operation for operation.
//! Whatever is per trajectory and scalar in the solver (the step-size controller's powers, the
//! accept/reject logic, the end time) stays scalar here, lane by lane.

use super::{LaneSystem, Lanes, Trajectory, scalar};
use crate::ode::controller::{ERR_PREV_FLOOR, StepController};
use crate::ode::methods::vern9::{ERROR, TABLEAU};
use crate::ode::{SolveError, Solver, SolverOptions};

/// Stages of a step, the closing evaluation `f(t + h, y_new)` included (as `Vern9::STAGES`).
const STAGES: usize = 17;

/// Stage storage on lanes: `k[i][n]` is component `n` of stage `i`.
type LaneStages<const N: usize, const L: usize> = [[Lanes<L>; N]; STAGES];

/// The scalar state of one lane: the solver's fields that are not vectors.
#[derive(Debug, Clone, Copy)]
struct Lane {
    /// The trajectory it integrates, if any.
    job: Option<usize>,
    t: f64,
    t_bound: f64,
    /// The next step to try (the solver's `h_next`, or the shrunk `h` after a rejection).
    h: f64,
    err_prev: f64,
    last_rejected: bool,
    /// Accepted plus rejected steps.
    tries: u64,
    controller: StepController,
}

const IDLE: Lane = Lane {
    job: None,
    t: 0.0,
    t_bound: 0.0,
    h: 0.0,
    err_prev: ERR_PREV_FLOOR,
    last_rejected: false,
    tries: 0,
    controller: StepController::VERN9,
};

/// Integrates every trajectory, `L` at a time (see the module `ensemble`).
#[inline(always)]
pub(super) fn solve<S: LaneSystem<N>, const N: usize, const L: usize>(
    sys: &S,
    jobs: &[Trajectory<N>],
    options: &SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    let mut results: Vec<Result<[f64; N], SolveError>> = vec![Err(SolveError::Stopped { t: f64::NAN }); jobs.len()];
    let mut lanes = [IDLE; L];
    let mut y = [Lanes::<L>::splat(0.0); N];
    let mut f = y;
    let mut next = 0;
    let (rtol, atol) = (options.rtol, options.atol);
    loop {
        // Each lane's step: a trajectory loaded where a lane is idle, the solver's checks and
        // the clip to the end time; a lane that fails a check goes to the scalar solver.
        let mut h = [0.0; L];
        let mut ends = [false; L];
        for j in 0..L {
            loop {
                if lanes[j].job.is_none() {
                    if next == jobs.len() {
                        break;
                    }
                    next += 1;
                    let i = next - 1;
                    match start(sys, &jobs[i], options) {
                        Ok(Some((lane, f0))) => {
                            lanes[j] = Lane { job: Some(i), ..lane };
                            set(&mut y, j, &jobs[i].y0);
                            set(&mut f, j, &f0);
                        }
                        Ok(None) => results[i] = scalar(sys, &jobs[i], options),
                        Err(e) => results[i] = Err(e),
                    }
                    continue;
                }
                match propose(&lanes[j], options) {
                    Some((h_try, on_bound)) => {
                        (h[j], ends[j]) = (h_try, on_bound);
                        break;
                    }
                    None => fall_back(sys, jobs, options, &mut lanes[j], &mut results),
                }
            }
        }
        if lanes.iter().all(|l| l.job.is_none()) {
            return results;
        }
        let hv = Lanes(h);
        let (y_new, err, f_new) = trial(sys, &y, &f, hv, rtol, atol);
        for j in 0..L {
            let Some(i) = lanes[j].job else { continue };
            let y_j = get(&y_new, j);
            let finite = err.0[j].is_finite() && y_j.iter().all(|v| v.is_finite());
            let lane = &mut lanes[j];
            lane.tries += 1;
            if finite && err.0[j] <= 1.0 {
                let f_j = get(&f_new, j);
                if !f_j.iter().all(|v| v.is_finite()) {
                    fall_back(sys, jobs, options, lane, &mut results);
                    continue;
                }
                let (h, err) = (h[j], err.0[j]);
                let mut h_new = h * lane.controller.accepted(err, lane.err_prev);
                if lane.last_rejected {
                    h_new = h_new.min(h);
                }
                lane.err_prev = err.max(ERR_PREV_FLOOR);
                lane.last_rejected = false;
                lane.t = if ends[j] { lane.t_bound } else { lane.t + h };
                lane.h = h_new;
                set(&mut y, j, &y_j);
                set(&mut f, j, &f_j);
                if ends[j] {
                    results[i] = Ok(y_j);
                    *lane = IDLE;
                }
            } else {
                lane.h = h[j] * if finite { lane.controller.rejected(err.0[j]) } else { 0.1 };
                lane.last_rejected = true;
                if !finite && lane.h <= lane.t.abs() * f64::EPSILON * 10.0 {
                    fall_back(sys, jobs, options, lane, &mut results);
                }
            }
        }
    }
}

/// A lane at the start of `job` and `f(t0, y0)`, from the solver's own constructor (its checks,
/// `f(t0, y0)` and first step); `None` if the trajectory ends where it starts or is not adaptive.
fn start<S: LaneSystem<N>, const N: usize>(
    sys: &S,
    job: &Trajectory<N>,
    options: &SolverOptions,
) -> Result<Option<(Lane, [f64; N])>, SolveError> {
    let solver = Solver::new(sys, job.t0, job.y0, job.t_end, *options)?;
    Ok(match solver.adaptive_start() {
        Some((controller, h, f0)) if job.t_end > job.t0 => {
            let lane = Lane { job: None, t: job.t0, t_bound: job.t_end, h, controller, ..IDLE };
            Some((lane, f0))
        }
        _ => None,
    })
}

/// The solver's `check_budget`, `clip_to_bound` and step-size underflow check for the lane's
/// next step: `Some((h, ends_on_bound))`, or `None` where the solver would stop with an error.
#[inline(always)]
fn propose(lane: &Lane, options: &SolverOptions) -> Option<(f64, bool)> {
    if lane.tries >= options.max_steps {
        return None;
    }
    let h = lane.h.min(options.h_max);
    let remaining = lane.t_bound - lane.t;
    let (h, ends) = if lane.t + 1.01 * h >= lane.t_bound { (remaining, true) } else { (h, false) };
    if 0.1 * h.abs() <= lane.t.abs() * f64::EPSILON || h <= f64::MIN_POSITIVE {
        return None;
    }
    Some((h, ends))
}

/// Hands the lane's trajectory to the scalar solver (which reaches the same point and stops
/// there with its error, or goes on) and frees the lane.
fn fall_back<S: LaneSystem<N>, const N: usize>(
    sys: &S,
    jobs: &[Trajectory<N>],
    options: &SolverOptions,
    lane: &mut Lane,
    results: &mut [Result<[f64; N], SolveError>],
) {
    if let Some(i) = lane.job {
        results[i] = scalar(sys, &jobs[i], options);
    }
    *lane = IDLE;
}

/// One trial step of every lane: the propagated solution, the scaled error norm and the closing
/// evaluation `f(y_new)` (used where the step is accepted).
#[inline(always)]
fn trial<S: LaneSystem<N>, const N: usize, const L: usize>(
    sys: &S,
    y: &[Lanes<L>; N],
    f: &[Lanes<L>; N],
    h: Lanes<L>,
    rtol: f64,
    atol: f64,
) -> ([Lanes<L>; N], Lanes<L>, [Lanes<L>; N]) {
    let mut k: LaneStages<N, L> = [[Lanes::splat(0.0); N]; STAGES];
    k[0] = *f;
    // `run_stages` without the closing stage: stages 1 … 15, then the solution from row 16.
    // A loop, not the stages written out: unrolled, the 15 stages × lane widths × instruction
    // sets took the compiler over 15 minutes per crate that uses the ensemble.
    for i in 1..STAGES - 1 {
        let y_stage = combine(y, h, &TABLEAU.a[i], &k);
        k[i] = sys.rhs_lanes(&y_stage);
    }
    let y_new = combine(y, h, &TABLEAU.a[STAGES - 1], &k);
    let err = rms_error(h, y, &y_new, &k, rtol, atol);
    let f_new = sys.rhs_lanes(&y_new);
    (y_new, err, f_new)
}

/// `stages::combine` on lanes: `y + h Σ_j w_j k_j`, zero weights skipped.
#[inline(always)]
fn combine<const N: usize, const L: usize, const W: usize>(
    y: &[Lanes<L>; N],
    h: Lanes<L>,
    w: &[f64; W],
    k: &LaneStages<N, L>,
) -> [Lanes<L>; N] {
    let mut sum = [Lanes::splat(0.0); N];
    for (j, &wj) in w.iter().enumerate() {
        if wj != 0.0 {
            for n in 0..N {
                sum[n] = sum[n] + Lanes::splat(wj) * k[j][n];
            }
        }
    }
    let mut out = *y;
    for n in 0..N {
        out[n] = out[n] + h * sum[n];
    }
    out
}

/// `stages::rms_error` with Vern9's error weights, on lanes (each lane's own norm over its `N`
/// components).
#[inline(always)]
fn rms_error<const N: usize, const L: usize>(
    h: Lanes<L>,
    y0: &[Lanes<L>; N],
    y1: &[Lanes<L>; N],
    k: &LaneStages<N, L>,
    rtol: f64,
    atol: f64,
) -> Lanes<L> {
    let zero = [Lanes::splat(0.0); N];
    let est = combine(&zero, h, &ERROR, k);
    let (rtol, atol) = (Lanes::splat(rtol), Lanes::splat(atol));
    let mut sum = Lanes::splat(0.0);
    for n in 0..N {
        let larger = y0[n].map(f64::abs).zip(y1[n].map(f64::abs), f64::max);
        let e = est[n] / (atol + rtol * larger);
        sum = sum + e * e;
    }
    (sum / Lanes::splat(N as f64)).map(f64::sqrt)
}

/// Lane `j` of a state on lanes.
#[inline(always)]
fn get<const N: usize, const L: usize>(v: &[Lanes<L>; N], j: usize) -> [f64; N] {
    std::array::from_fn(|n| v[n].0[j])
}

/// Sets lane `j` of a state on lanes.
#[inline(always)]
fn set<const N: usize, const L: usize>(v: &mut [Lanes<L>; N], j: usize, x: &[f64; N]) {
    for n in 0..N {
        v[n].0[j] = x[n];
    }
}
