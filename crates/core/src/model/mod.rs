//! The rotating double pendulum: parameters, state, dynamics, energies and kinematics.
//!
//! Formulas follow the project's physics documentation, `docs/physics.md`, cited by section as
//! "docs/physics.md §4". SI units and radians throughout.

mod contact;
mod coulomb;
mod damping;
mod drive;
mod dry_friction;
mod dynamics;
mod effective_potential;
mod energy;
mod error;
mod jacobian;
mod kinematics;
mod lanes;
mod link;
mod params;
mod state;
mod stick_slip;
mod with_pole;

pub use contact::{Contact, Hinge};
pub use coulomb::DryFriction;
pub use damping::Damping;
pub use drive::{PoleDrive, RampShape, RateCurve, RateFunction, RateProfile, TorqueLaw};
pub use dry_friction::ContactSolution;
pub use dynamics::{Model, WithWork};
pub use energy::Energies;
pub use error::ParamError;
pub use kinematics::{Point3, Positions};
pub use link::Link;
pub use params::ModelParams;
pub use state::{ExtendedState, State};
pub use stick_slip::{RigSystem, StickSlip, Switch, describe as describe_contact};
pub use with_pole::{WithPole, WithPoleAndWork};
