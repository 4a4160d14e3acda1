//! One module per subcommand.

pub mod bifurcation;
pub mod common;
pub mod equilibria;
pub mod keys;
pub mod lyapunov;
pub mod poincare;
pub mod presets;
pub mod report;
pub mod run;
pub mod sweep;
