//! The parameters of dry (Coulomb) friction in the hinges (docs/physics.md §11); the equations it
//! adds are in `dry_friction.rs`.

use super::error::{ParamError, finite};

/// Coulomb friction torque magnitudes in the hinges, N·m (static = kinetic).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DryFriction {
    /// Pole–link 1 hinge: opposes θ̇1, N·m (≥ 0).
    pub hinge1: f64,
    /// Link 1–link 2 hinge: opposes θ̇2 − θ̇1, N·m (≥ 0).
    pub hinge2: f64,
}

impl DryFriction {
    /// The magnitudes `[μ1, μ2]`, N·m.
    pub fn magnitudes(&self) -> [f64; 2] {
        [self.hinge1, self.hinge2]
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        for (field, v) in [("dry_friction.hinge1", self.hinge1), ("dry_friction.hinge2", self.hinge2)] {
            finite(field, v)?;
            if v < 0.0 {
                return Err(ParamError::value(field, v, "a friction torque magnitude must be ≥ 0 N·m"));
            }
        }
        Ok(())
    }
}
