//! Energies in the inertial and the rotating frame (PHYSICS §3, §6).

use super::dynamics::Trig;
use super::{Model, State};

/// The energies of one state, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energies {
    /// `T2 = ½ (I1 θ̇1² + 2 B cos δ θ̇1 θ̇2 + I2 θ̇2²)`: motion in the swing plane.
    pub kinetic_planar: f64,
    /// `T0 = ½ Ω² Izz`: motion carried by the spin.
    pub kinetic_spin: f64,
    /// `T = T2 + T0`: kinetic energy of the links in the inertial frame.
    pub kinetic: f64,
    /// `V = −G1 cos θ1 − G2 cos θ2`, zero at the height of the top hinge.
    pub potential: f64,
    /// Mechanical energy `E = T + V`; not conserved when Ω ≠ 0 (the motor does work).
    pub energy: f64,
    /// Jacobi integral `h = T2 − T0 + V`: conserved without friction, `dh/dt = −θ̇ᵀ D θ̇`.
    pub jacobi: f64,
}

impl Model {
    /// The links' moment of inertia about the pole axis,
    /// `Izz = I1 s1² + 2 B s1 s2 + I2 s2² + A1 c1² + A2 c2²`, kg·m².
    pub fn izz(&self, theta1: f64, theta2: f64) -> f64 {
        let Trig { s1, c1, s2, c2 } = Trig::of(theta1, theta2);
        self.i1 * s1 * s1 + 2.0 * self.b * s1 * s2 + self.i2 * s2 * s2 + self.a1 * c1 * c1 + self.a2 * c2 * c2
    }

    /// Potential energy `V`, J, zero at the top hinge's height.
    pub fn potential(&self, theta1: f64, theta2: f64) -> f64 {
        -self.g1 * theta1.cos() - self.g2 * theta2.cos()
    }

    /// All energies of a state.
    pub fn energies(&self, s: &State) -> Energies {
        let cos_d = (s.theta1 - s.theta2).cos();
        let (w1, w2) = (s.theta1_dot, s.theta2_dot);
        let kinetic_planar = 0.5 * (self.i1 * w1 * w1 + 2.0 * self.b * cos_d * w1 * w2 + self.i2 * w2 * w2);
        let kinetic_spin = 0.5 * self.omega2 * self.izz(s.theta1, s.theta2);
        let potential = self.potential(s.theta1, s.theta2);
        let kinetic = kinetic_planar + kinetic_spin;
        Energies {
            kinetic_planar,
            kinetic_spin,
            kinetic,
            potential,
            energy: kinetic + potential,
            jacobi: kinetic_planar - kinetic_spin + potential,
        }
    }

    /// Angular momentum of the links about the pole axis, `Ω Izz`, kg·m²/s.
    pub fn axial_angular_momentum(&self, s: &State) -> f64 {
        self.pole_rate() * self.izz(s.theta1, s.theta2)
    }
}
