//! The right-hand side evaluated outside the solver's step, in this process's rounding and
//! compiled for the CPU ([`crate::arith::run`]): the solver's own first and restart evaluations,
//! and [`DispatchedRhs`] for a caller such as a peer integrator in a benchmark.

use super::OdeSystem;
use crate::arith::{self, InRounding, Rounding};

/// `system.rhs_in(t, y)` in this process's rounding, compiled for the CPU.
#[inline]
pub(crate) fn rhs<S: OdeSystem<N>, const N: usize>(system: &S, t: f64, y: &[f64; N]) -> [f64; N] {
    arith::run(Rhs(system, t, y))
}

/// A system's right-hand side for callers outside the solver, such as a peer integrator run on
/// our model in a benchmark: each call in the rounding and the instruction set the solver's own
/// evaluations use, so that it computes the solver's bits at the solver's speed.
#[derive(Debug, Clone, Copy)]
pub struct DispatchedRhs<S> {
    system: S,
}

impl<S> DispatchedRhs<S> {
    /// `system`, evaluated through [`DispatchedRhs::rhs`].
    pub fn new(system: S) -> Self {
        Self { system }
    }

    /// `f(t, y)`, the bits of the solver's evaluation.
    #[inline]
    pub fn rhs<const N: usize>(&self, t: f64, y: &[f64; N]) -> [f64; N]
    where
        S: OdeSystem<N>,
    {
        rhs(&self.system, t, y)
    }
}

/// One evaluation as a computation of [`arith::run`] or of a rounding's `apply`.
pub(crate) struct Rhs<'a, S, const N: usize>(pub &'a S, pub f64, pub &'a [f64; N]);

/// `system.rhs_in::<R>(t, y)` as a stage of the solver evaluates it: through `R::apply`, inlined
/// where products are fused, a call where they are not.
#[inline(always)]
pub(crate) fn stage_rhs<R: Rounding, S: OdeSystem<N>, const N: usize>(system: &S, t: f64, y: &[f64; N]) -> [f64; N] {
    R::apply(Rhs(system, t, y))
}

impl<S: OdeSystem<N>, const N: usize> InRounding for Rhs<'_, S, N> {
    type Output = [f64; N];
    #[inline(always)]
    fn run<R: Rounding>(self) -> [f64; N] {
        self.0.rhs_in::<R>(self.1, self.2)
    }
}

#[cfg(test)]
mod tests {
    use super::DispatchedRhs;
    use crate::arith::{Rounding, fuses};
    use crate::ode::OdeSystem;

    /// `a · b + c` where rounding the product first loses everything: exactly −2⁻⁶⁰ when fused,
    /// 0 when not.
    const A: f64 = 1.0 + 1.0 / (1u64 << 30) as f64;
    const B: f64 = 1.0 - 1.0 / (1u64 << 30) as f64;
    const C: f64 = -1.0;
    const FUSED: f64 = -1.0 / (1u64 << 60) as f64;

    /// A system whose right-hand side is one multiply–add in the solver's rounding.
    struct Probe;
    impl OdeSystem<1> for Probe {
        fn rhs(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
            [y[0].mul_add(B, C)]
        }
        #[inline(always)]
        fn rhs_in<R: Rounding>(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
            [R::mul_add(y[0], B, C)]
        }
    }

    #[test]
    fn the_dispatched_right_hand_side_rounds_as_this_process_does() {
        let expected = if fuses() { FUSED } else { 0.0 };
        assert_eq!(DispatchedRhs::new(Probe).rhs(0.0, &[A]), [expected]);
        assert_eq!(Probe.rhs(0.0, &[A]), [FUSED]);
        assert_eq!(std::hint::black_box(A).mul_add(B, C), FUSED, "f64's Arithmetic is fused");
    }
}
