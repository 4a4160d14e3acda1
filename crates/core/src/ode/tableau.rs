//! The Butcher tableau of an explicit Runge–Kutta method, as data (each method's own in
//! [`super::methods`]).
//!
//! Every tableau ends with a "first same as last" stage: its last row of `a` holds the
//! weights `b` of the propagating solution and its node is 1, so the last stage evaluates
//! `f(t + h, y_new)`. That value is the next step's first stage and the right end of the
//! dense output, so it is never wasted.
//!
//! Coefficients keep the digits of their published sources, beyond f64 precision.

/// An explicit Runge–Kutta tableau with `S` stages (the last one being `f(t + h, y_new)`).
#[derive(Debug, Clone, PartialEq)]
pub struct ButcherTableau<const S: usize> {
    /// Nodes `c_i`.
    pub c: [f64; S],
    /// Coefficients `a_ij`, strictly lower triangular; row `S − 1` is the weights `b`.
    pub a: [[f64; S]; S],
    /// Classical order of the propagating solution.
    pub order: u32,
}

impl<const S: usize> ButcherTableau<S> {
    /// The weights `b` of the propagating solution.
    pub fn b(&self) -> &[f64; S] {
        &self.a[S - 1]
    }
}
