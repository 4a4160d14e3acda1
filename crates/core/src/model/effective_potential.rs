//! The effective potential `U = V − T0` of the rotating frame, its gradient and Hessian
//! (docs/physics.md §6, §7). Relative equilibria solve `∂U/∂q = 0`.

use super::Model;
use super::dynamics::Trig;

impl Model {
    /// `U(θ1, θ2) = −G1 c1 − G2 c2 − ½ Ω² Izz`, J.
    pub fn effective_potential(&self, theta1: f64, theta2: f64) -> f64 {
        self.potential(theta1, theta2) - 0.5 * self.omega2 * self.izz(theta1, theta2)
    }

    /// `∂U/∂q`, N·m:
    /// `[G1 s1 − Ω² ((I1 − A1) s1 c1 + B c1 s2 + r (G1/g) c1),
    ///   G2 s2 − Ω² ((I2 − A2) s2 c2 + B s1 c2 + r (G2/g) c2)]`.
    pub fn effective_potential_gradient(&self, theta1: f64, theta2: f64) -> [f64; 2] {
        let Trig { s1, c1, s2, c2 } = Trig::of(theta1, theta2);
        let w2 = self.omega2;
        let (mut spin1, mut spin2) =
            (self.i1_minus_a1 * s1 * c1 + self.b * c1 * s2, self.i2_minus_a2 * s2 * c2 + self.b * s1 * c2);
        if self.has_offset {
            spin1 += self.r1 * c1;
            spin2 += self.r2 * c2;
        }
        [self.g1 * s1 - w2 * spin1, self.g2 * s2 - w2 * spin2]
    }

    /// `K = ∂²U/∂q²`, N·m/rad, symmetric.
    pub fn effective_potential_hessian(&self, theta1: f64, theta2: f64) -> [[f64; 2]; 2] {
        let Trig { s1, c1, s2, c2 } = Trig::of(theta1, theta2);
        let w2 = self.omega2;
        let (mut curve1, mut curve2) = (
            self.i1_minus_a1 * (c1 * c1 - s1 * s1) - self.b * s1 * s2,
            self.i2_minus_a2 * (c2 * c2 - s2 * s2) - self.b * s1 * s2,
        );
        if self.has_offset {
            curve1 -= self.r1 * s1;
            curve2 -= self.r2 * s2;
        }
        let k11 = self.g1 * c1 - w2 * curve1;
        let k22 = self.g2 * c2 - w2 * curve2;
        let k12 = -w2 * self.b * c1 * c2;
        [[k11, k12], [k12, k22]]
    }

    /// A natural scale of the generalized forces, N·m (used for relative tolerances):
    /// `G1 + G2 + Ω² (I1 + I2 + |B| + A1 + A2)`, never below the smallest positive number.
    pub fn torque_scale(&self) -> f64 {
        let offset = if self.has_offset { self.r1.abs() + self.r2.abs() } else { 0.0 };
        (self.g1 + self.g2 + self.omega2 * (self.i1 + self.i2 + self.b.abs() + self.a1 + self.a2 + offset))
            .max(f64::MIN_POSITIVE)
    }
}
