//! The pull-style solver: `step`, `advance_to`, `interpolate`.

use super::controller::{Previous, StepController};
use super::dense::DenseSegment;
use super::methods::{Scheme, with_scheme};
use super::stages::{MAX_STAGES, Stages};
use super::{Method, OdeSystem, SolveError, SolverOptions, SolverStats, dispatch};
use crate::arith::{self, InRounding, Rounding};

/// How the steps are sized.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepRule {
    /// A fixed step, s.
    Fixed(f64),
    /// Adaptive, by the method's error estimate and this controller.
    Adaptive(StepController),
}

/// Integrates `y' = f(t, y)` forward from `t0` to at most `t_bound`, one accepted step at a time.
///
/// Steps are never shortened to hit output times: [`Solver::advance_to`] steps past the requested
/// time and interpolates with the method's dense output. Only the final step is shortened, to end
/// exactly on `t_bound`.
///
/// ```
/// use rotpend_core::ode::{OdeSystem, Solver, SolverOptions};
/// struct Decay;
/// impl OdeSystem<1> for Decay {
///     fn rhs(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] { [-y[0]] }
/// }
/// let mut solver = Solver::new(Decay, 0.0, [1.0], 2.0, SolverOptions::default()).unwrap();
/// let y = solver.advance_to(1.0).unwrap();
/// assert!((y[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Solver<S, const N: usize> {
    system: S,
    options: SolverOptions,
    /// The method run (`options.method` with `Auto` resolved).
    method: Method,
    rule: StepRule,
    t_bound: f64,
    /// Current time and state, and `f(t, y)`.
    t: f64,
    y: [f64; N],
    f: [f64; N],
    /// Proposed size of the next step.
    h_next: f64,
    /// The last accepted step: its start, start state and size.
    t_prev: f64,
    y_prev: [f64; N],
    h_last: f64,
    /// Stages of the last accepted step (`k[0]` at its start).
    k: Stages<N>,
    dense: Option<DenseSegment<N>>,
    /// What the PI term keeps of the last accepted step.
    prev: Previous,
    last_rejected: bool,
    stats: SolverStats,
}

