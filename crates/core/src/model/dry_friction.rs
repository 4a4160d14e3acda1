//! Dry (Coulomb) friction in the hinges (docs/physics.md §11): each hinge slips against a torque of
//! magnitude μ opposing its relative rate, or sticks while the torque that holds it stays within
//! ±μ. The equations of one contact mode are smooth; [`super::StickSlip`] switches between modes
//! at events.
//!
//! Hinge 1 (pole–link 1) turns at the relative rate θ̇1, hinge 2 (link 1–link 2) at θ̇2 − θ̇1.
//! A torque τ across hinge k is the generalized force `Aₖᵀ τ` with `A₁ = [1, 0]`,
//! `A₂ = [−1, 1]`; sticking adds the constraint `Aₖ θ̈ = 0`.

use super::contact::{Contact, Hinge};
use super::dynamics::Trig;

use super::{Model, State};
use crate::arith::{Rounding, Wrap, in_rounding};

/// The accelerations of one contact mode and the torques that hold its stuck hinges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSolution {
    /// `[θ̈1, θ̈2]`, rad/s².
    pub accelerations: [f64; 2],
    /// The friction torque each stuck hinge must supply to stay stuck, N·m (0 for a slipping
    /// one, whose friction is `−μ·sign`).
    pub holding: [f64; 2],
}

impl Model {
    /// The hinges' relative rates `[θ̇1, θ̇2 − θ̇1]`, rad/s.
    pub fn hinge_rates(s: &State) -> [f64; 2] {
        [s.theta1_dot, s.theta2_dot - s.theta1_dot]
    }

    /// Whether this model has dry friction in either hinge.
    pub fn has_dry_friction(&self) -> bool {
        self.has_dry_friction
    }

    /// The contact mode the model's equations are in.
    pub fn contact(&self) -> Contact {
        self.contact
    }

    /// Puts the equations in contact mode `contact` (what [`super::StickSlip`] does at an event).
    pub fn set_contact(&mut self, contact: Contact) {
        self.contact = contact;
    }

    /// `[θ̈1, θ̈2]` and the holding torques in contact mode `contact` with the pole at Ω²
    /// (docs/physics.md §11): `M θ̈ = R + Σ Aₖᵀ τₖ`, with `τₖ = −μₖ σₖ` for a slipping hinge and
    /// `Aₖ θ̈ = 0` for a stuck one.
    #[inline(always)]
    pub(crate) fn contact_solution<R: Rounding>(
        &self,
        trig: &Trig,
        s: &State,
        omega2: f64,
        contact: Contact,
    ) -> ContactSolution {
        let w = R::F64::wrap;
        let (m12, [r1, r2]) = self.force_formula(trig.values::<R>(), w(s.theta1_dot), w(s.theta2_dot), w(omega2));
        let (m12, r1, r2) = (m12.unwrap(), r1.unwrap(), r2.unwrap());
        let (m11, m22) = (self.i1, self.i2);
        let [mu1, mu2] = self.params().dry_friction.magnitudes();
        // The slipping hinges' friction, as generalized forces: A₁ᵀ(−μ1σ1) + A₂ᵀ(−μ2σ2).
        let (mut f1, mut f2) = (r1, r2);
        if let Hinge::Slipping(sigma) = contact.hinges[0] {
            f1 -= mu1 * f64::from(sigma);
        }
        if let Hinge::Slipping(sigma) = contact.hinges[1] {
            f1 += mu2 * f64::from(sigma);
            f2 -= mu2 * f64::from(sigma);
        }
        match (contact.hinges[0], contact.hinges[1]) {
            (Hinge::Slipping(_), Hinge::Slipping(_)) => {
                let det = m11 * m22 - m12 * m12;
                ContactSolution {
                    accelerations: [(m22 * f1 - m12 * f2) / det, (m11 * f2 - m12 * f1) / det],
                    holding: [0.0, 0.0],
                }
            }
            // θ̈1 = 0: row 2 gives θ̈2, row 1 the torque τ1 = m12 θ̈2 − F1.
            (Hinge::Stuck, Hinge::Slipping(_)) => {
                let a2 = f2 / m22;
                ContactSolution { accelerations: [0.0, a2], holding: [m12 * a2 - f1, 0.0] }
            }
            // θ̈1 = θ̈2 = a: the rows' sum gives a, row 2 the torque τ2 = (m12 + m22) a − F2.
            (Hinge::Slipping(_), Hinge::Stuck) => {
                let a = (f1 + f2) / (m11 + 2.0 * m12 + m22);
                ContactSolution { accelerations: [a, a], holding: [0.0, (m12 + m22) * a - f2] }
            }
            // θ̈ = 0: τ2 = −R2 and τ1 − τ2 = −R1.
            (Hinge::Stuck, Hinge::Stuck) => ContactSolution { accelerations: [0.0, 0.0], holding: [-r1 - r2, -r2] },
        }
    }

