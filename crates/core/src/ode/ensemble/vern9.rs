//! Vern9 on lanes: the scalar solver's adaptive step (`solver.rs`, `step_adaptive`), stage loop
//! (`stages.rs`) and error norm, written once more for [`Lanes`], operation for operation.
//! The step-size controller's ratios are computed for all lanes at once (`controller.rs`, the
//! scalar controller's bits); what else is per trajectory and scalar in the solver (the
//! accept/reject logic, the end time, the step budget) stays scalar here, lane by lane.

use pulp::Simd;

use super::controller::LaneController;
use super::{LaneSystem, Lanes, MAX_LANES, Trajectory, scalar};
use crate::ode::controller::{Previous, StepController};
use crate::ode::methods::vern9::{ERROR, TABLEAU};
use crate::ode::{SolveError, Solver, SolverOptions};

/// Stages of a step, the closing evaluation `f(t + h, y_new)` included (as `Vern9::STAGES`).
const STAGES: usize = 17;

/// Stage storage on lanes: `k[i][n]` is component `n` of stage `i`.
type LaneStages<S, const N: usize> = [[Lanes<S>; N]; STAGES];

/// The scalar state of one lane: the solver's fields that are not vectors.
#[derive(Debug, Clone, Copy)]
struct Lane {
    /// The trajectory it integrates, if any.
    job: Option<usize>,
    t: f64,
    t_bound: f64,
    /// The next step to try (the solver's `h_next`, or the shrunk `h` after a rejection).
    h: f64,
    /// What the PI term keeps of the last accepted step.
    prev: Previous,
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
    prev: Previous::START,
    last_rejected: false,
    tries: 0,
    controller: StepController::VERN9,
};

/// Integrates every trajectory, a `Lanes` at a time (see the module `ensemble`).
#[inline(always)]
pub(super) fn solve<Sd: Simd, S: LaneSystem<N>, const N: usize>(
    simd: Sd,
    sys: &S,
    jobs: &[Trajectory<N>],
    options: &SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    let mut pool = Pool {
        sys,
        jobs,
        options,
        count: Lanes::<Sd>::COUNT,
        lanes: [IDLE; MAX_LANES],
        results: vec![Err(SolveError::Stopped { t: f64::NAN }); jobs.len()],
        next: 0,
        on_lanes: None,
    };
    let mut y = [Lanes::splat(simd, 0.0); N];
    let mut f = y;
    // The stages of a trial step, kept from one step to the next (each is written before it
    // is read).
    let mut k: LaneStages<Sd, N> = [[Lanes::splat(simd, 0.0); N]; STAGES];
    loop {
        let (h, ends) = pool.fill(&mut y, &mut f);
        if pool.lanes[..pool.count].iter().all(|l| l.job.is_none()) {
            return pool.results;
        }
        let (y_new, err, f_new) = trial(sys, &y, &f, Lanes::load(simd, &h), options.rtol, options.atol, &mut k);
        let accept = pool.settle(Trial { h, ends, err, y_new: &y_new, f_new: &f_new });
        for n in 0..N {
            y[n] = Lanes::select(&accept, y_new[n], y[n]);
            f[n] = Lanes::select(&accept, f_new[n], f[n]);
        }
    }
}

/// What the lanes keep of the trajectories outside the registers: each lane's scalar state,
/// the results so far, the next trajectory to load, and the controller on lanes.
struct Pool<'a, S, const N: usize> {
    sys: &'a S,
    jobs: &'a [Trajectory<N>],
    options: &'a SolverOptions,
    /// Lanes in use (`Lanes::COUNT`).
    count: usize,
    lanes: [Lane; MAX_LANES],
    results: Vec<Result<[f64; N], SolveError>>,
    next: usize,
    /// The controller of every lane (the same options give the same one) on lanes, once the
    /// first lane has started: `Some(None)` where it has no lane version.
    on_lanes: Option<Option<LaneController>>,
}

/// One trial step of every lane, as [`Pool::settle`] takes it.
struct Trial<'a, Sd: Simd, const N: usize> {
    /// Each lane's step size and whether it ends on the lane's bound.
    h: [f64; MAX_LANES],
    ends: [bool; MAX_LANES],
    /// The scaled error norms, the propagated solutions and their closing evaluations.
    err: Lanes<Sd>,
    y_new: &'a [Lanes<Sd>; N],
    f_new: &'a [Lanes<Sd>; N],
}

