//! Analysis of the dynamics: relative equilibria and their linear stability, how a run ends,
//! Lyapunov exponents and Poincaré sections.

pub mod continuation;
pub mod end_state;
pub mod equilibria;
pub mod linear_stability;
pub mod lyapunov;
pub mod poincare;
pub mod rig_spectrum;
pub mod run_measures;