    /// The contact solution at state `s` with the pole turning at `omega` (rad/s).
    pub fn contact_solution_at(&self, s: &State, omega: f64, contact: Contact) -> ContactSolution {
        let trig = Trig::of(s.theta1, s.theta2);
        in_rounding!(R => self.contact_solution::<R>(&trig, s, omega * omega, contact))
    }

    /// The power dry friction takes out in contact mode `contact`, `Σ μₖ σₖ rateₖ` over the
    /// slipping hinges, W (a stuck hinge does not move).
    pub(crate) fn dry_friction_power(&self, s: &State, contact: Contact) -> f64 {
        let rates = Model::hinge_rates(s);
        let mu = self.params().dry_friction.magnitudes();
        (0..2)
            .map(|k| match contact.hinges[k] {
                Hinge::Slipping(sigma) => mu[k] * f64::from(sigma) * rates[k],
                Hinge::Stuck => 0.0,
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DryFriction, ModelParams};

    fn model(mu: [f64; 2]) -> Model {
        ModelParams {
            pole_rate: 2.0,
            hub_offset: 0.1,
            dry_friction: DryFriction { hinge1: mu[0], hinge2: mu[1] },
            ..ModelParams::default()
        }
        .validate()
        .unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn each_mode_satisfies_its_constraints_and_the_equations_of_motion() {
        let m = model([0.7, 0.4]);
        let s = State { theta1: 0.8, theta2: -0.3, theta1_dot: 0.4, theta2_dot: -1.1 };
        let trig = Trig::of(s.theta1, s.theta2);
        let (m12, r) = m.force_formula([trig.s1, trig.c1, trig.s2, trig.c2], s.theta1_dot, s.theta2_dot, 4.0);
        let mass = [[m.i1, m12], [m12, m.i2]];
        let modes = [Hinge::Slipping(1), Hinge::Slipping(-1), Hinge::Stuck];
        for h1 in modes {
            for h2 in modes {
                let contact = Contact { hinges: [h1, h2] };
                let sol = m.contact_solution::<crate::arith::Fused>(&trig, &s, 4.0, contact);
                let a = sol.accelerations;
                // The friction torque across each hinge: −μσ slipping, the holding torque stuck.
                let torque = |k: usize, h: Hinge, mu: f64| match h {
                    Hinge::Slipping(sigma) => -mu * f64::from(sigma),
                    Hinge::Stuck => sol.holding[k],
                };
                let (t1, t2) = (torque(0, h1, 0.7), torque(1, h2, 0.4));
                // M θ̈ = R + A₁ᵀ τ1 + A₂ᵀ τ2.
                let lhs = [mass[0][0] * a[0] + mass[0][1] * a[1], mass[1][0] * a[0] + mass[1][1] * a[1]];
                let rhs = [r[0] + t1 - t2, r[1] + t2];
                for i in 0..2 {
                    assert!((lhs[i] - rhs[i]).abs() < 1e-12, "{contact:?} row {i}: {} vs {}", lhs[i], rhs[i]);
                }
                if h1 == Hinge::Stuck {
                    assert_eq!(a[0], 0.0, "{contact:?}");
                }
                if h2 == Hinge::Stuck {
                    assert_eq!(a[1], a[0], "{contact:?}: the links turn as one, exactly");
                }
            }
        }
    }

    #[test]
    fn without_dry_friction_both_slipping_is_the_smooth_model() {
        let m = model([0.0, 0.0]);
        let s = State { theta1: 0.8, theta2: -0.3, theta1_dot: 0.4, theta2_dot: -1.1 };
        let smooth = m.accelerations(&s);
        let sol = m.contact_solution_at(&s, 2.0, Contact::default());
        for k in 0..2 {
            assert!((smooth[k] - sol.accelerations[k]).abs() < 1e-13);
        }
    }

    #[test]
    fn negative_or_nan_friction_names_the_hinge() {
        let bad = ModelParams { dry_friction: DryFriction { hinge1: 0.0, hinge2: -1.0 }, ..ModelParams::default() };
        assert_eq!(bad.validate().unwrap_err().field, "dry_friction.hinge2");
        let nan = ModelParams { dry_friction: DryFriction { hinge1: f64::NAN, hinge2: 0.0 }, ..ModelParams::default() };
        assert_eq!(nan.validate().unwrap_err().field, "dry_friction.hinge1");
    }
}
