//! Many trajectories of one system at once, in SIMD lanes.
//!
//! A sweep integrates thousands of trajectories of the same system from different starts.
//! [`solve_ensemble`] runs several of them side by side, one per lane of a [`Lanes`] pair of
//! registers (16 with AVX-512, 8 with AVX2, 2 on a CPU without FMA; the instruction set is
//! chosen at run time for the CPU, see [`lane_width`]):
//! the stages and the right-hand side are computed for all lanes at once, while each lane keeps
//! its own step size, error, accept/reject, end time and step budget. A lane that finishes takes
//! the next trajectory of the list.
//!
//! Every lane computes exactly the scalar [`Solver`]'s arithmetic for its trajectory (the same
//! operations in the same order, lane by lane, its multiply–adds in the solver's rounding:
//! [`crate::arith`]; no sums across lanes), so each result is bit for bit
//! `Solver::new(..).advance_to(t_end)`'s on the same CPU, whatever the packing or the lane
//! width. A trajectory the lanes cannot finish as the solver would (a step-size
//! underflow, a non-finite state, the step budget) is rerun by the scalar solver, which then
//! gives its result or its error. One method runs on lanes: Vern9 (what `Method::Auto` runs at a
//! sweep's tolerances of 1e-6 and below); any other method, and a system without lanes
//! ([`LaneSystem::has_lanes`]), runs the scalar solver trajectory by trajectory.

mod controller;
mod lanes;
mod vern9;

pub use lanes::{Lanes, MAX_LANES, REGISTERS, Splat};

use super::{Method, OdeSystem, SolveError, Solver, SolverOptions};

/// A system whose right-hand side can also be evaluated on lanes.
pub trait LaneSystem<const N: usize>: OdeSystem<N> {
    /// Whether [`LaneSystem::rhs_lanes`] is, lane by lane and bit for bit, [`OdeSystem::rhs`]
    /// (an autonomous system: the lanes carry no time). When not, ensembles run the scalar solver.
    fn has_lanes(&self) -> bool;

    /// `f(y)` for a `Lanes` of states at once (component `n` of lane `j` in lane `j` of `y[n]`).
    fn rhs_lanes<S: pulp::Simd>(&self, y: &[Lanes<S>; N]) -> [Lanes<S>; N];
}

impl<const N: usize, S: LaneSystem<N> + ?Sized> LaneSystem<N> for &S {
    #[inline(always)]
    fn has_lanes(&self) -> bool {
        (**self).has_lanes()
    }

