//! The scalar solver's steps compiled for the CPU it runs on, chosen at run time, for its fused
//! multiply–adds.
//!
//! The right-hand side and the stage sums add their products with `mul_add`, rounded once
//! (`model::Arithmetic::mul_add`), as the ensemble's lanes do in their FMA registers:
//! so a trajectory has the same bits on the lanes and in the scalar solver, and, a fused
//! multiply–add being exactly rounded wherever it is computed, on every CPU. Where the code is
//! compiled with FMA, each is one instruction; without, `f64::mul_add` is a call into the
//! runtime library's `fma` (2.8 ns here). The solver's step (which `advance_to` takes step by
//! step) and its dense output therefore run inside `run`, with AVX2 and FMA where the CPU has
//! them, and everything they call on the way down to the right-hand side is `#[inline(always)]`,
//! so that it is compiled with them (ARCHITECTURE.md, "Fused multiply–adds"; the ensemble bench
//! counts the `fma` calls left out of line); so do the solver's other evaluations (the first, a
//! restart's), the model's Jacobian, and the model's sines and accelerations where analysis
//! code asks for them (`Trig::of`, `Model::accelerations`). What runs outside (`step_exact`,
//! the rarer formulas) gives the same bits, more slowly; [`FusedRhs`] is the right-hand side
//! for a caller outside the solver.
//!
//! Each operation run here is compiled twice, with FMA and without (for a CPU that lacks it,
//! where the fused operations are computed in software, again the same bits): so only the step
//! and the dense output are, each once per method, not every entry point (with `advance_to`,
//! `interpolate` and `step_exact` too, a release build of the app had not finished after five
//! times as long as before).

use super::OdeSystem;

/// Runs `op` compiled with AVX2 and FMA where the CPU has them (pulp's `x86::V3`), else with
/// the baseline instruction set (every aarch64 CPU has FMA in its baseline).
#[inline(always)]
pub(crate) fn run<Op: pulp::WithSimd>(op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(v3) = v3() {
        return pulp::Simd::vectorize(v3, op);
    }
    op.with_simd(pulp::Scalar::new())
}

/// The CPU's AVX2 and FMA, detected once (`V3::try_new` asks for each of its features anew at
/// every call, and a Jacobian, say, is entered at every stage).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn v3() -> Option<pulp::x86::V3> {
    static V3: std::sync::OnceLock<Option<pulp::x86::V3>> = std::sync::OnceLock::new();
    *V3.get_or_init(pulp::x86::V3::try_new)
}

/// `system.rhs(t, y)` compiled with FMA where the CPU has it, for the solver's evaluations
/// outside its step (the first, a restart's, the initial step's).
#[inline]
pub(crate) fn rhs<S: OdeSystem<N>, const N: usize>(system: &S, t: f64, y: &[f64; N]) -> [f64; N] {
    run(Rhs(system, t, y))
}

/// A system's right-hand side for callers outside the solver, such as a peer integrator run on
/// our model in a benchmark: each call compiled with FMA where the CPU has it, as the solver's
/// own evaluations are, rather than with the fused multiply–adds called out of line.
#[derive(Debug, Clone, Copy)]
pub struct FusedRhs<S> {
    system: S,
}

impl<S> FusedRhs<S> {
    /// `system`, evaluated through [`FusedRhs::rhs`].
    pub fn new(system: S) -> Self {
        Self { system }
    }

    /// `f(t, y)`, the bits of `system.rhs(t, y)`.
    #[inline]
    pub fn rhs<const N: usize>(&self, t: f64, y: &[f64; N]) -> [f64; N]
    where
        S: OdeSystem<N>,
    {
        rhs(&self.system, t, y)
    }
}

/// One evaluation as a pulp operation (see [`run`]).
struct Rhs<'a, S, const N: usize>(&'a S, f64, &'a [f64; N]);

impl<S: OdeSystem<N>, const N: usize> pulp::WithSimd for Rhs<'_, S, N> {
    type Output = [f64; N];
    #[inline(always)]
    fn with_simd<Sd: pulp::Simd>(self, _simd: Sd) -> [f64; N] {
        self.0.rhs(self.1, self.2)
    }
}

#[cfg(test)]
mod tests {
    use super::FusedRhs;
    use crate::ode::OdeSystem;
    use crate::ode::ensemble::{Lanes, MAX_LANES};

    /// `a · b + c` where rounding the product first loses everything: exactly −2⁻⁶⁰ when fused,
    /// 0 when not.
    const A: f64 = 1.0 + 1.0 / (1u64 << 30) as f64;
    const B: f64 = 1.0 - 1.0 / (1u64 << 30) as f64;
    const C: f64 = -1.0;
    const FUSED: f64 = -1.0 / (1u64 << 60) as f64;

    #[test]
    fn the_probe_tells_fused_from_unfused() {
        assert_eq!(std::hint::black_box(A) * B + C, 0.0);
        assert_eq!(std::hint::black_box(A).mul_add(B, C), FUSED);
    }

    /// Every lane of `A · B + C` and of `C − (−A) · B` in `simd`'s registers.
    fn on_lanes<S: pulp::Simd>(simd: S) -> Vec<f64> {
        let k = |x: f64| Lanes::<S>::splat(simd, x);
        let count = Lanes::<S>::COUNT;
        let fused: [f64; MAX_LANES] = k(A).mul_add(k(B), k(C)).to_array();
        let negated: [f64; MAX_LANES] = k(-A).neg_mul_add(k(B), k(C)).to_array();
        [&fused[..count], &negated[..count]].concat()
    }

    #[test]
    fn lanes_round_once_in_every_instruction_set() {
        let mut runs = vec![on_lanes(pulp::Scalar::new())];
        #[cfg(target_arch = "x86_64")]
        {
            runs.extend(pulp::x86::V3::try_new().map(|v3| on_lanes(pulp::x86::V3_128b(v3))));
            runs.extend(pulp::x86::V3::try_new().map(on_lanes));
            runs.extend(pulp::x86::V4::try_new().map(on_lanes));
        }
        for lanes in runs {
            assert!(lanes.iter().all(|&x| x == FUSED), "{lanes:?}");
        }
    }

    /// A system whose right-hand side is one fused multiply–add.
    struct Probe;
    impl OdeSystem<1> for Probe {
        #[inline(always)]
        fn rhs(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
            [y[0].mul_add(B, C)]
        }
    }

    #[test]
    fn the_right_hand_side_in_and_out_of_the_fma_context_agree() {
        assert_eq!(FusedRhs::new(Probe).rhs(0.0, &[A]), [FUSED]);
        assert_eq!(Probe.rhs(0.0, &[A]), [FUSED]);
    }
}
