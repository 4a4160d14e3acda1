//! The contact mode of the hinges with dry friction (docs/physics.md §11): which hinges stick and
//! which way the others slip. The equations of each mode are in `dry_friction.rs`; the switches
//! between modes in `stick_slip.rs`.

/// What one hinge does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hinge {
    /// Slipping with its relative rate of sign `+1` or `−1`: friction `−μ·sign` acts across it.
    Slipping(i8),
    /// Stuck: its relative rate is exactly 0 and friction supplies the holding torque.
    Stuck,
}

/// The contact mode of both hinges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    /// Hinge 1, then hinge 2.
    pub hinges: [Hinge; 2],
}

impl Default for Contact {
    /// Both slipping forwards (the mode is chosen from the state when an integration starts).
    fn default() -> Self {
        Self { hinges: [Hinge::Slipping(1), Hinge::Slipping(1)] }
    }
}

impl Contact {
    /// Whether hinge `k` (0 or 1) sticks.
    pub fn is_stuck(&self, k: usize) -> bool {
        self.hinges[k] == Hinge::Stuck
    }

    /// Whether both hinges stick: the pendulum turns rigidly with the pole.
    pub fn all_stuck(&self) -> bool {
        self.is_stuck(0) && self.is_stuck(1)
    }
}