impl<S: OdeSystem<N>, const N: usize> Solver<S, N> {
    /// A solver at `(t0, y0)` that will not step past `t_bound` (which may be `f64::INFINITY`).
    pub fn new(system: S, t0: f64, y0: [f64; N], t_bound: f64, options: SolverOptions) -> Result<Self, SolveError> {
        options.validate()?;
        if !t0.is_finite() || y0.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite { t: t0, h: 0.0 });
        }
        if t_bound.is_nan() || t_bound < t0 {
            return Err(SolveError::OutOfRange { t: t_bound, t_min: t0, t_max: f64::INFINITY });
        }
        let method = options.method.resolve(options.rtol);
        let rule = match (with_scheme!(method, M => M::CONTROLLER), method.fixed_step()) {
            (Some(controller), None) => StepRule::Adaptive(options.controller.unwrap_or(controller)),
            (None, Some(dt)) => StepRule::Fixed(dt),
            _ => {
                return Err(SolveError::InvalidOptions {
                    field: "method",
                    value: None,
                    reason: format!("{} must have either a step-size controller or a fixed step", method.name()),
                });
            }
        };
        let f = dispatch::rhs(&system, t0, &y0);
        let mut solver = Self {
            system,
            options,
            method,
            rule,
            t_bound,
            t: t0,
            y: y0,
            f,
            h_next: 0.0,
            t_prev: t0,
            y_prev: y0,
            h_last: 0.0,
            k: [[0.0; N]; MAX_STAGES],
            dense: None,
            prev: Previous::START,
            last_rejected: false,
            stats: SolverStats { rhs_evals: 1, ..SolverStats::default() },
        };
        solver.h_next = solver.initial_step();
        if !solver.f.iter().all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite { t: t0, h: 0.0 });
        }
        Ok(solver)
    }

    /// Current time, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// The integration bound, s.
    pub fn t_bound(&self) -> f64 {
        self.t_bound
    }

    /// Work done so far.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// The options this solver runs with.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// The method it runs: `options().method`, with `Method::Auto` resolved by the tolerance.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The system being integrated.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Changes the system in place (a parameter change mid-run) keeping `(t, y)`; the derivative
    /// at the current state is recomputed and the dense output of the last step is dropped.
    pub fn modify_system(&mut self, change: impl FnOnce(&mut S)) {
        change(&mut self.system);
        self.restart(self.t, self.y);
    }

    /// Restarts from a new `(t, y)` (keeping `t_bound` if still ahead, else moving it to `t`).
    pub fn restart(&mut self, t: f64, y: [f64; N]) {
        self.t = t;
        self.y = y;
        self.t_bound = self.t_bound.max(t);
        self.f = dispatch::rhs(&self.system, t, &y);
        self.stats.rhs_evals += 1;
        self.t_prev = t;
        self.y_prev = y;
        self.h_last = 0.0;
        self.dense = None;
        self.prev = Previous::START;
        self.last_rejected = false;
        self.h_next = self.initial_step();
    }

    /// Replaces the state at the current time (a renormalized tangent space, say), keeping the
    /// step size: the derivative is recomputed and the last step's dense output dropped.
    pub fn replace_state(&mut self, y: [f64; N]) {
        self.y = y;
        self.y_prev = y;
        self.t_prev = self.t;
        self.h_last = 0.0;
        self.f = dispatch::rhs(&self.system, self.t, &y);
        self.stats.rhs_evals += 1;
        self.dense = None;
    }

    /// Where the ensemble's lanes start a trajectory from (before any step): the step-size
    /// controller, the first step's size and `f(t0, y0)`; `None` for a fixed-step method.
    pub(crate) fn adaptive_start(&self) -> Option<(StepController, f64, [f64; N])> {
        match self.rule {
            StepRule::Adaptive(controller) => Some((controller, self.h_next, self.f)),
            StepRule::Fixed(_) => None,
        }
    }

    /// Time of the start of the last accepted step, s.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Moves the integration bound (not below the current time).
    pub fn set_t_bound(&mut self, t_bound: f64) {
        self.t_bound = t_bound.max(self.t);
    }

    /// Takes one accepted step, not past `t_bound`.
    pub fn step(&mut self) -> Result<(), SolveError> {
        arith::run(Step(self))
    }

    /// [`Solver::step`] in the rounding `R`, in the caller's instruction set.
    #[inline(always)]
    fn step_here<R: Rounding>(&mut self) -> Result<(), SolveError> {
        let remaining = self.t_bound - self.t;
        if remaining <= 0.0 {
            return Err(SolveError::OutOfRange { t: self.t, t_min: self.t_prev, t_max: self.t_bound });
        }
        with_scheme!(self.method, M => self.step_with::<R, M>())
    }

    /// The step of method `M` by its rule. A method with a controller is adaptive and one
    /// without has a fixed step ([`Solver::new`] chose the rule so), so each method's stages
    /// are compiled into one of the two loops only: the other arm is a constant that is never
    /// taken, removed before the stages are inlined.
    #[inline(always)]
    fn step_with<R: Rounding, M: Scheme>(&mut self) -> Result<(), SolveError> {
        match (M::CONTROLLER.is_some(), self.rule) {
            (true, StepRule::Adaptive(controller)) => self.step_adaptive::<R, M>(controller),
            (false, StepRule::Fixed(dt)) => self.step_fixed::<R, M>(dt),
            (_, rule) => Err(SolveError::InvalidOptions {
                field: "method",
                value: None,
                reason: format!("{} cannot run with the rule {rule:?}", M::NAME),
            }),
        }
    }

    /// Steps until `t` is reached and returns the state there, interpolated from the dense output
    /// when `t` falls inside a step. `t` must lie between the start of the last step and `t_bound`.
    pub fn advance_to(&mut self, t: f64) -> Result<[f64; N], SolveError> {
        if !(t >= self.t_prev && t <= self.t_bound) {
            return Err(SolveError::OutOfRange { t, t_min: self.t_prev, t_max: self.t_bound });
        }
        while self.t < t {
            self.step()?;
        }
        self.interpolate(t)
    }

    /// The state at `t` inside the last accepted step `[t_prev, t]`.
    pub fn interpolate(&mut self, t: f64) -> Result<[f64; N], SolveError> {
        if t == self.t {
            return Ok(self.y);
        }
        if t == self.t_prev {
            return Ok(self.y_prev);
        }
        if !(t > self.t_prev && t < self.t) {
            return Err(SolveError::OutOfRange { t, t_min: self.t_prev, t_max: self.t });
        }
        Ok(self.dense_segment().eval(t))
    }

    /// The dense output of the last accepted step (computed on first use: DOP853 spends three
    /// extra evaluations on it, Vern7 five and Vern9 nine).
    pub fn dense_segment(&mut self) -> &DenseSegment<N> {
        if self.dense.is_none() {
            arith::run(Dense(self));
        }
        self.dense_segment_computed()
    }

    /// Computes the dense output of the last accepted step, if it is not yet, in the rounding
    /// `R`, in the caller's instruction set.
    #[inline(always)]
    fn dense_segment_here<R: Rounding>(&mut self) {
        if self.dense.is_none() {
            let (t0, h, y0, y1) = (self.t_prev, self.h_last, self.y_prev, self.y);
            let (seg, evals) =
                with_scheme!(self.method, M => M::dense::<R, S, N>(&self.system, t0, h, &y0, &y1, &mut self.k));
            self.stats.rhs_evals += evals;
            self.dense = Some(seg);
        }
    }

    /// The dense output [`Solver::dense_segment_here`] computed.
    fn dense_segment_computed(&self) -> &DenseSegment<N> {
        match &self.dense {
            Some(seg) => seg,
            None => unreachable!("dense output was just computed"),
        }
    }

    /// Size of the next step: shortened so that the step ends exactly on `t_bound` when it would
    /// come within 1 % of it. Returns `(h, ends_on_bound)`.
    #[inline(always)]
    fn clip_to_bound(&self, h: f64) -> (f64, bool) {
        let h = h.min(self.options.h_max);
        let remaining = self.t_bound - self.t;
        if self.t + 1.01 * h >= self.t_bound { (remaining, true) } else { (h, false) }
    }

    #[inline(always)]
    fn check_budget(&self) -> Result<(), SolveError> {
        if self.stats.steps + self.stats.rejected >= self.options.max_steps {
            return Err(SolveError::StepBudgetExhausted { t: self.t, max_steps: self.options.max_steps });
        }
        Ok(())
    }

    /// Records an accepted step ending at `(t_new, y_new)` with end slope in `k[last]`.
    #[inline(always)]
    fn accept(&mut self, h: f64, ends_on_bound: bool, y_new: [f64; N], last_stage: usize) {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.h_last = h;
        self.t = if ends_on_bound { self.t_bound } else { self.t + h };
        self.y = y_new;
        self.f = self.k[last_stage];
        self.dense = None;
        self.stats.steps += 1;
    }

    #[inline(always)]
    fn step_fixed<R: Rounding, M: Scheme>(&mut self, dt: f64) -> Result<(), SolveError> {
        self.check_budget()?;
        let (h, ends_on_bound) = self.clip_to_bound(dt);
        let y_new = self.trial_step::<R, M>(h, true);
        let last = M::STAGES - 1;
        if !y_new.iter().chain(&self.k[last]).all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite { t: self.t, h });
        }
        self.accept(h, ends_on_bound, y_new, last);
        Ok(())
    }

    #[inline(always)]
    fn step_adaptive<R: Rounding, M: Scheme>(&mut self, controller: StepController) -> Result<(), SolveError> {
        let (closing_in_error, last) = (M::CLOSING_IN_ERROR, M::STAGES - 1);
        let mut h = self.h_next;
        loop {
            self.check_budget()?;
            let (h_try, ends_on_bound) = self.clip_to_bound(h);
            h = h_try;
            if 0.1 * h.abs() <= self.t.abs() * f64::EPSILON || h <= f64::MIN_POSITIVE {
                return Err(SolveError::StepSizeUnderflow { t: self.t, h });
            }
            let y_new = self.trial_step::<R, M>(h, closing_in_error);
            let err = M::error::<R, N>(h, &self.y, &y_new, &self.k, self.options.rtol, self.options.atol);
            let closing_finite = !closing_in_error || self.k[last].iter().all(|v| v.is_finite());
            let finite = err.is_finite() && closing_finite && y_new.iter().all(|v| v.is_finite());
            if finite && err <= 1.0 {
                if !closing_in_error {
                    self.k[last] = dispatch::stage_rhs::<R, S, N>(&self.system, self.t + h, &y_new);
                    self.stats.rhs_evals += 1;
                    if !self.k[last].iter().all(|v| v.is_finite()) {
                        return Err(SolveError::NonFinite { t: self.t + h, h });
                    }
                }
                let (ratio, prev) = controller.accept(err, &self.prev);
                let mut h_new = h * ratio;
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.prev = prev;
                self.last_rejected = false;
                self.accept(h, ends_on_bound, y_new, last);
                self.h_next = h_new;
                return Ok(());
            }
            // Rejected: a non-finite trial state shrinks the step hard; if it persists the step
            // underflows and the error says where.
            h *= if finite { controller.rejected(err) } else { 0.1 };
            self.last_rejected = true;
            self.stats.rejected += 1;
            if !finite && h <= self.t.abs() * f64::EPSILON * 10.0 {
                return Err(SolveError::NonFinite { t: self.t, h });
            }
        }
    }

    /// Runs the stages of one step of size `h` from the current state and returns the propagated
    /// solution (stages left in `self.k`; the closing stage only if `closing`).
    #[inline(always)]
    fn trial_step<R: Rounding, M: Scheme>(&mut self, h: f64, closing: bool) -> [f64; N] {
        self.k[0] = self.f;
        let y_new = M::stages::<R, S, N>(&self.system, self.t, &self.y, h, &mut self.k, closing);
        self.stats.rhs_evals += (M::STAGES - 2 + usize::from(closing)) as u64;
        y_new
    }

    /// Takes one step of exactly `h` (s) with no error control, whatever the method, and returns
    /// the method's scaled error estimate (0 for RK4). Meant for convergence studies and for
    /// callers that choose their own grid; `t + h` must not pass `t_bound`.
    /// In this process's rounding but not compiled for the CPU's instruction set, unlike
    /// [`Solver::step`] (`crate::arith`): the same bits, more slowly where the CPU has FMA;
    /// meant for studies, not for speed.
    pub fn step_exact(&mut self, h: f64) -> Result<f64, SolveError> {
        self.check_budget()?;
        if !(h > 0.0 && self.t + h <= self.t_bound) {
            return Err(SolveError::OutOfRange { t: self.t + h, t_min: self.t, t_max: self.t_bound });
        }
        let (y_new, err, last) = arith::in_rounding!(R => with_scheme!(self.method, M => {
            let y = self.trial_step::<R, M>(h, true);
            (y, M::error::<R, N>(h, &self.y, &y, &self.k, self.options.rtol, self.options.atol), M::STAGES - 1)
        }));
        if !y_new.iter().chain(&self.k[last]).all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite { t: self.t, h });
        }
        let ends_on_bound = self.t + h == self.t_bound;
        self.accept(h, ends_on_bound, y_new, last);
        Ok(err)
    }

    /// The first step: the user's, the fixed RK4 step, or Hairer's `hinit` estimate
    /// (Hairer, Nørsett & Wanner I, §II.4, "Starting step size").
    fn initial_step(&mut self) -> f64 {
        if let Some(h) = self.options.h_init {
            return h;
        }
        let (rtol, atol) = (self.options.rtol, self.options.atol);
        if let StepRule::Fixed(dt) = self.rule {
            return dt;
        }
        let order = self.method.order();
        let sk = |y: f64| atol + rtol * y.abs();
        let norm = |v: &[f64; N], y: &[f64; N]| {
            (v.iter().zip(y).map(|(a, b)| (a / sk(*b)).powi(2)).sum::<f64>() / N as f64).sqrt()
        };
        let d0 = norm(&self.y, &self.y);
        let d1 = norm(&self.f, &self.y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(self.options.h_max);
        let mut y1 = self.y;
        for n in 0..N {
            y1[n] += h0 * self.f[n];
        }
        let f1 = dispatch::rhs(&self.system, self.t + h0, &y1);
        self.stats.rhs_evals += 1;
        let mut diff = [0.0; N];
        for n in 0..N {
            diff[n] = f1[n] - self.f[n];
        }
        let d2 = norm(&diff, &self.y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (order as f64 + 1.0))
        };
        (100.0 * h0).min(h1).min(self.options.h_max)
    }
}

