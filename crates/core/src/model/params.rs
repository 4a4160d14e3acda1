//! The full parameter set of the pendulum, before validation.

use super::error::{ParamError, finite};
use super::{Damping, DryFriction, Link, PoleDrive};

/// Standard gravity used by the presets, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Everything that defines the system (docs/physics.md §1, §5). Validate it into a [`Model`](super::Model) to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelParams {
    /// The link hanging from the pole.
    pub link1: Link,
    /// The link hanging from the tip of link 1.
    pub link2: Link,
    /// Gravitational acceleration `g`, m/s², along −z (≥ 0).
    pub g: f64,
    /// Pole rate Ω, rad/s; positive = counter-clockwise seen from above. With a
    /// [`PoleDrive::Free`] pole it is the rate at t = 0; a [`PoleDrive::Profile`] ignores it (its
    /// rate is the profile's).
    pub pole_rate: f64,
    /// How the pole turns (docs/physics.md §10); the report's constant rate by default.
    pub drive: PoleDrive,
    /// Distance of hinge 1 from the pole axis, m, in the swing plane on the side of positive θ
    /// (docs/physics.md §10; the report's rig has 0).
    pub hub_offset: f64,
    /// Joint friction.
    pub damping: Damping,
    /// Coulomb friction in the hinges (docs/physics.md §11; none by default).
    pub dry_friction: DryFriction,
}

impl Default for ModelParams {
    /// The report's model: two identical 1 kg, 1 m uniform rods, g = 9.81 m/s², Ω = 0, no friction.
    fn default() -> Self {
        Self {
            link1: Link::default(),
            link2: Link::default(),
            g: STANDARD_GRAVITY,
            pole_rate: 0.0,
            drive: PoleDrive::Constant,
            hub_offset: 0.0,
            damping: Damping::default(),
            dry_friction: DryFriction::default(),
        }
    }
}

impl ModelParams {
    /// Checks every field, naming the first one at fault ([`ModelParams::validate`] then
    /// precomputes the model's constants).
    pub(crate) fn check(&self) -> Result<(), ParamError> {
        self.link1.validate("link1")?;
        self.link2.validate("link2")?;
        finite("g", self.g)?;
        if self.g < 0.0 {
            return Err(ParamError::value("g", self.g, "must be ≥ 0 m/s²"));
        }
        self.drive.validate()?;
        // A profile's rate is its own (pole_rate holds its Ω(0), already checked with it).
        if !matches!(self.drive, PoleDrive::Profile(_)) {
            let field = if matches!(self.drive, PoleDrive::Free { .. }) { "pole.rate" } else { "pole_rate" };
            finite(field, self.pole_rate)?;
        }
        finite("hub_offset", self.hub_offset)?;
        let (l1, l2) = (self.link1, self.link2);
        if !((l1.m + l2.m) * self.hub_offset * self.hub_offset).is_finite() {
            return Err(ParamError::value("hub_offset", self.hub_offset, "is too large: (m1 + m2) r² overflows"));
        }
        self.damping.validate()?;
        self.dry_friction.validate()?;
        let Link { m: m1, a: a1, j: j1, .. } = self.link1;
        let Link { j: j2, .. } = self.link2;
        // docs/physics.md §4: det M ≥ (m1 a1² + J1)(m2 a2² + J2) + m2 l1² J2, zero only if both vanish.
        if m1 * a1 * a1 + j1 == 0.0 && j2 == 0.0 {
            return Err(ParamError::new(
                "link1.a",
                "link 1 has no inertia about its hinge (a = 0 and j = 0) and link 2 none about its centre (j = 0): the mass matrix is singular at θ1 = θ2",
            ));
        }
        Ok(())
    }
}
