//! Energies in the inertial and the rotating frame (docs/physics.md §3, §6).

use super::dynamics::Trig;
use super::{Model, PoleDrive, State};

/// The energies of one state, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energies {
    /// `T2 = ½ (I1 θ̇1² + 2 B cos δ θ̇1 θ̇2 + I2 θ̇2²)`: motion in the swing plane.
    pub kinetic_planar: f64,
    /// `T0 = ½ Ω² Izz`: motion carried by the spin.
    pub kinetic_spin: f64,
    /// `½ Ip Ω²`: the kinetic energy of a free pole and its hub (0 for a prescribed pole, whose
    /// inertia belongs to the drive).
    pub kinetic_pole: f64,
    /// `T = T2 + T0 (+ ½ Ip Ω²)`: kinetic energy in the inertial frame.
    pub kinetic: f64,
    /// `V = −G1 cos θ1 − G2 cos θ2`, zero at the height of the top hinge.
    pub potential: f64,
    /// Mechanical energy `E = T + V`; not conserved when Ω ≠ 0 (the motor does work), except on
    /// a free pole without torque or friction.
    pub energy: f64,
    /// Jacobi integral `h = T2 − T0 + V`: with a constant Ω and no friction it is conserved,
    /// `dh/dt = −θ̇ᵀ D θ̇`; it means nothing when Ω varies.
    pub jacobi: f64,
}

impl Model {
    /// The links' moment of inertia about the pole axis,
    /// `Izz = I1 s1² + 2 B s1 s2 + I2 s2² + A1 c1² + A2 c2²` plus, with a hub offset r,
    /// `2 r (G1 s1 + G2 s2)/g + (m1 + m2) r²` (docs/physics.md §10), kg·m².
    pub fn izz(&self, theta1: f64, theta2: f64) -> f64 {
        let Trig { s1, c1, s2, c2 } = Trig::of(theta1, theta2);
        self.izz_formula([s1, c1, s2, c2])
    }

    /// Potential energy `V`, J, zero at the top hinge's height.
    pub fn potential(&self, theta1: f64, theta2: f64) -> f64 {
        -self.g1 * theta1.cos() - self.g2 * theta2.cos()
    }

    /// All energies of a state, at the model's constant (or initial) rate.
    pub fn energies(&self, s: &State) -> Energies {
        self.energies_with(s, self.omega2)
    }

    /// All energies of a state with the pole turning at `omega`, rad/s.
    pub fn energies_at(&self, s: &State, omega: f64) -> Energies {
        self.energies_with(s, omega * omega)
    }

    fn energies_with(&self, s: &State, omega2: f64) -> Energies {
        let cos_d = (s.theta1 - s.theta2).cos();
        let (w1, w2) = (s.theta1_dot, s.theta2_dot);
        let kinetic_planar = 0.5 * (self.i1 * w1 * w1 + 2.0 * self.b * cos_d * w1 * w2 + self.i2 * w2 * w2);
        let kinetic_spin = 0.5 * omega2 * self.izz(s.theta1, s.theta2);
        let potential = self.potential(s.theta1, s.theta2);
        let (kinetic, kinetic_pole) = match self.params().drive {
            PoleDrive::Free { inertia, .. } => {
                let pole = 0.5 * inertia * omega2;
                (kinetic_planar + kinetic_spin + pole, pole)
            }
            _ => (kinetic_planar + kinetic_spin, 0.0),
        };
        Energies {
            kinetic_planar,
            kinetic_spin,
            kinetic_pole,
            kinetic,
            potential,
            energy: kinetic + potential,
            jacobi: kinetic_planar - kinetic_spin + potential,
        }
    }

    /// Angular momentum of the links about the pole axis at the model's constant rate,
    /// `Ω Izz`, kg·m²/s.
    pub fn axial_angular_momentum(&self, s: &State) -> f64 {
        self.pole_rate() * self.izz(s.theta1, s.theta2)
    }

    /// Angular momentum about the pole axis with the pole turning at `omega`:
    /// `L_z = (Ip + Izz) Ω`, kg·m²/s, `Ip` counting only for a free pole (docs/physics.md §10).
    pub fn angular_momentum(&self, s: &State, omega: f64) -> f64 {
        (self.pole_inertia() + self.izz(s.theta1, s.theta2)) * omega
    }
}