/// The solver's step and dense output as computations of [`arith::run`], which compiles them
/// for the rounding it chooses at run time: `run` and everything it reaches are
/// `#[inline(always)]` (not closures, which are not always inlined).
struct Step<'a, S, const N: usize>(&'a mut Solver<S, N>);
struct Dense<'a, S, const N: usize>(&'a mut Solver<S, N>);

impl<S: OdeSystem<N>, const N: usize> InRounding for Step<'_, S, N> {
    type Output = Result<(), SolveError>;
    #[inline(always)]
    fn run<R: Rounding>(self) -> Self::Output {
        self.0.step_here::<R>()
    }
}

impl<S: OdeSystem<N>, const N: usize> InRounding for Dense<'_, S, N> {
    type Output = ();
    #[inline(always)]
    fn run<R: Rounding>(self) {
        self.0.dense_segment_here::<R>();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y from (1, 0).
    struct Oscillator;
    impl OdeSystem<2> for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
            [y[1], -y[0]]
        }
    }

    fn run(method: Method, tol: f64, controller: Option<StepController>) -> Solver<Oscillator, 2> {
        let opts = SolverOptions { method, rtol: tol, atol: tol, controller, ..SolverOptions::default() };
        let mut s = Solver::new(Oscillator, 0.0, [1.0, 0.0], 10.0, opts).unwrap_or_else(|e| panic!("{e}"));
        s.advance_to(10.0).unwrap_or_else(|e| panic!("{e}"));
        s
    }

    #[test]
    fn auto_runs_the_method_it_resolves_to() {
        for tol in [1e-4, 1e-10] {
            let (auto, direct) = (run(Method::Auto, tol, None), run(Method::Auto.resolve(tol), tol, None));
            assert_eq!(auto.method(), Method::Auto.resolve(tol));
            assert_eq!(auto.options().method, Method::Auto);
            assert_eq!((auto.stats(), auto.y()), (direct.stats(), direct.y()));
        }
    }

    #[test]
    fn a_controller_override_changes_the_steps_and_none_keeps_the_methods_own() {
        let own = run(Method::Dop853, 1e-10, None);
        let same = run(Method::Dop853, 1e-10, Some(StepController::DOP853));
        let hairer = run(Method::Dop853, 1e-10, Some(StepController::DOP853_HAIRER));
        assert_eq!((own.stats(), own.y()), (same.stats(), same.y()));
        assert_ne!(own.stats(), hairer.stats());
    }
}
