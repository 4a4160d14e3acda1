//! Explicit Runge–Kutta integrators for fixed-size systems, with error control and dense output.
//!
//! Nothing here knows about pendulums. A method is data (one file in [`methods`]: its Butcher
//! tableau, error estimate, dense output and controller) run by one stage loop; the step-size
//! controller is written once ([`controller`]); the solver is a
//! pull API ([`Solver::step`], [`Solver::advance_to`], [`Solver::interpolate`]) that a batch
//! run and a GUI drive alike.

pub mod controller;
pub mod dense;
mod dispatch;
pub mod ensemble;
mod error;
pub mod events;
pub mod methods;
mod options;
pub(crate) mod powers;
mod solver;
mod stages;
mod system;
pub mod tableau;

pub use dense::{DenseForm, DenseSegment};
pub use dispatch::DispatchedRhs;
pub use error::SolveError;
pub(crate) use error::got;
pub use options::{AUTO_VERN7_MAX_RTOL, AUTO_VERN9_MAX_RTOL, MIN_RTOL, Method, SolverOptions, SolverStats};
pub use solver::Solver;
pub use system::{Jacobian, OdeSystem};
