//! The interface between a model and the integrators.

use crate::arith::Rounding;

/// A first-order system of ordinary differential equations `y' = f(t, y)` of fixed dimension `N`.
///
/// Fixed-size arrays keep the integrator hot path free of allocation and let the compiler unroll
/// the stage loops.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side `f(t, y)`.
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N];

    /// `f(t, y)` with its products added in the rounding `R` ([`crate::arith`]): what the
    /// solver calls, in the rounding it runs in. A system whose formulas add products with
    /// `mul_add` computes them in `R`; the default is [`OdeSystem::rhs`].
    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.rhs(t, y)
    }
}

impl<const N: usize, S: OdeSystem<N> + ?Sized> OdeSystem<N> for &S {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        (**self).rhs(t, y)
    }

    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        (**self).rhs_in::<R>(t, y)
    }
}

/// A system that can also give its Jacobian `∂f/∂y`, for the variational equations and for
/// linear stability.
pub trait Jacobian<const N: usize>: OdeSystem<N> {
    /// `J[i][j] = ∂f_i/∂y_j` at `(t, y)`.
    fn jacobian(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N];

    /// [`Jacobian::jacobian`] in the rounding `R`, as [`OdeSystem::rhs_in`].
    #[inline(always)]
    fn jacobian_in<R: Rounding>(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N] {
        self.jacobian(t, y)
    }
}

impl<const N: usize, S: Jacobian<N> + ?Sized> Jacobian<N> for &S {
    #[inline]
    fn jacobian(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N] {
        (**self).jacobian(t, y)
    }

    #[inline(always)]
    fn jacobian_in<R: Rounding>(&self, t: f64, y: &[f64; N]) -> [[f64; N]; N] {
        (**self).jacobian_in::<R>(t, y)
    }
}