    #[inline(always)]
    fn rhs_lanes<Sd: pulp::Simd>(&self, y: &[Lanes<Sd>; N]) -> [Lanes<Sd>; N] {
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

/// The lane width [`solve_ensemble`] uses on this CPU: 16 where AVX-512 is available (two
/// registers of eight), 8 with AVX2 and FMA, else 2 (pulp's baseline, in which the process adds
/// products unfused: `crate::arith`).
pub fn lane_width() -> usize {
    struct Width;
    impl pulp::WithSimd for Width {
        type Output = usize;
        #[inline(always)]
        fn with_simd<Sd: pulp::Simd>(self, _simd: Sd) -> usize {
            Lanes::<Sd>::COUNT
        }
    }
    on_this_cpu(Width)
}

/// Runs `op` in the widest instruction set of this CPU that adds products in this process's
/// rounding (`crate::arith`): pulp's choice where the process adds fused, its baseline `Scalar`
/// where it adds unfused (a CPU without FMA, or `ROTPEND_NO_FMA`).
#[inline(always)]
fn on_this_cpu<Op: pulp::WithSimd>(op: Op) -> Op::Output {
    if crate::arith::fuses() { pulp::Arch::new().dispatch(op) } else { op.with_simd(pulp::Scalar::new()) }
}

/// The lane widths [`solve_ensemble_with`] can run on this CPU in this process's rounding
/// (`crate::arith`): on x86-64 adding fused, 4 and 8 with AVX2 and 16 with AVX-512; adding
/// unfused, 2 (pulp's baseline); elsewhere 2.
pub fn lane_widths() -> Vec<usize> {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::arith::fma().is_none() {
            return vec![REGISTERS];
        }
        let mut widths = vec![2 * REGISTERS, 4 * REGISTERS];
        if pulp::x86::V4::try_new().is_some() {
            widths.push(8 * REGISTERS);
        }
        widths
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        vec![REGISTERS]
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
    on_this_cpu(OnLanes { system, trajectories, options })
}

/// [`solve_ensemble`] with `lanes` lanes (one of [`lane_widths`]; the results do not depend on
/// it), in [`REGISTERS`] registers: 2 without SIMD, 4 and 8 in AVX2's 128- and 256-bit
/// registers, 16 in AVX-512's. `None` where this CPU has no such registers.
pub fn solve_ensemble_with<S: LaneSystem<N>, const N: usize>(
    system: &S,
    trajectories: &[Trajectory<N>],
    options: SolverOptions,
    lanes: usize,
) -> Option<Vec<Result<[f64; N], SolveError>>> {
    use pulp::Simd;
    let op = OnLanes { system, trajectories, options };
    if !lane_widths().contains(&lanes) {
        return None;
    }
    match lanes {
        #[cfg(target_arch = "x86_64")]
        n if n == 2 * REGISTERS => crate::arith::fma().map(|v3| Simd::vectorize(v3, In(pulp::x86::V3_128b(v3), op))),
        #[cfg(target_arch = "x86_64")]
        n if n == 4 * REGISTERS => crate::arith::fma().map(|v3| Simd::vectorize(v3, op)),
        #[cfg(target_arch = "x86_64")]
        n if n == 8 * REGISTERS => pulp::x86::V4::try_new().map(|v4| Simd::vectorize(v4, op)),
        _ => Some(Simd::vectorize(pulp::Scalar::new(), op)),
    }
}

/// An ensemble run as pulp's operation: `with_simd` is compiled once per instruction set, and
/// everything it calls on the hot path is `#[inline(always)]`, so that it is compiled with the
/// instruction set's features.
struct OnLanes<'a, S, const N: usize> {
    system: &'a S,
    trajectories: &'a [Trajectory<N>],
    options: SolverOptions,
}

impl<S: LaneSystem<N>, const N: usize> pulp::WithSimd for OnLanes<'_, S, N> {
    type Output = Vec<Result<[f64; N], SolveError>>;

    #[inline(always)]
    fn with_simd<Sd: pulp::Simd>(self, simd: Sd) -> Self::Output {
        on_lanes(simd, self.system, self.trajectories, self.options)
    }
}

/// An operation run in the registers of `T` (a narrower view of the dispatched instruction
/// set, such as AVX2's 128-bit registers) rather than those pulp dispatches to.
#[cfg(target_arch = "x86_64")]
struct In<T, Op>(T, Op);

#[cfg(target_arch = "x86_64")]
impl<'a, T: pulp::Simd, S: LaneSystem<N>, const N: usize> pulp::WithSimd for In<T, OnLanes<'a, S, N>> {
    type Output = Vec<Result<[f64; N], SolveError>>;

    #[inline(always)]
    fn with_simd<Sd: pulp::Simd>(self, _simd: Sd) -> Self::Output {
        let In(simd, op) = self;
        on_lanes(simd, op.system, op.trajectories, op.options)
    }
}

#[inline(always)]
fn on_lanes<Sd: pulp::Simd, S: LaneSystem<N>, const N: usize>(
    simd: Sd,
    system: &S,
    trajectories: &[Trajectory<N>],
    options: SolverOptions,
) -> Vec<Result<[f64; N], SolveError>> {
    if system.has_lanes() && options.method.resolve(options.rtol) == Method::Vern9 {
        vern9::solve(simd, system, trajectories, &options)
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
