//! Analysis of the dynamics: relative equilibria and their linear stability.

pub mod continuation;
pub mod equilibria;
pub mod linear_stability;
pub mod lyapunov;
pub mod poincare;
