//! # rotpend-core
//!
//! The physics of a double pendulum hanging from a vertical pole that spins (at a constant rate Ω,
//! along a profile Ω(t), or freely under a motor's torque), with its hinge on or off the axis:
//! the model ([`model`]), the integrators ([`ode`]) and analysis ([`analysis`]). No files, no
//! printing, no GUI: the `rotpend` application and viewer build on this crate.
//!
//! ```
//! use rotpend_core::model::{ModelParams, State};
//! use rotpend_core::simulate::{simulate, RunSpec};
//! let mut params = ModelParams::default();          // the report's rods, m = 1 kg, l = 1 m
//! params.pole_rate = std::f64::consts::PI;          // Ω, rad/s
//! let model = params.validate().unwrap();
//! let start = State { theta1: 1.0, theta2: 1.5, theta1_dot: 0.0, theta2_dot: 0.0 };
//! let spec = RunSpec { t_end: 2.0, dt_out: 0.5, ..RunSpec::default() };
//! let mut jacobi = Vec::new();
//! simulate(&model, start, &spec, |s| { jacobi.push(s.energies.jacobi); Ok::<(), ()>(()) }).unwrap();
//! assert!((jacobi[4] - jacobi[0]).abs() < 1e-8);
//! ```

#![warn(missing_docs)]

pub mod analysis;
pub mod arith;
pub mod model;
pub mod ode;
pub mod simulate;
pub mod trig;
