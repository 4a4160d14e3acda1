//! Where the pendulum is in the world (docs/physics.md §1): the geometry the plots, the animation and the
//! viewer all draw from.
//!
//! Frames: `world` is inertial with z up and the pole on the z axis, the top hinge at the origin.
//! `pole` turns with the pole by φ (φ = Ω t for a constant rate) about z; the swing plane is its
//! y–z plane, so a point at distance ρ along link 1 at angle θ sits at
//! `pole = (0, r + ρ sin θ, −ρ cos θ)`, r being the hub offset (docs/physics.md §10), and
//! `world = Rz(φ) · pole`.

use super::dynamics::Trig;
use super::{Model, State};

/// A point in 3-D, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point3 {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m (up).
    pub z: f64,
}

/// World-frame positions of the pendulum's landmarks at one instant, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Positions {
    /// Pole angle φ, rad.
    pub pole_angle: f64,
    /// The top hinge (pole–link 1): at the origin, or at the end of the hub arm (the hub offset
    /// along the swing plane's y axis).
    pub hinge1: Point3,
    /// The middle hinge: tip of link 1.
    pub hinge2: Point3,
    /// Tip of link 2.
    pub tip: Point3,
    /// Centre of mass of link 1.
    pub com1: Point3,
    /// Centre of mass of link 2.
    pub com2: Point3,
}

/// `world_from_pole`: the rotation by φ about z applied to a point `(0, y, z)` of the swing plane.
fn world_from_swing_plane(pole_angle: f64, y: f64, z: f64) -> Point3 {
    let (s, c) = pole_angle.sin_cos();
    Point3 { x: -s * y, y: c * y, z }
}

impl Model {
    /// Positions at time `t` in state `s` with the pole at φ = Ω t (a constant rate; with another
    /// drive use [`Model::positions_at_pole_angle`] with its φ(t)).
    pub fn positions(&self, t: f64, s: &State) -> Positions {
        self.positions_at_pole_angle(self.pole_rate() * t, s)
    }

    /// Positions with the pole turned by `pole_angle` (rad); `0` gives the pole frame.
    pub fn positions_at_pole_angle(&self, pole_angle: f64, s: &State) -> Positions {
        let (l1, l2) = (self.params().link1, self.params().link2);
        let Trig { s1, c1, s2, c2 } = Trig::of(s.theta1, s.theta2);
        let r = self.params().hub_offset;
        let at = |y: f64, z: f64| world_from_swing_plane(pole_angle, r + y, z);
        Positions {
            pole_angle,
            hinge1: at(0.0, 0.0),
            hinge2: at(l1.l * s1, -l1.l * c1),
            tip: at(l1.l * s1 + l2.l * s2, -l1.l * c1 - l2.l * c2),
            com1: at(l1.a * s1, -l1.a * c1),
            com2: at(l1.l * s1 + l2.a * s2, -l1.l * c1 - l2.a * c2),
        }
    }
}
