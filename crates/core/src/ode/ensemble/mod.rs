//! Many trajectories of one system at once, in SIMD lanes.
//!
//! A sweep integrates thousands of trajectories of the same system from different starts.
//! [`solve_ensemble`] runs `L` of them side by side, one per lane of a [`Lanes`] vector
//! (`L` = 8 with AVX-512, 4 otherwise; chosen at run time for the CPU, see [`lane_width`]):
//! the stages and the right-hand side are computed for all lanes at once, while each lane keeps
//! its own step size, error, accept/reject, end time and step budget. A lane that finishes takes
//! the next trajectory of the list.
//!
//! Every lane computes exactly the scalar [`Solver`]'s arithmetic for its trajectory (the same
//! operations in the same order, lane by lane; no fused multiply–adds, no sums across lanes), so
//! each result is bit for bit `Solver::new(..).advance_to(t_end)`'s, whatever the packing, the
//! lane width or the CPU. A trajectory the lanes cannot finish as the solver would (a step-size
//! underflow, a non-finite state, the step budget) is rerun by the scalar solver, which then
//! gives its result or its error. One method runs on lanes: Vern9 (what `Method::Auto` runs at a
//! sweep's tolerances of 1e-6 and below); any other method, and a system without lanes
//! ([`LaneSystem::has_lanes`]), runs the scalar solver trajectory by trajectory.

mod lanes;
mod vern9;

pub use lanes::Lanes;

use super::{Method, OdeSystem, SolveError, Solver, SolverOptions};

/// A system whose right-hand side can also be evaluated on lanes.
pub trait LaneSystem<const N: usize>: OdeSystem<N> {
    /// Whether [`LaneSystem::rhs_lanes`] is, lane by lane and bit for bit, [`OdeSystem::rhs`]
    /// (an autonomous system: the lanes carry no time). When not, ensembles run the scalar solver.
    fn has_lanes(&self) -> bool;

    /// `f(y)` for `L` states at once (component `n` of lane `j` in `y[n].0[j]`).
    fn rhs_lanes<const L: usize>(&self, y: &[Lanes<L>; N]) -> [Lanes<L>; N];
}

impl<const N: usize, S: LaneSystem<N> + ?Sized> LaneSystem<N> for &S {
    #[inline(always)]
    fn has_lanes(&self) -> bool {
        (**self).has_lanes()
    }

    #[inline(always)]
    fn rhs_lanes<const L: usize>(&self, y: &[Lanes<L>; N]) -> [Lanes<L>; N] {
        (**self).rhs_lanes(y)
    }
}

/// One trajectory of an ensemble: from `y0` at `t0` to `t_end` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trajectory<const N: usize> {
    /// Start time, s.
    pub t0: f64,
    /// Start state.
    pub y0: [f64; N],
    /// End time, s (the solver's bound).
    pub t_end: f64,
}

/// The lane width [`solve_ensemble`] uses on this CPU: 8 where AVX-512 is available (one
/// register), 4 otherwise (one AVX2 register, or two SSE2 registers).
pub fn lane_width() -> usize {
    match pulp::Arch::new() {
        #[cfg(target_arch = "x86_64")]
        pulp::Arch::V4(_) => 8,
        _ => 4,
    }
}

/// The end states of `trajectories`, each bit for bit
/// `Solver::new(system, t0, y0, t_end, options)?.advance_to(t_end)`, computed [`lane_width`]
/// at a time, with the instruction set the CPU has (see the module's documentation).
pub fn solve_ensemble<S: LaneSystem<N>, const N: usize>(
    system: &S,
    trajectories: &[Trajectory<N>],
    options: SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    match lane_width() {
        8 => solve_ensemble_with::<S, N, 8>(system, trajectories, options),
        _ => solve_ensemble_with::<S, N, 4>(system, trajectories, options),
    }
}

/// [`solve_ensemble`] with `L` lanes (any `L ≥ 1`; the results do not depend on it), compiled
/// for the best instruction set the CPU has (AVX-512, AVX2 with FMA, or the build's baseline).
pub fn solve_ensemble_with<S: LaneSystem<N>, const N: usize, const L: usize>(
    system: &S,
    trajectories: &[Trajectory<N>],
    options: SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    pulp::Arch::new().dispatch(OnLanes::<S, N, L> { system, trajectories, options })
}

/// An ensemble run as pulp's operation: `with_simd` is compiled once per instruction set, and
/// everything it calls on the hot path is `#[inline(always)]`, so the lanes are vectorized for it.
struct OnLanes<'a, S, const N: usize, const L: usize> {
    system: &'a S,
    trajectories: &'a [Trajectory<N>],
    options: SolverOptions,
}

impl<S: LaneSystem<N>, const N: usize, const L: usize> pulp::WithSimd for OnLanes<'_, S, N, L> {
    type Output = Vec<Result<[f64; N], SolveError>>;

    #[inline(always)]
    fn with_simd<Sd: pulp::Simd>(self, _simd: Sd) -> Self::Output {
        on_lanes::<S, N, L>(self.system, self.trajectories, self.options)
    }
}

#[inline(always)]
fn on_lanes<S: LaneSystem<N>, const N: usize, const L: usize>(
    system: &S,
    trajectories: &[Trajectory<N>],
    options: SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    if system.has_lanes() && options.method.resolve(options.rtol) == Method::Vern9 {
        vern9::solve::<S, N, L>(system, trajectories, &options)
    } else {
        trajectories.iter().map(|tr| scalar(system, tr, &options)).collect()
    }
}

/// The scalar solver's answer for one trajectory.
fn scalar<S: OdeSystem<N>, const N: usize>(
    system: &S,
    tr: &Trajectory<N>,
    options: &SolverOptions,
) -> Result<[f64; N], SolveError> {
    Solver::new(system, tr.t0, tr.y0, tr.t_end, *options)?.advance_to(tr.t_end)
}
