//! Analysis of the dynamics: relative equilibria and their linear stability.

pub mod equilibria;
pub mod linear_stability;
