//! The model with the pole's angle φ and rate Ω as state variables (docs/physics.md §10): the system a
//! free pole needs, and one that serves every drive (for a prescribed one, φ and Ω follow Ω(t)).

use super::dynamics::Trig;
use super::{Model, PoleDrive, State};
use crate::arith::{Fused, Rounding};
use crate::ode::OdeSystem;

/// `[θ1, θ2, θ̇1, θ̇2, φ, Ω]`: for a free pole φ̈ = (τ − Ω dIzz/dt)/(Ip + Izz); for a prescribed
/// drive φ' = Ω(t) and Ω' = Ω̇(t) (the θ equations then use the exact Ω(t), not the state's).
#[derive(Debug, Clone, PartialEq)]
pub struct WithPole(pub Model);

/// [`WithPole`] with the drive's and the friction's work integrated alongside:
/// `[θ1, θ2, θ̇1, θ̇2, φ, Ω, W_motor, W_diss]`.
#[derive(Debug, Clone, PartialEq)]
pub struct WithPoleAndWork(pub Model);

impl WithPole {
    /// The state vector at `t = 0` for a start of the links: φ = 0, Ω the initial rate.
    pub fn initial(&self, s: &State) -> [f64; 6] {
        let [a, b, c, d] = s.to_array();
        [a, b, c, d, 0.0, self.0.prescribed_rate(0.0).0]
    }

    /// The links' state in a state vector.
    pub fn state(y: &[f64; 6]) -> State {
        State::from_array(&[y[0], y[1], y[2], y[3]])
    }
}

/// `(θ̈, φ', Ω', τ)` at `(t, s, Ω)`: the derivatives every drive shares, and the torque on the pole.
#[inline(always)]
fn pole_derivatives<R: Rounding>(m: &Model, t: f64, s: &State, omega_state: f64) -> ([f64; 2], f64, f64, f64) {
    let trig = Trig::here::<R>(s.theta1, s.theta2);
    let Trig { s1, c1, s2, c2 } = trig;
    let sc = [s1, c1, s2, c2];
    match &m.params().drive {
        PoleDrive::Free { inertia, torque } => {
            let omega = omega_state;
            let tau = torque.torque(omega);
            let izz_rate = m.izz_rate_formula(sc, s.theta1_dot, s.theta2_dot);
            let omega_dot = (tau - omega * izz_rate) / (inertia + m.izz_formula(sc));
            (m.accelerations_with::<R>(&trig, s, omega * omega), omega, omega_dot, tau)
        }
        PoleDrive::Constant | PoleDrive::Profile(_) => {
            let (omega, omega_dot) = m.prescribed_rate(t);
            let tau = m.izz_formula(sc) * omega_dot + omega * m.izz_rate_with(&trig, s);
            (m.accelerations_with::<R>(&trig, s, omega * omega), omega, omega_dot, tau)
        }
    }
}

impl OdeSystem<6> for WithPole {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 6]) -> [f64; 6] {
        self.rhs_in::<Fused>(t, y)
    }

    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; 6]) -> [f64; 6] {
        let s = Self::state(y);
        let (a, phi_dot, omega_dot, _) = pole_derivatives::<R>(&self.0, t, &s, y[5]);
        [y[2], y[3], a[0], a[1], phi_dot, omega_dot]
    }
}

impl OdeSystem<8> for WithPoleAndWork {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 8]) -> [f64; 8] {
        self.rhs_in::<Fused>(t, y)
    }

    #[inline(always)]
    fn rhs_in<R: Rounding>(&self, t: f64, y: &[f64; 8]) -> [f64; 8] {
        let s = State::from_array(&[y[0], y[1], y[2], y[3]]);
        let (a, phi_dot, omega_dot, tau) = pole_derivatives::<R>(&self.0, t, &s, y[5]);
        [y[2], y[3], a[0], a[1], phi_dot, omega_dot, tau * phi_dot, self.0.dissipated_power_in::<R>(&s)]
    }
}