impl<S: LaneSystem<N>, const N: usize> Pool<'_, S, N> {
    /// Each lane's next step: a trajectory loaded (into `y`, `f`) where a lane is idle, the
    /// solver's checks and the clip to the end time; a lane that fails a check goes to the
    /// scalar solver. Returns each lane's step size and whether it ends on its bound.
    #[inline(always)]
    fn fill<Sd: Simd>(
        &mut self,
        y: &mut [Lanes<Sd>; N],
        f: &mut [Lanes<Sd>; N],
    ) -> ([f64; MAX_LANES], [bool; MAX_LANES]) {
        let mut h = [0.0; MAX_LANES];
        let mut ends = [false; MAX_LANES];
        for j in 0..self.count {
            loop {
                if self.lanes[j].job.is_none() {
                    if self.next == self.jobs.len() {
                        break;
                    }
                    self.next += 1;
                    self.load(j, self.next - 1, y, f);
                    continue;
                }
                match propose(&self.lanes[j], self.options) {
                    Some((h_try, on_bound)) => {
                        (h[j], ends[j]) = (h_try, on_bound);
                        break;
                    }
                    None => fall_back(self.sys, self.jobs, self.options, &mut self.lanes[j], &mut self.results),
                }
            }
        }
        (h, ends)
    }

    /// Starts trajectory `i` on lane `j`, or runs it on the scalar solver where it cannot start
    /// on lanes.
    #[inline(always)]
    fn load<Sd: Simd>(&mut self, j: usize, i: usize, y: &mut [Lanes<Sd>; N], f: &mut [Lanes<Sd>; N]) {
        match start(self.sys, &self.jobs[i], self.options) {
            Ok(Some((lane, f0))) => {
                match self.on_lanes {
                    None => self.on_lanes = Some(LaneController::new(lane.controller)),
                    Some(Some(c)) if c.controller() != lane.controller => self.on_lanes = Some(None),
                    _ => {}
                }
                self.lanes[j] = Lane { job: Some(i), ..lane };
                set(y, j, &self.jobs[i].y0);
                set(f, j, &f0);
            }
            Ok(None) => self.results[i] = scalar(self.sys, &self.jobs[i], self.options),
            Err(e) => self.results[i] = Err(e),
        }
    }

    /// Every lane's accept or reject of its trial step, with its next step size, as the
    /// solver's `step_adaptive`; a lane that ends is written to the results and freed. Returns
    /// 1.0 for each lane that takes its step (its state and closing evaluation become the new
    /// ones).
    #[inline(always)]
    fn settle<Sd: Simd>(&mut self, trial: Trial<'_, Sd, N>) -> [f64; MAX_LANES] {
        let Trial { h, ends, err: err_lanes, y_new, f_new } = trial;
        let err = err_lanes.to_array();
        let ratios = self.ratios(err_lanes);
        let (y_new_finite, f_new_finite) = (Lanes::finite_in_all(y_new), Lanes::finite_in_all(f_new));
        let mut accept = [0.0; MAX_LANES];
        for j in 0..self.count {
            let Some(i) = self.lanes[j].job else { continue };
            let finite = err[j].is_finite() && y_new_finite[j];
            let lane = &mut self.lanes[j];
            lane.tries += 1;
            if finite && err[j] <= 1.0 {
                if !f_new_finite[j] {
                    fall_back(self.sys, self.jobs, self.options, lane, &mut self.results);
                    continue;
                }
                let (h, err) = (h[j], err[j]);
                let (ratio, prev) = match &ratios {
                    Some((accepted, _, log2_err)) => (accepted[j], Previous::after(err, log2_err[j])),
                    None => lane.controller.accept(err, &lane.prev),
                };
                let mut h_new = h * ratio;
                if lane.last_rejected {
                    h_new = h_new.min(h);
                }
                lane.prev = prev;
                lane.last_rejected = false;
                lane.t = if ends[j] { lane.t_bound } else { lane.t + h };
                lane.h = h_new;
                accept[j] = 1.0;
                if ends[j] {
                    self.results[i] = Ok(get(y_new, j));
                    *lane = IDLE;
                }
            } else {
                let ratio = match &ratios {
                    Some((_, rejected, _)) if finite => rejected[j],
                    _ if finite => lane.controller.rejected(err[j]),
                    _ => 0.1,
                };
                lane.h = h[j] * ratio;
                lane.last_rejected = true;
                if !finite && lane.h <= lane.t.abs() * f64::EPSILON * 10.0 {
                    fall_back(self.sys, self.jobs, self.options, lane, &mut self.results);
                }
            }
        }
        accept
    }

    /// Every lane's step-size ratios at once (accepted, rejected, and the error's logarithm),
    /// where the controller runs on lanes. (A `match` rather than `Option::map`: a closure is
    /// compiled without the instruction set's features, and where it is not inlined, neither
    /// are the instructions it calls.)
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn ratios<Sd: Simd>(&self, err: Lanes<Sd>) -> Option<([f64; MAX_LANES], [f64; MAX_LANES], [f64; MAX_LANES])> {
        match self.on_lanes.flatten() {
            Some(c) => {
                let mut log2_err_prev = [0.0; MAX_LANES];
                for j in 0..self.count {
                    log2_err_prev[j] = self.lanes[j].prev.log2;
                }
                let r = c.ratios(err, Lanes::load(err.simd(), &log2_err_prev));
                Some((r.accepted.to_array(), r.rejected.to_array(), r.log2_err.to_array()))
            }
            None => None,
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
fn trial<Sd: Simd, S: LaneSystem<N>, const N: usize>(
    sys: &S,
    y: &[Lanes<Sd>; N],
    f: &[Lanes<Sd>; N],
    h: Lanes<Sd>,
    rtol: f64,
    atol: f64,
    k: &mut LaneStages<Sd, N>,
) -> ([Lanes<Sd>; N], Lanes<Sd>, [Lanes<Sd>; N]) {
    k[0] = *f;
    // `run_stages` without the closing stage: stages 1 … 15, then the solution from row 16.
    for (i, row) in ROWS.iter().enumerate().take(STAGES - 1).skip(1) {
        k[i] = sys.rhs_lanes(&combine(y, h, row, k));
    }
    let y_new = combine(y, h, &ROWS[STAGES - 1], k);
    let err = rms_error(h, y, &y_new, k, rtol, atol);
    let f_new = sys.rhs_lanes(&y_new);
    (y_new, err, f_new)
}

/// The nonzero weights of a row (of the tableau's `a`, or the error weights), in column order.
#[derive(Debug, Clone, Copy)]
struct Row {
    columns: [usize; STAGES],
    weights: [f64; STAGES],
    len: usize,
}

impl Row {
    /// The row of `w` without its zero weights.
    const fn of<const W: usize>(w: &[f64; W]) -> Row {
        let mut row = Row { columns: [0; STAGES], weights: [0.0; STAGES], len: 0 };
        let mut j = 0;
        while j < W {
            if w[j] != 0.0 {
                row.columns[row.len] = j;
                row.weights[row.len] = w[j];
                row.len += 1;
            }
            j += 1;
        }
        row
    }
}

/// Vern9's rows of `a`, zero weights left out (85 of them remain in rows 1 … 16).
const ROWS: [Row; STAGES] = {
    let mut rows = [Row::of(&[0.0]); STAGES];
    let mut i = 0;
    while i < STAGES {
        rows[i] = Row::of(&TABLEAU.a[i]);
        // `combine` starts each sum from the row's first weight.
        assert!(i == 0 || rows[i].len > 0, "a stage row without weights");
        i += 1;
    }
    rows
};

/// Vern9's error weights, zero weights left out.
const ERROR_ROW: Row = {
    let row = Row::of(&ERROR);
    assert!(row.len > 0, "error weights all zero");
    row
};

/// `stages::combine` on lanes: `y + h Σ_j w_j k_j` over the row's nonzero weights, in the
/// scalar loop's order (which skips zero weights too). A loop over the stages rather than each
/// stage written out: as fast (medians of fourteen alternating runs within 2 %), and the
/// right-hand side is compiled once instead of fifteen times.
#[inline(always)]
fn combine<Sd: Simd, const N: usize>(
    y: &[Lanes<Sd>; N],
    h: Lanes<Sd>,
    row: &Row,
    k: &LaneStages<Sd, N>,
) -> [Lanes<Sd>; N] {
    let simd = h.simd();
    // The sum starts from its first term, as the scalar loop's (every row has one: `ROWS`).
    let (first, w) = (row.columns[0], Lanes::splat(simd, row.weights[0]));
    let mut sum = k[first];
    for n in 0..N {
        sum[n] = w * sum[n];
    }
    for i in 1..row.len {
        let (j, w) = (row.columns[i], Lanes::splat(simd, row.weights[i]));
        for n in 0..N {
            sum[n] = w.mul_add(k[j][n], sum[n]);
        }
    }
    let mut out = *y;
    for n in 0..N {
        out[n] = h.mul_add(sum[n], out[n]);
    }
    out
}

/// `stages::rms_error` with Vern9's error weights, on lanes (each lane's own norm over its `N`
/// components).
#[inline(always)]
fn rms_error<Sd: Simd, const N: usize>(
    h: Lanes<Sd>,
    y0: &[Lanes<Sd>; N],
    y1: &[Lanes<Sd>; N],
    k: &LaneStages<Sd, N>,
    rtol: f64,
    atol: f64,
) -> Lanes<Sd> {
    let simd = h.simd();
    let zero = [Lanes::splat(simd, 0.0); N];
    let est = combine(&zero, h, &ERROR_ROW, k);
    let (rtol, atol) = (Lanes::splat(simd, rtol), Lanes::splat(simd, atol));
    let mut sum = Lanes::splat(simd, 0.0);
    for n in 0..N {
        // `max` is `f64::max` here: y0 is finite, and a lane whose y1 is not is rejected
        // whatever its error.
        let larger = y0[n].abs().max(y1[n].abs());
        let e = est[n] / (atol + rtol * larger);
        sum = sum + e * e;
    }
    (sum / Lanes::splat(simd, N as f64)).sqrt()
}

/// Lane `j` of a state on lanes.
#[inline(always)]
fn get<Sd: Simd, const N: usize>(v: &[Lanes<Sd>; N], j: usize) -> [f64; N] {
    let mut x = [0.0; N];
    for n in 0..N {
        x[n] = v[n].to_array()[j];
    }
    x
}

/// Sets lane `j` of a state on lanes.
#[inline(always)]
fn set<Sd: Simd, const N: usize>(v: &mut [Lanes<Sd>; N], j: usize, x: &[f64; N]) {
    for n in 0..N {
        let mut lanes = v[n].to_array();
        lanes[j] = x[n];
        v[n] = Lanes::load(v[n].simd(), &lanes);
    }
}
